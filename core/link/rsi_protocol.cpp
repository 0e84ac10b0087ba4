#include "core/link/rsi_protocol.hpp"

#include <charconv>
#include <cmath>

namespace hg::rsi {
namespace {

constexpr std::array<std::string_view, kAxisCount> kAxisNames = {"A1", "A2", "A3",
                                                                 "A4", "A5", "A6"};
constexpr std::array<std::string_view, kAxisCount> kPoseNames = {"X", "Y", "Z", "A", "B", "C"};
constexpr unsigned kAllAxes = (1u << kAxisCount) - 1;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool isNameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == ':' || c == '.' || c == '-';
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

/// A finite decimal number within ±kMaxAbsValue (surrounding whitespace and a '+' allowed).
bool parseDouble(std::string_view text, double& value) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  // from_chars also reads "inf"/"nan" and hex-free forms only; reject anything non-numeric early.
  const char first = text.front();
  if (!(first == '-' || first == '.' || (first >= '0' && first <= '9'))) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return false;
  return std::isfinite(value) && std::abs(value) <= kMaxAbsValue;
}

/// Decimal digits only (surrounding whitespace allowed), no overflow.
bool parseUnsigned(std::string_view text, std::uint64_t& value) {
  text = trim(text);
  if (text.empty() || text.front() < '0' || text.front() > '9') return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

int indexOf(const std::array<std::string_view, kAxisCount>& names, std::string_view name) {
  for (int i = 0; i < kAxisCount; ++i)
    if (names[i] == name) return i;
  return -1;
}

/// A read position over the datagram. Every read checks the end first.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : m_text(text) {}

  bool atEnd() const { return m_pos >= m_text.size(); }
  std::size_t offset() const { return m_pos; }
  char peek() const { return atEnd() ? '\0' : m_text[m_pos]; }
  bool startsWith(std::string_view prefix) const {
    return m_text.substr(m_pos, prefix.size()) == prefix;
  }
  /// True (and consumed) when the input continues with `prefix`.
  bool consume(std::string_view prefix) {
    if (!startsWith(prefix)) return false;
    m_pos += prefix.size();
    return true;
  }
  void skipSpace() {
    while (!atEnd() && isSpace(m_text[m_pos])) ++m_pos;
  }
  std::string_view name() {
    const std::size_t start = m_pos;
    while (!atEnd() && isNameChar(m_text[m_pos])) ++m_pos;
    return m_text.substr(start, m_pos - start);
  }
  /// Moves past the next `terminator`; false (at the end) when there is none.
  bool skipPast(std::string_view terminator) {
    const std::size_t found = m_text.find(terminator, m_pos);
    if (found == std::string_view::npos) {
      m_pos = m_text.size();
      return false;
    }
    m_pos = found + terminator.size();
    return true;
  }
  /// The text up to the next '<' (not consumed).
  std::string_view textUntilTag() {
    const std::size_t start = m_pos;
    while (!atEnd() && m_text[m_pos] != '<') ++m_pos;
    return m_text.substr(start, m_pos - start);
  }
  void advance() { ++m_pos; }

 private:
  std::string_view m_text;
  std::size_t m_pos = 0;
};

/// Parses one attribute list up to (not including) '/>' or '>', calling
/// `visit(name, value)` for each; stops at the first non-Ok status.
template <class Visit>
ParseStatus parseAttributes(Cursor& cursor, Visit&& visit) {
  while (true) {
    const std::size_t before = cursor.offset();
    cursor.skipSpace();
    if (cursor.atEnd()) return ParseStatus::Truncated;
    const char c = cursor.peek();
    if (c == '/' || c == '>') return ParseStatus::Ok;
    if (cursor.offset() == before) return ParseStatus::Malformed;  // attributes need spaces
    const std::string_view name = cursor.name();
    if (name.empty()) return ParseStatus::Malformed;
    cursor.skipSpace();
    if (cursor.atEnd()) return ParseStatus::Truncated;
    if (!cursor.consume("=")) return ParseStatus::Malformed;
    cursor.skipSpace();
    if (cursor.atEnd()) return ParseStatus::Truncated;
    const char quote = cursor.peek();
    if (quote != '"' && quote != '\'') return ParseStatus::Malformed;
    cursor.advance();
    const std::size_t start = cursor.offset();
    while (!cursor.atEnd() && cursor.peek() != quote) {
      if (cursor.peek() == '<') return ParseStatus::Malformed;
      cursor.advance();
    }
    if (cursor.atEnd()) return ParseStatus::Truncated;
    const std::size_t end = cursor.offset();
    cursor.advance();  // closing quote
    if (const ParseStatus status = visit(name, start, end); status != ParseStatus::Ok)
      return status;
  }
}

/// Skips comments and processing instructions at the cursor (none is fine).
ParseStatus skipMisc(Cursor& cursor) {
  while (true) {
    cursor.skipSpace();
    if (cursor.consume("<!--")) {
      if (!cursor.skipPast("-->")) return ParseStatus::Truncated;
    } else if (cursor.consume("<?")) {
      if (!cursor.skipPast("?>")) return ParseStatus::Truncated;
    } else {
      return ParseStatus::Ok;
    }
  }
}

/// After the start tag of an unknown element `name` (its '>' consumed): skips its content and
/// end tag, nested elements included.
ParseStatus skipElement(Cursor& cursor, std::string_view name) {
  std::array<std::string_view, kMaxDepth> open{};
  int depth = 0;
  open[depth++] = name;
  while (depth > 0) {
    cursor.textUntilTag();
    if (cursor.atEnd()) return ParseStatus::Truncated;
    if (cursor.consume("<!--")) {
      if (!cursor.skipPast("-->")) return ParseStatus::Truncated;
      continue;
    }
    if (cursor.consume("<![CDATA[")) {
      if (!cursor.skipPast("]]>")) return ParseStatus::Truncated;
      continue;
    }
    if (cursor.consume("</")) {
      const std::string_view end = cursor.name();
      cursor.skipSpace();
      if (cursor.atEnd()) return ParseStatus::Truncated;
      if (end != open[depth - 1] || !cursor.consume(">")) return ParseStatus::Malformed;
      --depth;
      continue;
    }
    cursor.advance();  // '<'
    const std::string_view child = cursor.name();
    if (child.empty()) return cursor.atEnd() ? ParseStatus::Truncated : ParseStatus::Malformed;
    const ParseStatus status = parseAttributes(
        cursor, [](std::string_view, std::size_t, std::size_t) { return ParseStatus::Ok; });
    if (status != ParseStatus::Ok) return status;
    if (cursor.consume("/>")) continue;
    if (!cursor.consume(">"))
      return cursor.atEnd() ? ParseStatus::Truncated : ParseStatus::Malformed;
    if (depth == kMaxDepth) return ParseStatus::TooDeep;
    open[depth++] = child;
  }
  return ParseStatus::Ok;
}

/// Checks the raw bytes: size, control characters (trailing NULs, as fixed-size senders pad,
/// are cut off). Returns the text to parse through `text`.
ParseStatus checkBytes(std::string_view datagram, std::string_view& text, std::size_t& offset) {
  if (datagram.empty()) return ParseStatus::Empty;
  if (datagram.size() > kMaxDatagramBytes) return ParseStatus::TooLarge;
  while (!datagram.empty() && datagram.back() == '\0') datagram.remove_suffix(1);
  if (datagram.empty()) return ParseStatus::BinaryGarbage;
  for (std::size_t i = 0; i < datagram.size(); ++i) {
    const auto byte = static_cast<unsigned char>(datagram[i]);
    if ((byte < 0x20 && !isSpace(datagram[i])) || byte == 0x7f) {
      offset = i;
      return ParseStatus::BinaryGarbage;
    }
  }
  text = datagram;
  return ParseStatus::Ok;
}

/// The document skeleton both roots share: prolog, root start tag, direct children, root end
/// tag, nothing but whitespace or comments after it. The visitor `v` provides:
///   ParseStatus rootAttribute(name, value)
///   ParseStatus open(name, int& id)          (id < 0: unknown, skipped)
///   ParseStatus attribute(id, name, value)
///   ParseStatus text(id, text)               (content of a known element)
///   ParseStatus close(id)
///   ParseStatus finish()
template <class Visitor>
ParseStatus parseDocument(std::string_view datagram, std::string_view root, Visitor& v,
                          std::size_t& offset) {
  std::string_view text;
  if (const ParseStatus status = checkBytes(datagram, text, offset); status != ParseStatus::Ok)
    return status;
  Cursor cursor(text);
  auto fail = [&](ParseStatus status) {
    offset = cursor.offset();
    return status;
  };
  auto value = [&](std::size_t start, std::size_t end) { return text.substr(start, end - start); };

  if (ParseStatus status = skipMisc(cursor); status != ParseStatus::Ok) return fail(status);
  if (cursor.atEnd()) return fail(ParseStatus::NotXml);
  if (!cursor.consume("<")) return fail(ParseStatus::NotXml);
  const std::string_view root_name = cursor.name();
  if (root_name.empty()) return fail(cursor.atEnd() ? ParseStatus::Truncated : ParseStatus::NotXml);
  if (root_name != root) return fail(ParseStatus::WrongRoot);
  ParseStatus status =
      parseAttributes(cursor, [&](std::string_view name, std::size_t s, std::size_t e) {
        return v.rootAttribute(name, value(s, e));
      });
  if (status != ParseStatus::Ok) return fail(status);
  if (cursor.consume("/>")) {
    // An empty root: nothing inside (finish() reports what is missing).
  } else {
    if (!cursor.consume(">")) return fail(ParseStatus::Malformed);
    while (true) {
      if (!trim(cursor.textUntilTag()).empty()) return fail(ParseStatus::Malformed);
      if (cursor.atEnd()) return fail(ParseStatus::Truncated);
      if (cursor.consume("<!--")) {
        if (!cursor.skipPast("-->")) return fail(ParseStatus::Truncated);
        continue;
      }
      if (cursor.consume("</")) {
        const std::string_view end = cursor.name();
        cursor.skipSpace();
        if (cursor.atEnd()) return fail(ParseStatus::Truncated);
        if (end != root || !cursor.consume(">")) return fail(ParseStatus::Malformed);
        break;
      }
      cursor.advance();  // '<'
      const std::string_view name = cursor.name();
      if (name.empty())
        return fail(cursor.atEnd() ? ParseStatus::Truncated : ParseStatus::Malformed);
      int id = -1;
      if ((status = v.open(name, id)) != ParseStatus::Ok) return fail(status);
      status =
          parseAttributes(cursor, [&](std::string_view attribute, std::size_t s, std::size_t e) {
            return id < 0 ? ParseStatus::Ok : v.attribute(id, attribute, value(s, e));
          });
      if (status != ParseStatus::Ok) return fail(status);
      if (cursor.consume("/>")) {
        if (id >= 0 && (status = v.close(id)) != ParseStatus::Ok) return fail(status);
        continue;
      }
      if (!cursor.consume(">"))
        return fail(cursor.atEnd() ? ParseStatus::Truncated : ParseStatus::Malformed);
      if (id < 0) {
        if ((status = skipElement(cursor, name)) != ParseStatus::Ok) return fail(status);
        continue;
      }
      // A known element holds text only.
      const std::string_view content = cursor.textUntilTag();
      if (cursor.atEnd()) return fail(ParseStatus::Truncated);
      if (!cursor.consume("</")) return fail(ParseStatus::Malformed);
      const std::string_view end = cursor.name();
      cursor.skipSpace();
      if (cursor.atEnd()) return fail(ParseStatus::Truncated);
      if (end != name || !cursor.consume(">")) return fail(ParseStatus::Malformed);
      if ((status = v.text(id, content)) != ParseStatus::Ok) return fail(status);
      if ((status = v.close(id)) != ParseStatus::Ok) return fail(status);
    }
  }
  if ((status = skipMisc(cursor)) != ParseStatus::Ok) return fail(status);
  if (!cursor.atEnd()) return fail(ParseStatus::Malformed);
  if ((status = v.finish()) != ParseStatus::Ok) return fail(status);
  offset = cursor.offset();
  return ParseStatus::Ok;
}

/// Six named numbers (A1..A6 or X..C) collected into an array with a bit per name seen.
struct NamedValues {
  const std::array<std::string_view, kAxisCount>* names;
  Axes* values;
  unsigned seen = 0;

