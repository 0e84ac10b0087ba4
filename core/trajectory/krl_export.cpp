#include "core/trajectory/krl_export.hpp"
#include "core/common/atomic_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/common/error.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg {
namespace {

constexpr const char* kDefaultName = "HG_TRAJECTORY";

/// KRL keywords and data types a program name must not be (compared upper-case).
const std::set<std::string>& keywords() {
  static const std::set<std::string> words = {
      "AND",     "ANIN",     "ANOUT",   "AXIS",      "B_AND",   "B_EXOR",  "B_NOT",     "B_OR",
      "BOOL",    "BRAKE",    "CASE",    "CAST_FROM", "CAST_TO", "CHAR",    "CIRC",      "CIRC_REL",
      "CONST",   "CONTINUE", "C_DIS",   "C_ORI",     "C_PTP",   "C_VEL",   "DECL",      "DEF",
      "DEFAULT", "DEFDAT",   "DEFFCT",  "DELAY",     "DO",      "E6AXIS",  "E6POS",     "ELSE",
      "END",     "ENDDAT",   "ENDFCT",  "ENDFOR",    "ENDIF",   "ENDLOOP", "ENDSWITCH", "ENDWHILE",
      "ENUM",    "EXIT",     "EXOR",    "EXT",       "EXTFCT",  "FALSE",   "FOR",       "FRAME",
      "GLOBAL",  "GOTO",     "HALT",    "IF",        "IMPORT",  "INT",     "INTERRUPT", "IS",
      "LIN",     "LIN_REL",  "LOOP",    "MAXIMUM",   "MINIMUM", "NOT",     "OR",        "POS",
      "PRIO",    "PTP",      "PTP_REL", "PUBLIC",    "REAL",    "REPEAT",  "RESUME",    "RETURN",
      "SEC",     "SIGNAL",   "STEP",    "STRUC",     "SWITCH",  "THEN",    "TO",        "TRIGGER",
      "TRUE",    "UNTIL",    "WAIT",    "WHEN",      "WHILE"};
  return words;
}

std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

bool identifierChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

/// A number with `decimals` digits, never "-0.000".
std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string result = text;
  if (result[0] == '-' && result.find_first_not_of("-0.") == std::string::npos) result.erase(0, 1);
  return result;
}

/// A percentage as KRL writes it: "20" or "12.5".
std::string percent(double value) {
  if (value == std::round(value)) return std::to_string(static_cast<long>(value));
  std::string text = fixed(value, 3);
  while (text.back() == '0') text.pop_back();
  return text;
}

/// Comment text: printable ASCII only (the controller's files are ANSI).
std::string commentText(const std::string& text) {
  std::string result;
  for (char c : text) result += (c >= 32 && c < 127) ? c : '?';
  return result;
}

double controllerAngle(const KrlSettings& settings, int axis, double q_rad) {
  return settings.axes.sign[axis] * q_rad * 180.0 / M_PI + settings.axes.offset_deg[axis];
}

/// Lines joined with the chosen line end.
class TextFile {
 public:
  explicit TextFile(bool crlf) : m_end(crlf ? "\r\n" : "\n") {}
  TextFile& operator<<(const std::string& line) {
    m_text += line + m_end;
    return *this;
  }
  const std::string& text() const { return m_text; }

 private:
  std::string m_end;
  std::string m_text;
};

void header(TextFile& file) {
  file << "&ACCESS RVP"
       << "&REL 1";
}

std::string e6axis(const KrlSettings& settings, const Eigen::VectorXd& q) {
  std::string text = "{";
  for (int axis = 0; axis < 6; ++axis)
    text += "A" + std::to_string(axis + 1) + " " +
            fixed(controllerAngle(settings, axis, q[axis]), settings.decimals) + ",";
  const std::string zero = fixed(0.0, settings.decimals);
  for (int e = 1; e <= 6; ++e) text += "E" + std::to_string(e) + " " + zero + (e < 6 ? "," : "}");
  return text;
}

std::string pointName(std::size_t index) { return "XP" + std::to_string(index + 1); }

}  // namespace

