#include "core/cell/cell_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "core/common/atomic_file.hpp"
#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kFormat = "handguide-cell";
constexpr double kPi = std::numbers::pi;

/// `path` relative to `dir` when it lies inside it, else as given (absolute when it was).
std::string portablePath(const fs::path& path, const fs::path& dir) {
  if (path.empty()) return {};
  if (dir.empty() || path.is_relative()) return path.generic_string();
  const fs::path relative = path.lexically_normal().lexically_relative(dir.lexically_normal());
  if (relative.empty() || *relative.begin() == "..") return path.generic_string();
  return relative.generic_string();
}

fs::path resolvedPath(const std::string& text, const fs::path& dir) {
  if (text.empty()) return {};
  const fs::path path(text);
  return path.is_relative() && !dir.empty() ? (dir / path).lexically_normal() : path;
}

ordered_json poseJson(const Eigen::Isometry3d& T, const std::string& origin) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(T.matrix()(r, c)))
        throw LoadError(origin, 0, "registration.T_world_base", "is not finite");
      rows.push_back(T.matrix()(r, c));
    }
  return rows;
}

/// `value` for the document; LoadError naming `field` when it is not finite.
double finiteValue(double value, const std::string& origin, const std::string& field) {
  if (!std::isfinite(value)) throw LoadError(origin, 0, field, "is not finite");
  return value;
}

ordered_json vectorJson(const Eigen::Vector3d& v, const std::string& origin,
                        const std::string& field) {
  ordered_json out = ordered_json::array();
  for (int i = 0; i < 3; ++i) out.push_back(finiteValue(v[i], origin, field));
  return out;
}

ordered_json seedJson(const CellSeed& seed, const std::string& origin) {
  return {{"position_m", vectorJson(seed.position_m, origin, "seed.position_m")},
          {"yaw_rad", finiteValue(seed.yaw_rad, origin, "seed.yaw_rad")}};
}

ordered_json resultJson(const CellRegistrationResult& r, const std::string& origin) {
  const std::string field = "registration_result.";
  ordered_json history = ordered_json::array();
  for (const double v : r.residual_history_mm)
    history.push_back(finiteValue(v, origin, field + "residual_history_mm"));
  return {{"rms_mm", finiteValue(r.rms_mm, origin, field + "rms_mm")},
          {"fitness", finiteValue(r.fitness, origin, field + "fitness")},
          {"overlap", finiteValue(r.overlap, origin, field + "overlap")},
          {"explained", finiteValue(r.explained, origin, field + "explained")},
          {"ambiguity", std::isnan(r.ambiguity)
                            ? ordered_json(nullptr)
                            : ordered_json(finiteValue(r.ambiguity, origin, field + "ambiguity"))},
          {"hypotheses", r.hypotheses},
          {"iterations", r.iterations},
          {"total_ms", finiteValue(r.total_ms, origin, field + "total_ms")},
          {"bound_mm", finiteValue(r.bound_mm, origin, field + "bound_mm")},
          {"bound_deg", finiteValue(r.bound_deg, origin, field + "bound_deg")},
          {"residual_history_mm", history}};
}

ordered_json viewJson(const CellView& view, const std::string& origin) {
  ordered_json out = ordered_json::object();
  if (view.scan_coloring) out["scan_coloring"] = cellScanColoringName(*view.scan_coloring);
  if (view.camera) {
    const CellView::Camera& c = *view.camera;
    out["camera"] = {{"target", vectorJson(c.target, origin, "view.camera.target")},
                     {"distance_m", finiteValue(c.distance_m, origin, "view.camera.distance_m")},
                     {"yaw_rad", finiteValue(c.yaw_rad, origin, "view.camera.yaw_rad")},
                     {"pitch_rad", finiteValue(c.pitch_rad, origin, "view.camera.pitch_rad")}};
  }
  return out;
}