  ParseStatus attribute(std::string_view name, std::string_view text) {
    const int i = indexOf(*names, name);
    if (i < 0) return ParseStatus::Ok;  // unknown attribute
    if (seen & (1u << i)) return ParseStatus::Duplicate;
    if (!parseDouble(text, (*values)[i])) return ParseStatus::BadNumber;
    seen |= 1u << i;
    return ParseStatus::Ok;
  }
  ParseStatus close() const {
    return seen == kAllAxes ? ParseStatus::Ok : ParseStatus::MissingAttribute;
  }
};

class RobotVisitor {
 public:
  explicit RobotVisitor(RobotPacket& packet)
      : m_packet(packet),
        m_values{{{&kPoseNames, &packet.ist},
                  {&kPoseNames, &packet.sol},
                  {&kAxisNames, &packet.actual_deg},
                  {&kAxisNames, &packet.setpoint_deg}}} {}

  ParseStatus rootAttribute(std::string_view, std::string_view) { return ParseStatus::Ok; }

  ParseStatus open(std::string_view name, int& id) {
    static constexpr std::array<std::string_view, kElementCount> kNames = {
        "RIst", "RSol", "AIPos", "ASPos", "Delay", "IPOC"};
    id = -1;
    for (int i = 0; i < kElementCount; ++i)
      if (kNames[i] == name) id = i;
    if (id < 0) return ParseStatus::Ok;
    if (m_seen & (1u << id)) return ParseStatus::Duplicate;
    m_seen |= 1u << id;
    return ParseStatus::Ok;
  }