bool isKrlIdentifier(const std::string& name, std::size_t max_length) {
  if (name.empty() || name.size() > max_length) return false;
  if (name[0] >= '0' && name[0] <= '9') return false;
  if (!std::all_of(name.begin(), name.end(), identifierChar)) return false;
  return keywords().count(upper(name)) == 0;
}

KrlIdentifier sanitizeKrlIdentifier(const std::string& wanted, std::size_t max_length) {
  KrlIdentifier result;
  std::vector<std::string> reasons;
  std::string name;
  bool replaced = false;
  for (char c : wanted) {
    if (identifierChar(c)) {
      name += c;
    } else {
      replaced = true;
      if (name.empty() || name.back() != '_') name += '_';
    }
  }
  if (replaced) reasons.push_back("only letters, digits and _ are allowed");
  if (name.empty() || name == "_") {
    name = kDefaultName;
    reasons.push_back("the name was empty");
  }
  if (name[0] >= '0' && name[0] <= '9') {
    name = "P_" + name;
    reasons.push_back("it must not start with a digit");
  }
  if (keywords().count(upper(name))) {
    name = "P_" + name;
    reasons.push_back("it must not be a KRL keyword");
  }
  if (name.size() > max_length) {
    name.resize(max_length);
    reasons.push_back("at most " + std::to_string(max_length) + " characters");
  }
  result.name = name;
  result.changed = name != wanted;
  for (std::size_t i = 0; i < reasons.size(); ++i) result.reason += (i ? "; " : "") + reasons[i];
  return result;
}

Result<void> validateKrlExport(const Trajectory& trajectory, const KrlSettings& settings) {
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return invalid(describe(problems.front()));
  if (trajectory.empty()) return invalid("the trajectory has no waypoints");
  if (trajectory.dof() != 6)
    return invalid("KRL export needs a 6-axis arm (A1 … A6); the trajectory has " +
                   std::to_string(trajectory.dof()) + " joints");
  const auto inPercent = [](double v) { return v > 0.0 && v <= 100.0; };
  if (!inPercent(settings.velocity_percent))
    return invalid("velocity", "velocity ", settings.velocity_percent, " % must be in (0, 100]");
  if (!inPercent(settings.acceleration_percent))
    return invalid("acceleration", "acceleration ", settings.acceleration_percent,
                   " % must be in (0, 100]");
  if (!inPercent(settings.approach_velocity_percent))
    return invalid("approach velocity", "approach velocity ", settings.approach_velocity_percent,
                   " % must be in (0, 100]");
  if (settings.approximation_percent != 0.0 &&
      !(settings.approximation_percent >= 1.0 && settings.approximation_percent <= 100.0))
    return invalid("approximation", "approximation ", settings.approximation_percent,
                   " % must be 0 (off) or in [1, 100]");
  if (settings.max_points_per_module < 1)
    return invalidField("max_points_per_module", settings.max_points_per_module, " must be ≥ 1");
  if (settings.decimals < 1 || settings.decimals > 6)
    return invalidField("decimals", settings.decimals, " must be in 1 … 6");
  if (!(settings.min_step_deg >= 0.0 && std::isfinite(settings.min_step_deg)))
    return invalidField("min_step_deg", settings.min_step_deg, " must be finite and ≥ 0");
  const auto& segments = settings.segment_velocity_percent;
  if (!segments.empty() && segments.size() + 1 != trajectory.size())
    return invalid(std::to_string(segments.size()) + " segment velocities for " +
                   std::to_string(trajectory.size()) + " points");
  for (std::size_t k = 0; k < segments.size(); ++k)
    if (!inPercent(segments[k]))
      return invalid("segment velocity " + std::to_string(k + 1) + " = " +
                     std::to_string(segments[k]) + " % must be in (0, 100]");
  for (int axis = 0; axis < 6; ++axis) {
    if (std::abs(settings.axes.sign[axis]) != 1.0)
      return invalid("axis A" + std::to_string(axis + 1) + ": the sign must be +1 or -1");
    if (!std::isfinite(settings.axes.offset_deg[axis]))
      return invalid("axis A" + std::to_string(axis + 1) + ": the offset is not finite");
  }
  return ok();
}