/// Reads the document's members, naming the cell file and the field in every error.
struct Reader {
  std::string origin;

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw LoadError(origin, 0, field, problem);
  }
  const json* optional(const json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }
  const json& member(const json& object, const char* key, const std::string& field) const {
    const json* value = optional(object, key);
    if (!value) fail(field, "is missing");
    return *value;
  }
  const json& object(const json& value, const std::string& field) const {
    if (!value.is_object())
      fail(field, std::string("expected an object, got ") + value.type_name());
    return value;
  }
  std::string string(const json& value, const std::string& field) const {
    if (!value.is_string()) fail(field, std::string("expected a string, got ") + value.type_name());
    return value.get<std::string>();
  }
  double number(const json& value, const std::string& field) const {
    if (!value.is_number()) fail(field, std::string("expected a number, got ") + value.type_name());
    return value.get<double>();
  }
  int integer(const json& value, const std::string& field, int lo, int hi) const {
    if (!value.is_number_integer())
      fail(field, std::string("expected an integer, got ") + value.dump());
    const auto v = value.get<long long>();
    if (v < lo || v > hi)
      fail(field,
           std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(v);
  }
  bool boolean(const json& value, const std::string& field) const {
    if (!value.is_boolean())
      fail(field, std::string("expected true or false, got ") + value.dump());
    return value.get<bool>();
  }
  double finite(const json& value, const std::string& field) const {
    const double v = number(value, field);
    if (!std::isfinite(v)) fail(field, "is not finite");
    return v;
  }
  double within(const json& value, const std::string& field, double lo, double hi) const {
    const double v = finite(value, field);
    if (v < lo || v > hi)
      fail(field, json(v).dump() + " is outside " + json(lo).dump() + ".." + json(hi).dump());
    return v;
  }
  double positive(const json& value, const std::string& field) const {
    const double v = finite(value, field);
    if (!(v > 0.0)) fail(field, json(v).dump() + " must be greater than 0");
    return v;
  }
  Eigen::Vector3d vector3(const json& value, const std::string& field) const {
    if (!value.is_array() || value.size() != 3)
      fail(field, "expected 3 numbers, got " + value.dump().substr(0, 60));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = finite(value[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  std::string optionalString(const json& object, const char* key, const std::string& field) const {
    const json* value = optional(object, key);
    return value ? string(*value, field + "." + key) : std::string();
  }

  Eigen::Isometry3d pose(const json& value, const std::string& field) const {
    if (!value.is_array() || value.size() != 16)
      fail(field, "expected 16 numbers (row-major 4x4), got " + value.dump().substr(0, 60));
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i)
      m(i / 4, i % 4) = number(value[i], field + "[" + std::to_string(i) + "]");
    if (!m.allFinite()) fail(field, "is not finite");
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      fail(field, "the last row must be 0 0 0 1");
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        R.determinant() < 0)
      fail(field, "the rotation part is not a rotation");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.matrix() = m;
    return T;
  }

  CellRobotLink robotLink(const json& value, const std::string& field) const {
    object(value, field);
    CellRobotLink link;
    const std::string kind = string(member(value, "kind", field + ".kind"), field + ".kind");
    if (kind == "none")
      link.kind = CellRobotLink::Kind::None;
    else if (kind == "sim")
      link.kind = CellRobotLink::Kind::Simulated;
    else if (kind == "rsi")
      link.kind = CellRobotLink::Kind::Rsi;
    else
      fail(field + ".kind", "'" + kind + "' is not none, sim or rsi");
    if (const json* host = optional(value, "host")) link.host = string(*host, field + ".host");
    if (const json* port = optional(value, "port"))
      link.port = integer(*port, field + ".port", 0, 65535);
    if (const json* cycle = optional(value, "cycle_ms")) {
      link.cycle_ms = integer(*cycle, field + ".cycle_ms", 1, 1000);
      if (link.cycle_ms != 4 && link.cycle_ms != 12)
        fail(field + ".cycle_ms", std::to_string(link.cycle_ms) + " is not 4 or 12");
    }
    return link;
  }

  CellHeadset headset(const json& value, const std::string& field, const fs::path& dir) const {
    object(value, field);
    if (optional(value, "token"))
      fail(field + ".token", "a cell never holds the token in clear; use token_file");
    CellHeadset headset;
    if (const json* address = optional(value, "address"))
      headset.address = string(*address, field + ".address");
    if (const json* port = optional(value, "port"))
      headset.port = integer(*port, field + ".port", 1, 65535);
    headset.token_file = resolvedPath(optionalString(value, "token_file", field), dir);
    if (const json* start = optional(value, "start_at_open"))
      headset.start_at_open = boolean(*start, field + ".start_at_open");
    return headset;
  }

  RobotPlacement registration(const json& value, const std::string& field) const {
    object(value, field);
    RobotPlacement r;
    const std::string kind = string(member(value, "kind", field + ".kind"), field + ".kind");
    if (kind == "registered")
      r.kind = Placement::Registered;
    else if (kind == "manual")
      r.kind = Placement::Manual;
    else
      fail(field + ".kind", "'" + kind + "' is not registered or manual");
    r.T_world_base =
        pose(member(value, "T_world_base", field + ".T_world_base"), field + ".T_world_base");
    r.date_utc = optionalString(value, "date", field);
    r.quality = optionalString(value, "quality", field);
    RegistrationFigures& f = r.figures;
    if (const json* rms = optional(value, "rms_mm")) f.rms_mm = number(*rms, field + ".rms_mm");
    if (const json* fitness = optional(value, "fitness"))
      f.fitness = number(*fitness, field + ".fitness");
    if (const json* b = optional(value, "bound_mm"))
      f.bound_mm = within(*b, field + ".bound_mm", 0.0, 1e6);
    if (const json* b = optional(value, "bound_deg"))
      f.bound_deg = within(*b, field + ".bound_deg", 0.0, 180.0);
    return r;
  }

  CellSeed seed(const json& value, const std::string& field) const {
    object(value, field);
    CellSeed seed;
    seed.position_m =
        vector3(member(value, "position_m", field + ".position_m"), field + ".position_m");
    seed.yaw_rad =
        within(member(value, "yaw_rad", field + ".yaw_rad"), field + ".yaw_rad", -2 * kPi, 2 * kPi);
    return seed;
  }

  CellRegistrationResult registrationResult(const json& value, const std::string& field) const {
    object(value, field);
    CellRegistrationResult r;
    const auto share = [&](const char* key) {
      return within(member(value, key, field + "." + key), field + "." + key, 0.0, 1.0);
    };
    r.rms_mm = within(member(value, "rms_mm", field + ".rms_mm"), field + ".rms_mm", 0.0, 1e6);
    r.fitness = share("fitness");
    r.overlap = share("overlap");
    r.explained = share("explained");
    const json* ambiguity = optional(value, "ambiguity");
    r.ambiguity = ambiguity ? within(*ambiguity, field + ".ambiguity", 0.0, 1e6)
                            : std::numeric_limits<double>::quiet_NaN();
    if (const json* n = optional(value, "hypotheses"))
      r.hypotheses = integer(*n, field + ".hypotheses", 0, 1000000);
    if (const json* n = optional(value, "iterations"))
      r.iterations = integer(*n, field + ".iterations", 0, 1000000);
    if (const json* t = optional(value, "total_ms"))
      r.total_ms = within(*t, field + ".total_ms", 0.0, 1e9);
    if (const json* b = optional(value, "bound_mm"))
      r.bound_mm = within(*b, field + ".bound_mm", 0.0, 1e6);
    if (const json* b = optional(value, "bound_deg"))
      r.bound_deg = within(*b, field + ".bound_deg", 0.0, 180.0);
    if (const json* history = optional(value, "residual_history_mm")) {
      const std::string name = field + ".residual_history_mm";
      if (!history->is_array())
        fail(name, std::string("expected an array, got ") + history->type_name());
      for (std::size_t i = 0; i < history->size(); ++i)
        r.residual_history_mm.push_back(
            within((*history)[i], name + "[" + std::to_string(i) + "]", 0.0, 1e6));
    }
    return r;
  }

  CellView view(const json& value, const std::string& field) const {
    object(value, field);
    CellView view;
    if (const json* coloring = optional(value, "scan_coloring")) {
      const std::string name = string(*coloring, field + ".scan_coloring");
      if (name == "height")
        view.scan_coloring = CellView::ScanColoring::Height;
      else if (name == "distance")
        view.scan_coloring = CellView::ScanColoring::Distance;
      else
        fail(field + ".scan_coloring", "'" + name + "' is not height or distance");
    }
    if (const json* camera = optional(value, "camera")) {
      const std::string name = field + ".camera";
      object(*camera, name);
      CellView::Camera c;
      c.target = vector3(member(*camera, "target", name + ".target"), name + ".target");
      c.distance_m =
          positive(member(*camera, "distance_m", name + ".distance_m"), name + ".distance_m");
      c.yaw_rad = within(member(*camera, "yaw_rad", name + ".yaw_rad"), name + ".yaw_rad", -2 * kPi,
                         2 * kPi);
      c.pitch_rad = within(member(*camera, "pitch_rad", name + ".pitch_rad"), name + ".pitch_rad",
                           -kPi / 2, kPi / 2);
      view.camera = c;
    }
    return view;
  }

  CellTrajectory trajectory(const json& value, const std::string& field,
                            const fs::path& dir) const {
    object(value, field);
    CellTrajectory t;
    const json* file = optional(value, "file");
    const json* document = optional(value, "document");
    if ((file != nullptr) == (document != nullptr))
      fail(field, "needs exactly one of \"file\" and \"document\"");
    if (file) {
      t.file = resolvedPath(string(*file, field + ".file"), dir);
      try {
        t.trajectory = loadTrajectory(t.file);
      } catch (const LoadError& e) {
        fail(field + ".file", e.what());
      }
    } else {
      t.trajectory = parseTrajectoryJson(object(*document, field + ".document").dump(),
                                         origin + ": " + field + ".document");
    }
    return t;
  }
};

json parseDocument(const std::string& text, const std::string& origin) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw LoadError(origin, 0, "document", std::string("not JSON: ") + e.what());
  }
}