  ParseStatus attribute(int id, std::string_view name, std::string_view text) {
    if (id < kDelay) return m_values[id].attribute(name, text);
    if (id == kDelay && name == "D") {
      if (m_packet.has_delay) return ParseStatus::Duplicate;
      if (!parseUnsigned(text, m_packet.delay)) return ParseStatus::BadNumber;
      m_packet.has_delay = true;
    }
    return ParseStatus::Ok;
  }

  ParseStatus text(int id, std::string_view content) {
    if (id == kIpoc) {
      if (!parseUnsigned(content, m_packet.ipoc)) return ParseStatus::BadNumber;
      m_ipoc_read = true;
      return ParseStatus::Ok;
    }
    return trim(content).empty() ? ParseStatus::Ok : ParseStatus::Malformed;
  }

  ParseStatus close(int id) {
    if (id < kDelay) return m_values[id].close();
    if (id == kDelay && !m_packet.has_delay) return ParseStatus::MissingAttribute;
    if (id == kIpoc && !m_ipoc_read) return ParseStatus::BadNumber;  // <IPOC/> has no stamp
    return ParseStatus::Ok;
  }

  ParseStatus finish() {
    if (!m_ipoc_read) return ParseStatus::MissingIpoc;
    m_packet.has_ist = m_seen & (1u << 0);
    m_packet.has_sol = m_seen & (1u << 1);
    m_packet.has_actual = m_seen & (1u << 2);
    m_packet.has_setpoint = m_seen & (1u << 3);
    return ParseStatus::Ok;
  }