std::vector<double> retimedVelocityPercents(const Trajectory& trajectory,
                                            const Eigen::VectorXd& max_speed_rad_s) {
  std::vector<double> percents;
  if (trajectory.size() < 2) return percents;
  const TrajectoryInterpolant interpolant(trajectory);
  constexpr int kSamples = 32;
  for (std::size_t k = 0; k + 1 < trajectory.size(); ++k) {
    const double t0 = trajectory.waypoints[k].t_s, t1 = trajectory.waypoints[k + 1].t_s;
    double ratio = 0.0;
    for (int i = 0; i <= kSamples; ++i) {
      const Eigen::VectorXd v = interpolant.at(t0 + (t1 - t0) * i / kSamples).v;
      ratio = std::max(ratio, v.cwiseAbs().cwiseQuotient(max_speed_rad_s).maxCoeff());
    }
    percents.push_back(std::clamp(100.0 * ratio, 1.0, 100.0));
  }
  return percents;
}

namespace {

/// The points exportKrl() writes: every waypoint that moves some axis by more than
/// min_step_deg from the last one kept, and the last; each kept point's segment velocity is the
/// largest of the segments it replaces.
struct ThinnedPath {
  Trajectory trajectory;
  std::vector<double> segment_velocity_percent;
  int dropped = 0;
};

ThinnedPath thinPoints(const Trajectory& trajectory, const KrlSettings& settings) {
  ThinnedPath thin;
  thin.trajectory.metadata = trajectory.metadata;
  const auto& w = trajectory.waypoints;
  const auto& velocities = settings.segment_velocity_percent;
  const bool retimed = !velocities.empty();
  const double min_step_rad = settings.min_step_deg * M_PI / 180.0;
  thin.trajectory.waypoints.push_back(w.front());
  double merged_velocity = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (retimed) merged_velocity = std::max(merged_velocity, velocities[i - 1]);
    const bool last = i + 1 == w.size();
    const double step = (w[i].q - thin.trajectory.waypoints.back().q).cwiseAbs().maxCoeff();
    if (!last && !(step > min_step_rad)) {
      ++thin.dropped;
      continue;
    }
    thin.trajectory.waypoints.push_back(w[i]);
    if (retimed) thin.segment_velocity_percent.push_back(merged_velocity);
    merged_velocity = 0.0;
  }
  return thin;
}

}  // namespace

