#include "core/trajectory/trajectory_io.hpp"
#include "core/common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kDocumentFormat = "handguide-trajectory";
constexpr const char* kJournalFormat = "handguide-trajectory-journal";

// ---------------------------------------------------------------------------------------------
// Writing

ordered_json vectorJson(const Eigen::VectorXd& v) {
  ordered_json array = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

ordered_json metadataJson(const Trajectory& trajectory) {
  const TrajectoryMetadata& m = trajectory.metadata;
  return {{"name", m.name},
          {"robot", m.robot},
          {"joint_names", m.joint_names},
          {"units", {{"time", "s"}, {"position", "rad"}}},
          {"created", m.created_utc},
          {"source", m.source}};
}

ordered_json waypointJson(const Waypoint& waypoint) {
  ordered_json record = {{"t", waypoint.t_s}, {"q", vectorJson(waypoint.q)}};
  if (waypoint.measured.size() != 0) record["measured"] = vectorJson(waypoint.measured);
  return record;
}

void requireValid(const Trajectory& trajectory, const std::string& origin) {
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    throw LoadError(origin, 0, "trajectory", describe(problems.front()));
}

void appendNumber(std::string& out, double value) {
  char buffer[40];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// ---------------------------------------------------------------------------------------------
// Reading

/// 1-based line and column of byte offset `index` (0-based) in `text`.
std::pair<int, int> positionOf(const std::string& text, std::size_t index) {
  index = std::min(index, text.size());
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < index; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return {line, static_cast<int>(index - line_start) + 1};
}

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix.
std::string parseProblem(const std::string& what) {
  const auto column = what.find("column ");
  const auto colon = what.find(": ", column == std::string::npos ? 0 : column);
  if (colon != std::string::npos) return what.substr(colon + 2);
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

/// Parses JSON text; a syntax error throws LoadError with the line and column of the byte
/// where the parser stopped (`first_line` is the text's first line number in its file).
json parseJsonText(const std::string& text, const std::string& origin, int first_line = 1) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t index = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, column] = positionOf(text, index);
    throw LoadError(origin, line + first_line - 1, "column " + std::to_string(column),
                    parseProblem(e.what()));
  } catch (const json::exception& e) {
    // E.g. "number overflow parsing '1e999'" (out_of_range.406) carries no position: locate the
    // quoted token in the text.
    const std::string what = e.what();
    const std::string problem =
        what.substr(what.find("] ") == std::string::npos ? 0 : what.find("] ") + 2);
    const auto open = what.find('\'');
    const auto close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close != std::string::npos) {
      const auto at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) {
        const auto [line, column] = positionOf(text, at);
        throw LoadError(origin, line + first_line - 1, "column " + std::to_string(column), problem);
      }
    }
    throw LoadError(origin, 0, "JSON", problem);
  }
}