 private:
  static constexpr int kElementCount = 6, kDelay = 4, kIpoc = 5;
  RobotPacket& m_packet;
  std::array<NamedValues, 4> m_values;
  unsigned m_seen = 0;
  bool m_ipoc_read = false;
};

class SensorVisitor {
 public:
  explicit SensorVisitor(SensorAnswer& answer)
      : m_answer(answer), m_ak{&kAxisNames, &answer.correction_deg} {}

  ParseStatus rootAttribute(std::string_view name, std::string_view value) {
    if (name == "Type") m_answer.type = value;
    return ParseStatus::Ok;
  }

  ParseStatus open(std::string_view name, int& id) {
    id = name == "AK" ? kAk : name == "IPOC" ? kIpoc : -1;
    if (id < 0) return ParseStatus::Ok;
    if (m_seen & (1u << id)) return ParseStatus::Duplicate;
    m_seen |= 1u << id;
    return ParseStatus::Ok;
  }

  ParseStatus attribute(int id, std::string_view name, std::string_view text) {
    return id == kAk ? m_ak.attribute(name, text) : ParseStatus::Ok;
  }

  ParseStatus text(int id, std::string_view content) {
    if (id == kIpoc) {
      if (!parseUnsigned(content, m_answer.ipoc)) return ParseStatus::BadNumber;
      m_ipoc_read = true;
      return ParseStatus::Ok;
    }
    return trim(content).empty() ? ParseStatus::Ok : ParseStatus::Malformed;
  }