KrlProgram exportKrl(const Trajectory& input, const KrlSettings& input_settings) {
  if (const Result<void> valid = validateKrlExport(input, input_settings); !valid)
    throw LoadError("", 0, "KRL export", valid.error().text());
  ThinnedPath thin = thinPoints(input, input_settings);
  const Trajectory& trajectory = thin.trajectory;
  KrlSettings settings = input_settings;
  settings.segment_velocity_percent = std::move(thin.segment_velocity_percent);
  KrlProgram program;
  program.dropped_points = thin.dropped;
  if (thin.dropped > 0)
    program.notes.push_back(std::to_string(thin.dropped) + " of " + std::to_string(input.size()) +
                            " points dropped: within " + fixed(settings.min_step_deg, 3) +
                            "° of the point before in every axis");
  const std::size_t n = trajectory.size();
  const auto per_module = static_cast<std::size_t>(settings.max_points_per_module);
  // Points after the first go into the parts when they do not fit into one module.
  const bool split = n > per_module;
  const std::size_t parts = split ? (n - 1 + per_module - 1) / per_module : 0;
  const std::string suffix_example = split ? "_P" + std::to_string(parts) : "";
  const KrlIdentifier name =
      sanitizeKrlIdentifier(settings.program_name, 24 - suffix_example.size());
  if (name.changed)
    program.notes.push_back("program name '" + settings.program_name + "' became '" + name.name +
                            "' (KRL identifiers: " + name.reason + ")");
  program.program_name = name.name;
  const auto partName = [&](std::size_t part) {
    return name.name + "_P" + std::to_string(part + 1);
  };
  const bool approximate = settings.approximation_percent > 0.0;
  const std::string title =
      "; HandGuide trajectory \"" + commentText(trajectory.metadata.name) + "\" for " +
      commentText(trajectory.metadata.robot.empty() ? std::string("an unnamed robot")
                                                    : trajectory.metadata.robot);
  const bool retimed = !settings.segment_velocity_percent.empty() &&
                       settings.segment_velocity_percent.size() + 1 == n;
  std::string path_velocity =
      percent(retimed ? settings.segment_velocity_percent.front() : settings.velocity_percent);
  // The motion to point `index`, after its own velocity when the retimed velocities change.
  const auto motion = [&](TextFile& file, std::size_t index) {
    if (retimed) {
      const std::string velocity = percent(settings.segment_velocity_percent[index - 1]);
      if (velocity != path_velocity) file << "BAS(#VEL_PTP," + velocity + ")";
      path_velocity = velocity;
    }
    const bool last = index + 1 == n;
    file << "PTP " + pointName(index) + (approximate && !last ? " C_PTP" : "");
  };

  // Main program.
  TextFile src(settings.crlf), dat(settings.crlf);
  header(src);
  src << "DEF " + name.name + "( )" << title
      << "; " + std::to_string(n) + " points" +
             (split ? " in " + std::to_string(parts) + " parts" : "") +
             "; axis angles in degrees (A1 ... A6)"
      << ";FOLD INI"
      << "  ;FOLD BASISTECH INI"
      << "    GLOBAL INTERRUPT DECL 3 WHEN $STOPMESS==TRUE DO IR_STOPM ( )"
      << "    INTERRUPT ON 3"
      << "    BAS (#INITMOV,0 )"
      << "  ;ENDFOLD (BASISTECH INI)"
      << ";ENDFOLD (INI)"
      << ""
      << "; Approach the first point exactly and slowly (BCO run)"
      << "BAS(#VEL_PTP," + percent(settings.approach_velocity_percent) + ")"
      << "BAS(#ACC_PTP," + percent(settings.acceleration_percent) + ")"
      << "PTP " + pointName(0) << ""
      << "; The path"
      << "BAS(#VEL_PTP," + path_velocity + ")";
  if (approximate) src << "$APO.CPTP = " + percent(settings.approximation_percent);
  src << "$ADVANCE = 3";
  header(dat);
  dat << "DEFDAT " + name.name << ";FOLD EXTERNAL DECLARATIONS"
      << "EXT BAS (BAS_COMMAND :IN,REAL :IN )";
  if (split) {
    for (std::size_t part = 0; part < parts; ++part) {
      src << partName(part) + "( )";
      dat << "EXT " + partName(part) + " ( )";
    }
  } else {
    for (std::size_t i = 1; i < n; ++i) motion(src, i);
  }
  src << "END";
  dat << ";ENDFOLD (EXTERNAL DECLARATIONS)";
  dat << "DECL E6AXIS " + pointName(0) + "=" + e6axis(settings, trajectory.waypoints[0].q);
  if (!split)
    for (std::size_t i = 1; i < n; ++i)
      dat << "DECL E6AXIS " + pointName(i) + "=" + e6axis(settings, trajectory.waypoints[i].q);
  dat << "ENDDAT";
  program.files.push_back({name.name + ".src", src.text()});
  program.files.push_back({name.name + ".dat", dat.text()});

  // Parts: points 1 … n−1 in blocks of per_module.
  for (std::size_t part = 0; part < parts; ++part) {
    const std::size_t first = 1 + part * per_module;
    const std::size_t last = std::min(n, first + per_module);  // exclusive
    TextFile part_src(settings.crlf), part_dat(settings.crlf);
    header(part_src);
    part_src << "DEF " + partName(part) + "( )"
             << title + ", part " + std::to_string(part + 1) + " of " + std::to_string(parts) +
                    ": points " + std::to_string(first + 1) + " ... " + std::to_string(last);
    for (std::size_t i = first; i < last; ++i) motion(part_src, i);
    part_src << "END";
    header(part_dat);
    part_dat << "DEFDAT " + partName(part);
    for (std::size_t i = first; i < last; ++i)
      part_dat << "DECL E6AXIS " + pointName(i) + "=" + e6axis(settings, trajectory.waypoints[i].q);
    part_dat << "ENDDAT";
    program.files.push_back({partName(part) + ".src", part_src.text()});
    program.files.push_back({partName(part) + ".dat", part_dat.text()});
  }
  program.points = static_cast<int>(n);
  program.modules = static_cast<int>(1 + parts);
  if (split)
    program.notes.push_back(std::to_string(n) + " points: the first in " + name.name +
                            ", the rest in " + std::to_string(parts) + " parts of at most " +
                            std::to_string(per_module) + " points");
  return program;
}