std::string shortDump(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

/// Reads typed values out of parsed JSON, throwing LoadError(origin, line, element, …).
struct Reader {
  const std::string& origin;
  int line = 0;

  [[noreturn]] void fail(const std::string& element, const std::string& problem) const {
    throw LoadError(origin, line, element, problem);
  }
  const json& member(const json& object, const char* key, const std::string& element) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(element, "is missing");
    return *it;
  }
  double number(const json& value, const std::string& element) const {
    if (!value.is_number())
      fail(element,
           std::string("expected a number, got ") + value.type_name() + " " + shortDump(value));
    return value.get<double>();
  }
  std::string string(const json& value, const std::string& element) const {
    if (!value.is_string())
      fail(element,
           std::string("expected a string, got ") + value.type_name() + " " + shortDump(value));
    return value.get<std::string>();
  }
  Eigen::VectorXd vector(const json& value, const std::string& element) const {
    if (!value.is_array())
      fail(element, std::string("expected an array of numbers, got ") + value.type_name());
    Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
    for (std::size_t i = 0; i < value.size(); ++i)
      v[static_cast<Eigen::Index>(i)] = number(value[i], element + "[" + std::to_string(i) + "]");
    return v;
  }
  std::string optionalString(const json& object, const char* key,
                             const std::string& element) const {
    const auto it = object.find(key);
    return it == object.end() ? std::string() : string(*it, element);
  }

  TrajectoryMetadata metadata(const json& value, const std::string& element) const {
    if (!value.is_object())
      fail(element, std::string("expected an object, got ") + value.type_name());
    TrajectoryMetadata m;
    m.name = optionalString(value, "name", element + ".name");
    m.robot = optionalString(value, "robot", element + ".robot");
    m.created_utc = optionalString(value, "created", element + ".created");
    m.source = optionalString(value, "source", element + ".source");
    const json& names = member(value, "joint_names", element + ".joint_names");
    if (!names.is_array())
      fail(element + ".joint_names",
           std::string("expected an array of strings, got ") + names.type_name());
    for (std::size_t i = 0; i < names.size(); ++i)
      m.joint_names.push_back(
          string(names[i], element + ".joint_names[" + std::to_string(i) + "]"));
    if (const auto units = value.find("units"); units != value.end()) {
      if (!units->is_object())
        fail(element + ".units", std::string("expected an object, got ") + units->type_name());
      const std::string time = optionalString(*units, "time", element + ".units.time");
      const std::string position = optionalString(*units, "position", element + ".units.position");
      if (!time.empty() && time != "s")
        fail(element + ".units.time", "'" + time + "' is not supported (only \"s\")");
      if (!position.empty() && position != "rad")
        fail(element + ".units.position", "'" + position + "' is not supported (only \"rad\")");
    }
    return m;
  }

  Interpolation interpolation(const json& object, const std::string& element) const {
    const auto it = object.find("interpolation");
    if (it == object.end()) return Interpolation::Pchip;
    const std::string name = string(*it, element);
    if (name == "pchip") return Interpolation::Pchip;
    if (name == "stop_at_waypoints") return Interpolation::StopAtWaypoints;
    if (name == "quintic") return Interpolation::Quintic;
    fail(element, "'" + name + "' is not one of \"pchip\", \"stop_at_waypoints\", \"quintic\"");
  }

  Waypoint waypoint(const json& value, const std::string& element) const {
    if (!value.is_object())
      fail(element, std::string("expected an object, got ") + value.type_name());
    Waypoint w;
    w.t_s = number(member(value, "t", element + ".t"), element + ".t");
    w.q = vector(member(value, "q", element + ".q"), element + ".q");
    if (const auto it = value.find("measured"); it != value.end())
      w.measured = vector(*it, element + ".measured");
    return w;
  }

  void schemaVersion(const json& object, const std::string& element) const {
    const json& version = member(object, "schema_version", element);
    if (!version.is_number_integer())
      fail(element, "expected an integer, got " + shortDump(version));
    const auto v = version.get<long long>();
    if (v < 1) fail(element, std::to_string(v) + " is not a schema version");
    if (v > kTrajectorySchemaVersion)
      fail(element, std::to_string(v) + " is newer than this HandGuide reads (" +
                        std::to_string(kTrajectorySchemaVersion) + ")");
  }
};