  ParseStatus close(int id) {
    if (id == kAk) return m_ak.close();
    return m_ipoc_read ? ParseStatus::Ok : ParseStatus::BadNumber;
  }

  ParseStatus finish() const {
    if (!m_ipoc_read) return ParseStatus::MissingIpoc;
    if (!(m_seen & (1u << kAk))) return ParseStatus::MissingCorrection;
    return ParseStatus::Ok;
  }

 private:
  static constexpr int kAk = 0, kIpoc = 1;
  SensorAnswer& m_answer;
  NamedValues m_ak;
  unsigned m_seen = 0;
  bool m_ipoc_read = false;
};

/// Appends text and numbers to a fixed buffer; remembers overflow.
class Writer {
 public:
  explicit Writer(std::span<char> out)
      : m_begin(out.data()), m_pos(out.data()), m_end(out.data() + out.size()) {}

  void put(std::string_view text) {
    if (!m_ok || static_cast<std::size_t>(m_end - m_pos) < text.size()) {
      m_ok = false;
      return;
    }
    for (const char c : text) *m_pos++ = c;
  }
  void fixed(double value) {
    if (std::abs(value) < 0.5e-6) value = 0.0;  // never "-0.000000"
    write(std::to_chars(m_pos, m_end, value, std::chars_format::fixed, kAnswerDecimals));
  }
  void integer(std::uint64_t value) { write(std::to_chars(m_pos, m_end, value)); }
  void values(std::string_view element, const std::array<std::string_view, kAxisCount>& names,
              const Axes& values) {
    put("<");
    put(element);
    for (int i = 0; i < kAxisCount; ++i) {
      put(" ");
      put(names[i]);
      put("=\"");
      fixed(values[i]);
      put("\"");
    }
    put("/>");
  }
  std::size_t size() const { return m_ok ? static_cast<std::size_t>(m_pos - m_begin) : 0; }

 private:
  void write(std::to_chars_result result) {
    if (!m_ok || result.ec != std::errc()) {
      m_ok = false;
      return;
    }
    m_pos = result.ptr;
  }

  char* m_begin;
  char* m_pos;
  char* m_end;
  bool m_ok = true;
};

bool finiteWithinRange(const Axes& values) {
  for (const double value : values)
    if (!std::isfinite(value) || std::abs(value) > kMaxAbsValue) return false;
  return true;
}

}  // namespace

const char* toString(ParseStatus status) {
  switch (status) {
    case ParseStatus::Ok:
      return "ok";
    case ParseStatus::Empty:
      return "empty";
    case ParseStatus::TooLarge:
      return "too large";
    case ParseStatus::BinaryGarbage:
      return "binary garbage";
    case ParseStatus::NotXml:
      return "not XML";
    case ParseStatus::WrongRoot:
      return "wrong root element";
    case ParseStatus::Truncated:
      return "truncated";
    case ParseStatus::Malformed:
      return "malformed";
    case ParseStatus::TooDeep:
      return "nested too deep";
    case ParseStatus::BadNumber:
      return "bad number";
    case ParseStatus::MissingAttribute:
      return "missing attribute";
    case ParseStatus::Duplicate:
      return "duplicate element or attribute";
    case ParseStatus::MissingIpoc:
      return "missing IPOC";
    case ParseStatus::MissingCorrection:
      return "missing AK";
  }
  return "unknown";
}