void writeKrl(const KrlProgram& program, const std::filesystem::path& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw LoadError(directory.string(), 0, "KRL export", "cannot create: " + ec.message());
  for (const KrlFile& file : program.files) writeFileAtomically(directory / file.name, file.text);
}

// ---------------------------------------------------------------------------------------------
// Self-check

std::vector<std::string> checkKrlProgram(const std::vector<KrlFile>& files) {
  std::vector<std::string> problems;
  const std::string number = R"(-?[0-9]+\.[0-9]+)";
  const std::string ident = R"([A-Za-z_][A-Za-z0-9_]*)";
  std::string axis_pattern = R"(DECL E6AXIS ()" + ident + R"()=\{)";
  for (int a = 1; a <= 6; ++a) axis_pattern += "A" + std::to_string(a) + " " + number + ",";
  for (int e = 1; e <= 6; ++e)
    axis_pattern += "E" + std::to_string(e) + " " + number + (e < 6 ? "," : "");
  axis_pattern += R"(\})";
  const std::regex decl_re(axis_pattern);
  const std::regex def_re(R"(DEF ()" + ident + R"()\( \))");
  const std::regex defdat_re(R"(DEFDAT ()" + ident + R"())");
  const std::regex ptp_re(R"(PTP ()" + ident + R"()( C_PTP)?)");
  const std::regex call_re(R"(()" + ident + R"()\( \))");
  const std::regex ext_re(R"(EXT ()" + ident + R"() \( \))");
  const std::regex bas_re(R"(BAS\(#(VEL_PTP|ACC_PTP),([0-9]+(\.[0-9]+)?)\))");
  const std::regex apo_re(R"(\$APO\.CPTP = ([0-9]+(\.[0-9]+)?))");
  // The RSI program's forms (core/kuka/kuka_package.cpp): INT variables, the RSI calls with their
  // return value checked, RSI_MOVECORR().
  const std::regex decl_int_re(R"(DECL INT ()" + ident + R"())");
  const std::regex rsi_create_re(R"(()" + ident + R"x() = RSI_CREATE\("([A-Za-z0-9_]+)",()x" +
                                 ident + R"(),(TRUE|FALSE)\))");
  const std::regex rsi_on_re(R"(()" + ident +
                             R"() = RSI_ON\(#(ABSOLUTE|RELATIVE)(,#(IPO_FAST|IPO))?\))");
  const std::regex rsi_off_re(R"(()" + ident + R"() = RSI_OFF\(\))");
  const std::regex rsi_delete_re(R"(()" + ident + R"() = RSI_DELETE\(()" + ident + R"()\))");
  const std::regex if_rsiok_re(R"(IF \(()" + ident + R"() <> RSIOK\) THEN)");
  const std::set<std::string> fixed_lines = {
      "&ACCESS RVP",
      "&REL 1",
      "GLOBAL INTERRUPT DECL 3 WHEN $STOPMESS==TRUE DO IR_STOPM ( )",
      "INTERRUPT ON 3",
      "BAS (#INITMOV,0 )",
      "EXT BAS (BAS_COMMAND :IN,REAL :IN )",
      "$ADVANCE = 3",
      "END",
      "ENDDAT"};

  struct Module {
    std::string stem;  // as the file names spell it
    bool has_src = false, has_dat = false;
    std::set<std::string> points;                                 // declared in .dat (upper-case)
    std::set<std::string> externals;                              // EXT in .dat (upper-case)
    std::vector<std::pair<int, std::string>> used_points, calls;  // (line, name) from .src
  };
  std::map<std::string, Module> modules;  // by upper-case name

  for (const KrlFile& file : files) {
    const auto report = [&](int line, const std::string& problem) {
      problems.push_back(file.name + ":" + std::to_string(line) + ": " + problem);
    };
    const auto dot = file.name.rfind('.');
    const std::string stem = dot == std::string::npos ? file.name : file.name.substr(0, dot);
    const std::string extension = dot == std::string::npos ? "" : file.name.substr(dot + 1);
    if (extension != "src" && extension != "dat") {
      report(0, "the file is neither .src nor .dat");
      continue;
    }
    if (!isKrlIdentifier(stem)) report(0, "'" + stem + "' is not a KRL identifier");
    Module& module = modules[upper(stem)];
    module.stem = stem;
    (extension == "src" ? module.has_src : module.has_dat) = true;

    std::vector<std::string> lines;
    {
      std::string current;
      for (char c : file.text) {
        if (c == '\n') {
          if (!current.empty() && current.back() == '\r') current.pop_back();
          lines.push_back(current);
          current.clear();
        } else {
          current += c;
        }
      }
      if (!current.empty())
        report(static_cast<int>(lines.size()) + 1, "the last line is unterminated");
    }
    int opened = 0, closed = 0, folds = 0, ifs = 0;
    bool statements = false;              // an executable statement was seen (DECLs come first)
    std::set<std::string> int_variables;  // DECL INT (upper-case)
    std::vector<std::pair<int, std::string>> used_variables;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const int line_no = static_cast<int>(i) + 1;
      std::string line = lines[i];
      const auto start = line.find_first_not_of(' ');
      line = start == std::string::npos ? "" : line.substr(start);
      std::smatch m;
      if (line.empty()) continue;
      if (line.rfind(";FOLD", 0) == 0) {
        ++folds;
        continue;
      }
      if (line.rfind(";ENDFOLD", 0) == 0) {
        if (--folds < 0) report(line_no, ";ENDFOLD without ;FOLD");
        continue;
      }
      if (line[0] == ';') continue;  // comment
      if (opened > closed && closed == opened - 1 && (line == "END" || line == "ENDDAT")) {
        if ((line == "END") != (extension == "src")) report(line_no, line + " in a ." + extension);
        ++closed;
        continue;
      }
      if (opened == closed && opened > 0) {
        report(line_no, "statement after the end of the module: " + line);
        continue;
      }
      if (extension == "src" && std::regex_match(line, m, def_re)) {
        if (opened++) report(line_no, "a second DEF");
        if (upper(m[1]) != upper(stem))
          report(line_no, "DEF " + m[1].str() + " does not match the file name " + stem);
        continue;
      }
      if (extension == "dat" && std::regex_match(line, m, defdat_re)) {
        if (opened++) report(line_no, "a second DEFDAT");
        if (upper(m[1]) != upper(stem))
          report(line_no, "DEFDAT " + m[1].str() + " does not match the file name " + stem);
        continue;
      }
      if (line[0] == '&') {
        if (opened) report(line_no, "header line inside the module");
        if (!fixed_lines.count(line)) report(line_no, "unknown header line: " + line);
        continue;
      }
      if (!opened) {
        report(line_no, "statement before DEF/DEFDAT: " + line);
        continue;
      }
      if (fixed_lines.count(line) && line != "END" && line != "ENDDAT") {
        statements = statements || line.rfind("EXT ", 0) != 0;
        continue;
      }
      if (extension == "dat") {
        if (std::regex_match(line, m, decl_re)) {
          const std::string point = m[1];
          if (!isKrlIdentifier(point)) report(line_no, "'" + point + "' is not a KRL identifier");
          if (!module.points.insert(upper(point)).second)
            report(line_no, "point " + point + " is declared twice");
        } else if (std::regex_match(line, m, ext_re)) {
          module.externals.insert(upper(m[1]));
        } else {
          report(line_no, "unexpected declaration: " + line);
        }
        continue;
      }
      if (std::regex_match(line, m, decl_int_re)) {
        if (statements) report(line_no, "declaration after the first statement: " + line);
        if (!isKrlIdentifier(m[1])) report(line_no, "'" + m[1].str() + "' is not a KRL identifier");
        if (!int_variables.insert(upper(m[1])).second)
          report(line_no, "variable " + m[1].str() + " is declared twice");
        continue;
      }
      statements = true;
      if (std::regex_match(line, m, rsi_create_re)) {
        used_variables.emplace_back(line_no, upper(m[1]));
        used_variables.emplace_back(line_no, upper(m[3]));
      } else if (std::regex_match(line, m, rsi_on_re) || std::regex_match(line, m, rsi_off_re)) {
        used_variables.emplace_back(line_no, upper(m[1]));
      } else if (std::regex_match(line, m, rsi_delete_re)) {
        used_variables.emplace_back(line_no, upper(m[1]));
        used_variables.emplace_back(line_no, upper(m[2]));
      } else if (std::regex_match(line, m, if_rsiok_re)) {
        used_variables.emplace_back(line_no, upper(m[1]));
        ++ifs;
      } else if (line == "ENDIF") {
        if (--ifs < 0) report(line_no, "ENDIF without IF");
      } else if (line == "HALT") {
        if (ifs <= 0) report(line_no, "HALT outside an IF");
      } else if (line == "RSI_MOVECORR()") {
      } else if (std::regex_match(line, m, ptp_re)) {
        module.used_points.emplace_back(line_no, upper(m[1]));
      } else if (std::regex_match(line, m, bas_re)) {
        const double value = std::stod(m[2]);
        if (!(value > 0.0 && value <= 100.0))
          report(line_no,
                 "BAS(#" + m[1].str() + ") percentage " + m[2].str() + " is outside (0, 100]");
      } else if (std::regex_match(line, m, apo_re)) {
        const double value = std::stod(m[1]);
        if (!(value >= 1.0 && value <= 100.0))
          report(line_no, "$APO.CPTP = " + m[1].str() + " is outside [1, 100]");
      } else if (std::regex_match(line, m, call_re)) {
        if (!isKrlIdentifier(m[1])) report(line_no, "'" + m[1].str() + "' is not a KRL identifier");
        module.calls.emplace_back(line_no, upper(m[1]));
      } else {
        report(line_no, "unexpected statement: " + line);
      }
    }
    if (opened == 0) report(0, extension == "src" ? "no DEF" : "no DEFDAT");
    if (opened > closed)
      report(static_cast<int>(lines.size()),
             extension == "src" ? "DEF without END" : "DEFDAT without ENDDAT");
    if (folds > 0) report(static_cast<int>(lines.size()), ";FOLD without ;ENDFOLD");
    if (ifs > 0) report(static_cast<int>(lines.size()), "IF without ENDIF");
    for (const auto& [line_no, variable] : used_variables)
      if (!int_variables.count(variable))
        report(line_no, "variable " + variable + " is not declared (DECL INT)");
  }

  for (const auto& [key, module] : modules) {
    const std::string& name = module.stem;
    if (!module.has_src) problems.push_back(name + ": .dat without .src");
    if (!module.has_dat) problems.push_back(name + ": .src without .dat");
    for (const auto& [line, point] : module.used_points)
      if (!module.points.count(point))
        problems.push_back(name + ".src:" + std::to_string(line) + ": point " + point +
                           " is not declared in " + name + ".dat");
    for (const auto& [line, callee] : module.calls) {
      const auto it = modules.find(callee);
      if (it == modules.end() || !it->second.has_src)
        problems.push_back(name + ".src:" + std::to_string(line) + ": calls " + callee +
                           ", which is not part of the program");
      if (!module.externals.count(callee))
        problems.push_back(name + ".src:" + std::to_string(line) + ": calls " + callee +
                           " without an EXT declaration in " + name + ".dat");
    }
  }
  return problems;
}

}  // namespace hg