ordered_json trajectoryDocument(const Trajectory& trajectory, const std::string& origin,
                                std::size_t index) {
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    throw LoadError(origin, 0, "trajectories[" + std::to_string(index) + "]",
                    describe(problems.front()));
  return ordered_json::parse(trajectoryToJson(trajectory));
}

}  // namespace

const char* cellLinkKindName(CellRobotLink::Kind kind) {
  switch (kind) {
    case CellRobotLink::Kind::None:
      return "none";
    case CellRobotLink::Kind::Simulated:
      return "sim";
    case CellRobotLink::Kind::Rsi:
      return "rsi";
  }
  return "none";
}

const char* cellScanColoringName(CellView::ScanColoring coloring) {
  return coloring == CellView::ScanColoring::Distance ? "distance" : "height";
}

namespace {

std::string cellText(const Cell& cell, const fs::path& cell_dir, const std::string& origin) {
  ordered_json paths = ordered_json::array();
  for (const fs::path& p : cell.package_paths) paths.push_back(portablePath(p, cell_dir));
  ordered_json document = {{"format", kFormat}, {"schema_version", kCellSchemaVersion}};
  document["model"] = {{"file", portablePath(cell.model_file, cell_dir)}, {"package_paths", paths}};
  const CellRobotLink& link = cell.robot_link;
  document["robot_link"] = {{"kind", cellLinkKindName(link.kind)},
                            {"host", link.host},
                            {"port", link.port},
                            {"cycle_ms", link.cycle_ms}};
  document["headset"] = {{"address", cell.headset.address},
                         {"port", cell.headset.port},
                         {"token_file", portablePath(cell.headset.token_file, cell_dir)},
                         {"start_at_open", cell.headset.start_at_open}};
  if (cell.registration && cell.registration->kind != Placement::None) {
    const RobotPlacement& r = *cell.registration;
    const RegistrationFigures& f = r.figures;
    document["registration"] = {{"kind", r.kind == Placement::Manual ? "manual" : "registered"},
                                {"T_world_base", poseJson(r.T_world_base, origin)},
                                {"date", r.date_utc},
                                {"quality", r.quality},
                                {"rms_mm", std::isfinite(f.rms_mm) ? f.rms_mm : -1.0},
                                {"fitness", std::isfinite(f.fitness) ? f.fitness : -1.0},
                                {"bound_mm", std::isfinite(f.bound_mm) ? f.bound_mm : 0.0},
                                {"bound_deg", std::isfinite(f.bound_deg) ? f.bound_deg : 0.0}};
  } else {
    document["registration"] = nullptr;
  }
  if (cell.seed) document["seed"] = seedJson(*cell.seed, origin);
  if (cell.registration_result)
    document["registration_result"] = resultJson(*cell.registration_result, origin);
  document["scan"] = portablePath(cell.scan_file, cell_dir);
  if (cell.view.scan_coloring || cell.view.camera) document["view"] = viewJson(cell.view, origin);
  ordered_json trajectories = ordered_json::array();
  for (const CellTrajectory& t : cell.trajectories) {
    if (!t.file.empty())
      trajectories.push_back({{"file", portablePath(t.file, cell_dir)}});
    else if (t.trajectory)
      trajectories.push_back(
          {{"document", trajectoryDocument(*t.trajectory, origin, trajectories.size())}});
  }
  document["trajectories"] = trajectories;
  return document.dump(2) + "\n";
}

}  // namespace