RobotPacketParse parseRobotPacket(std::string_view datagram) {
  RobotPacketParse result;
  RobotVisitor visitor(result.packet);
  result.status = parseDocument(datagram, "Rob", visitor, result.offset);
  if (result.status != ParseStatus::Ok) result.packet = RobotPacket{};
  return result;
}

SensorAnswerParse parseSensorAnswer(std::string_view datagram) {
  SensorAnswerParse result;
  result.answer.type = {};
  SensorVisitor visitor(result.answer);
  result.status = parseDocument(datagram, "Sen", visitor, result.offset);
  if (result.status != ParseStatus::Ok) result.answer = SensorAnswer{{}, {}, 0};
  return result;
}

std::size_t formatSensorAnswer(const SensorAnswer& answer, std::span<char> out) {
  if (!isValidSenType(answer.type) || !finiteWithinRange(answer.correction_deg)) return 0;
  Writer writer(out);
  writer.put("<Sen Type=\"");
  writer.put(answer.type);
  writer.put("\">");
  writer.values("AK", kAxisNames, answer.correction_deg);
  writer.put("<IPOC>");
  writer.integer(answer.ipoc);
  writer.put("</IPOC></Sen>");
  return writer.size();
}

std::size_t formatRobotPacket(const RobotPacket& packet, std::span<char> out, bool extras) {
  for (const auto& [present, values] :
       {std::pair{packet.has_ist, &packet.ist}, std::pair{packet.has_sol, &packet.sol},
        std::pair{packet.has_actual, &packet.actual_deg},
        std::pair{packet.has_setpoint, &packet.setpoint_deg}})
    if (present && !finiteWithinRange(*values)) return 0;
  Writer writer(out);
  writer.put("<Rob TYPE=\"KUKA\">");
  if (packet.has_ist) writer.values("RIst", kPoseNames, packet.ist);
  if (packet.has_sol) writer.values("RSol", kPoseNames, packet.sol);
  if (packet.has_actual) writer.values("AIPos", kAxisNames, packet.actual_deg);
  if (extras)
    writer.put("<EIPos E1=\"0.0\" E2=\"0.0\" E3=\"0.0\" E4=\"0.0\" E5=\"0.0\" E6=\"0.0\"/>");
  if (packet.has_setpoint) writer.values("ASPos", kAxisNames, packet.setpoint_deg);
  if (extras) writer.put("<Tech C11=\"0\" C12=\"0\" T21=\"1.09\"/><DiL>0</DiL>");
  if (packet.has_delay) {
    writer.put("<Delay D=\"");
    writer.integer(packet.delay);
    writer.put("\"/>");
  }
  writer.put("<IPOC>");
  writer.integer(packet.ipoc);
  writer.put("</IPOC></Rob>");
  return writer.size();
}

std::optional<std::uint64_t> salvageIpoc(std::string_view datagram) {
  if (datagram.size() > kMaxDatagramBytes) return std::nullopt;
  const std::size_t open = datagram.find("<IPOC>");
  if (open == std::string_view::npos) return std::nullopt;
  const std::size_t start = open + 6;
  const std::size_t close = datagram.find("</IPOC>", start);
  if (close == std::string_view::npos) return std::nullopt;
  std::uint64_t ipoc = 0;
  if (!parseUnsigned(datagram.substr(start, close - start), ipoc)) return std::nullopt;
  return ipoc;
}

bool isValidSenType(std::string_view type) {
  if (type.empty() || type.size() > 32) return false;
  for (const char c : type)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      return false;
  return true;
}

}  // namespace hg::rsi