/// The element name of a structural problem inside a document.
std::string documentElement(const TrajectoryProblem& problem) {
  if (problem.waypoint < 0) return "metadata." + problem.field;
  return "waypoints[" + std::to_string(problem.waypoint) + "]." + problem.field;
}

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw LoadError(file.string(), 0, "file", std::string("cannot open: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A JSON object whose "format" is the journal's (a "format" of another type is not: json's
/// value() would throw a type_error there, which no caller expects; found by trajectory_fuzz).
bool hasJournalFormat(const json& header) {
  if (!header.is_object()) return false;
  const auto format = header.find("format");
  return format != header.end() && format->is_string() &&
         format->get_ref<const std::string&>() == kJournalFormat;
}

/// True when the first line of `text` is a journal header.
bool looksLikeJournal(const std::string& text) {
  const std::string first = text.substr(0, text.find('\n'));
  const json header = json::parse(first, nullptr, /*allow_exceptions=*/false);
  return hasJournalFormat(header);
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string trajectoryToJson(const Trajectory& trajectory) {
  requireValid(trajectory, "");
  std::string metadata = metadataJson(trajectory).dump(2);
  for (std::size_t i = 0; (i = metadata.find('\n', i)) != std::string::npos; i += 3)
    metadata.replace(i, 1, "\n  ");
  std::string text = "{\n  \"format\": \"" + std::string(kDocumentFormat) +
                     "\",\n  \"schema_version\": " + std::to_string(kTrajectorySchemaVersion) +
                     ",\n  \"metadata\": " + metadata + ",\n  \"interpolation\": \"" +
                     interpolationName(trajectory.interpolation) + "\",\n  \"waypoints\": [";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    text += i ? ",\n    " : "\n    ";
    text += waypointJson(trajectory.waypoints[i]).dump();
  }
  text += trajectory.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return text;
}

Trajectory parseTrajectoryJson(const std::string& text, const std::string& origin) {
  const json document = parseJsonText(text, origin);
  const Reader read{origin};
  if (!document.is_object())
    read.fail("document", std::string("expected a JSON object, got ") + document.type_name());
  const std::string format = read.string(read.member(document, "format", "format"), "format");
  if (format != kDocumentFormat)
    read.fail("format", "'" + format + "' is not \"" + kDocumentFormat + "\"");
  read.schemaVersion(document, "schema_version");
  Trajectory trajectory;
  trajectory.metadata = read.metadata(read.member(document, "metadata", "metadata"), "metadata");
  trajectory.interpolation = read.interpolation(document, "interpolation");
  const json& waypoints = read.member(document, "waypoints", "waypoints");
  if (!waypoints.is_array())
    read.fail("waypoints", std::string("expected an array, got ") + waypoints.type_name());
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    trajectory.waypoints.push_back(
        read.waypoint(waypoints[i], "waypoints[" + std::to_string(i) + "]"));
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    read.fail(documentElement(problems.front()), problems.front().reason);
  return trajectory;
}

void saveTrajectory(const Trajectory& trajectory, const std::filesystem::path& file) {
  requireValid(trajectory, file.string());
  writeFileAtomically(file, trajectoryToJson(trajectory));
}

Trajectory loadTrajectory(const std::filesystem::path& file) {
  const std::string text = readFile(file);
  if (looksLikeJournal(text)) return parseJournal(text, file.string()).trajectory;
  return parseTrajectoryJson(text, file.string());
}

// ---------------------------------------------------------------------------------------------
// Journal

std::string journalHeaderLine(const Trajectory& trajectory) {
  const ordered_json header = {{"format", kJournalFormat},
                               {"schema_version", kTrajectorySchemaVersion},
                               {"metadata", metadataJson(trajectory)},
                               {"interpolation", interpolationName(trajectory.interpolation)}};
  return header.dump() + "\n";
}

std::string journalWaypointLine(const Waypoint& waypoint) {
  return waypointJson(waypoint).dump() + "\n";
}

std::string journalEndLine(std::size_t waypoints) {
  return ordered_json({{"end", true}, {"waypoints", waypoints}}).dump() + "\n";
}

JournalRecovery parseJournal(const std::string& text, const std::string& origin) {
  JournalRecovery recovery;
  std::vector<std::pair<int, std::string>> lines;  // (line number, text)
  {
    std::size_t start = 0;
    int number = 1;
    while (start < text.size()) {
      const auto end = text.find('\n', start);
      lines.emplace_back(number++,
                         text.substr(start, end == std::string::npos ? text.npos : end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  const bool torn_tail = !text.empty() && text.back() != '\n';
  if (lines.empty() || (lines.size() == 1 && torn_tail))
    throw LoadError(origin, 1, "journal", "the header line is missing or incomplete");

  const json header = parseJsonText(lines[0].second, origin, 1);
  Reader read{origin, 1};
  if (!hasJournalFormat(header))
    read.fail("format", std::string("is not \"") + kJournalFormat + "\"");
  read.schemaVersion(header, "schema_version");
  recovery.trajectory.metadata =
      read.metadata(read.member(header, "metadata", "metadata"), "metadata");
  recovery.trajectory.interpolation = read.interpolation(header, "interpolation");

  std::vector<int> waypoint_lines;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto& [number, line] = lines[i];
    if (trim(line).empty()) continue;
    const bool last = i + 1 == lines.size();
    const json record = json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (record.is_discarded()) {
      if (last && torn_tail) {
        recovery.dropped_lines = 1;  // the write the crash interrupted
        break;
      }
      parseJsonText(line, origin, number);  // throws with the column
    }
    read.line = number;
    if (!record.is_object())
      read.fail("record", std::string("expected an object, got ") + record.type_name());
    if (record.contains("end")) {
      recovery.complete = true;
      break;
    }
    recovery.trajectory.waypoints.push_back(read.waypoint(record, "waypoint"));
    waypoint_lines.push_back(number);
  }
  if (const auto problems = validateTrajectory(recovery.trajectory); !problems.empty()) {
    const TrajectoryProblem& p = problems.front();
    read.line = p.waypoint >= 0 ? waypoint_lines[static_cast<std::size_t>(p.waypoint)] : 1;
    read.fail(p.waypoint >= 0 ? p.field : "metadata." + p.field, p.reason);
  }
  return recovery;
}

JournalRecovery recoverJournal(const std::filesystem::path& file) {
  return parseJournal(readFile(file), file.string());
}

// ---------------------------------------------------------------------------------------------
// CSV

std::string samplesToCsv(const std::vector<std::string>& joint_names,
                         const std::vector<Waypoint>& samples) {
  std::string text = "t";
  for (const auto& name : joint_names) text += "," + name;
  text += '\n';
  for (const Waypoint& w : samples) {
    appendNumber(text, w.t_s);
    for (Eigen::Index j = 0; j < w.q.size(); ++j) {
      text += ',';
      appendNumber(text, w.q[j]);
    }
    text += '\n';
  }
  return text;
}

std::string trajectoryToCsv(const Trajectory& trajectory) {
  requireValid(trajectory, "");
  return samplesToCsv(trajectory.metadata.joint_names, trajectory.waypoints);
}

Trajectory parseTrajectoryCsv(const std::string& input, const std::string& origin) {
  std::string_view text(input);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  Trajectory trajectory;
  trajectory.metadata.source = "csv";
  std::vector<std::string> columns;
  int number = 0, header_line = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    std::string_view line =
        text.substr(start, end == std::string_view::npos ? text.npos : end - start);
    ++number;
    start = end == std::string_view::npos ? text.size() + 1 : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty()) continue;
    const std::vector<std::string_view> fields = splitFields(line);
    if (columns.empty()) {
      for (const auto& field : fields) columns.emplace_back(field);
      header_line = number;
      if (columns[0] != "t")
        throw LoadError(origin, number, "column 1",
                        "the header must start with 't', got '" + columns[0] + "'");
      if (columns.size() < 2)
        throw LoadError(origin, number, "header", "names no joint columns after 't'");
      for (std::size_t c = 1; c < columns.size(); ++c) {
        if (columns[c].empty())
          throw LoadError(origin, number, "column " + std::to_string(c + 1),
                          "the joint name is empty");
        for (std::size_t d = 1; d < c; ++d)
          if (columns[d] == columns[c])
            throw LoadError(origin, number, "column " + std::to_string(c + 1),
                            "repeats the joint name '" + columns[c] + "'");
        trajectory.metadata.joint_names.push_back(columns[c]);
      }
      continue;
    }
    if (fields.size() != columns.size())
      throw LoadError(origin, number, "row",
                      "has " + std::to_string(fields.size()) + " values, the header has " +
                          std::to_string(columns.size()) + " columns");
    Waypoint w;
    w.q.resize(static_cast<Eigen::Index>(columns.size() - 1));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string element = "column " + std::to_string(c + 1) + " (" + columns[c] + ")";
      double value = 0.0;
      const auto* first = fields[c].data();
      const auto* last = first + fields[c].size();
      const auto [ptr, ec] = std::from_chars(first, last, value);
      if (fields[c].empty() || ec != std::errc() || ptr != last)
        throw LoadError(origin, number, element,
                        "'" + std::string(fields[c]) + "' is not a number");
      if (!std::isfinite(value))
        throw LoadError(origin, number, element,
                        "'" + std::string(fields[c]) + "' is not a finite number");
      if (c == 0)
        w.t_s = value;
      else
        w.q[static_cast<Eigen::Index>(c - 1)] = value;
    }
    if (w.t_s < 0.0)
      throw LoadError(origin, number, "column 1 (t)",
                      "time " + std::string(fields[0]) + " is negative");
    if (!trajectory.waypoints.empty() && !(w.t_s > trajectory.waypoints.back().t_s))
      throw LoadError(origin, number, "column 1 (t)",
                      "time " + std::string(fields[0]) + " does not come after the previous row's");
    trajectory.waypoints.push_back(std::move(w));
  }
  if (columns.empty()) throw LoadError(origin, 0, "header", "the file is empty");
  if (trajectory.waypoints.empty())
    throw LoadError(origin, header_line, "rows", "no data rows after the header");
  return trajectory;
}

Trajectory loadTrajectoryCsv(const std::filesystem::path& file) {
  return parseTrajectoryCsv(readFile(file), file.string());
}

}  // namespace hg