std::string cellToJson(const Cell& cell, const fs::path& cell_dir) {
  return cellText(cell, cell_dir, "cell");
}

Cell parseCellJson(const std::string& text, const std::string& origin, const fs::path& cell_dir) {
  const json document = parseDocument(text, origin);
  const Reader read{origin};
  read.object(document, "document");
  const std::string format = read.string(read.member(document, "format", "format"), "format");
  if (format != kFormat) read.fail("format", "'" + format + "' is not \"" + kFormat + "\"");
  const json& version = read.member(document, "schema_version", "schema_version");
  if (!version.is_number_integer() || version.get<long long>() < 1)
    read.fail("schema_version", "expected a positive integer, got " + version.dump());
  if (version.get<long long>() > kCellSchemaVersion)
    read.fail("schema_version", std::to_string(version.get<long long>()) +
                                    " is newer than this HandGuide reads (" +
                                    std::to_string(kCellSchemaVersion) + ")");
  Cell cell;
  const json& model = read.object(read.member(document, "model", "model"), "model");
  cell.model_file =
      resolvedPath(read.string(read.member(model, "file", "model.file"), "model.file"), cell_dir);
  if (cell.model_file.empty()) read.fail("model.file", "is empty");
  if (const json* paths = read.optional(model, "package_paths")) {
    if (!paths->is_array())
      read.fail("model.package_paths", std::string("expected an array, got ") + paths->type_name());
    for (std::size_t i = 0; i < paths->size(); ++i)
      cell.package_paths.push_back(resolvedPath(
          read.string((*paths)[i], "model.package_paths[" + std::to_string(i) + "]"), cell_dir));
  }
  if (const json* link = read.optional(document, "robot_link"))
    cell.robot_link = read.robotLink(*link, "robot_link");
  if (const json* headset = read.optional(document, "headset"))
    cell.headset = read.headset(*headset, "headset", cell_dir);
  if (const json* registration = read.optional(document, "registration"))
    cell.registration = read.registration(*registration, "registration");
  if (const json* seed = read.optional(document, "seed")) cell.seed = read.seed(*seed, "seed");
  if (const json* result = read.optional(document, "registration_result"))
    cell.registration_result = read.registrationResult(*result, "registration_result");
  if (const json* view = read.optional(document, "view")) cell.view = read.view(*view, "view");
  if (const json* scan = read.optional(document, "scan"))
    cell.scan_file = resolvedPath(read.string(*scan, "scan"), cell_dir);
  if (const json* trajectories = read.optional(document, "trajectories")) {
    if (!trajectories->is_array())
      read.fail("trajectories", std::string("expected an array, got ") + trajectories->type_name());
    for (std::size_t i = 0; i < trajectories->size(); ++i)
      cell.trajectories.push_back(
          read.trajectory((*trajectories)[i], "trajectories[" + std::to_string(i) + "]", cell_dir));
  }
  return cell;
}

void saveCell(const Cell& cell, const fs::path& file) {
  const fs::path dir = fs::absolute(file).parent_path();
  writeFileAtomically(file, cellText(cell, dir, file.string()));
}

Cell loadCell(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(file.string(), 0, "file", "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return parseCellJson(text.str(), file.string(), fs::absolute(file).parent_path());
}

Result<CellSeed> loadSeedFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return fail(ErrorKind::Io, file.string(), "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const Reader read{file.string()};
    return read.seed(parseDocument(text.str(), file.string()), "seed");
  } catch (const LoadError& e) {
    return Error::fromLoadError(e);
  }
}

}  // namespace hg
