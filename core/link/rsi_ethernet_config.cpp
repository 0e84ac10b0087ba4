#include "core/link/rsi_ethernet_config.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {
namespace {

constexpr std::array<const char*, 6> kPose = {"X", "Y", "Z", "A", "B", "C"};
constexpr std::array<const char*, 6> kAxisNames = {"A1", "A2", "A3", "A4", "A5", "A6"};
constexpr std::array<const char*, 6> kExternal = {"E1", "E2", "E3", "E4", "E5", "E6"};

/// What a DEF_ tag (a controller value, INDX="INTERNAL") puts into the packet.
struct InternalValue {
  const char* tag;
  const char* element;
  const std::array<const char*, 6>* attributes;  ///< null: the element's own table below
};
constexpr std::array<InternalValue, 8> kInternal = {{{"DEF_RIst", "RIst", &kPose},
                                                     {"DEF_RSol", "RSol", &kPose},
                                                     {"DEF_AIPos", "AIPos", &kAxisNames},
                                                     {"DEF_ASPos", "ASPos", &kAxisNames},
                                                     {"DEF_EIPos", "EIPos", &kExternal},
                                                     {"DEF_ESPos", "ESPos", &kExternal},
                                                     {"DEF_MACur", "MACur", &kAxisNames},
                                                     {"DEF_MECur", "MECur", &kExternal}}};

std::string trimmed(const char* text) {
  std::string s = text ? text : "";
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::vector<RsiConfigElement> readElements(const tinyxml2::XMLElement* root, const char* section,
                                           const std::string& file) {
  std::vector<RsiConfigElement> elements;
  const tinyxml2::XMLElement* block = root->FirstChildElement(section);
  if (block == nullptr) return elements;
  const tinyxml2::XMLElement* list = block->FirstChildElement("ELEMENTS");
  if (list == nullptr) return elements;
  for (const auto* e = list->FirstChildElement("ELEMENT"); e;
       e = e->NextSiblingElement("ELEMENT")) {
    RsiConfigElement element;
    element.tag = trimmed(e->Attribute("TAG"));
    element.type = trimmed(e->Attribute("TYPE"));
    element.index = trimmed(e->Attribute("INDX"));
    const std::string where = std::string(section) + " ELEMENT";
    if (element.tag.empty())
      throw LoadError(file, e->GetLineNum(), where, "TAG is missing or empty");
    if (const char* holdon = e->Attribute("HOLDON")) {
      const std::string value = trimmed(holdon);
      if (value != "0" && value != "1")
        throw LoadError(file, e->GetLineNum(), where + " " + element.tag,
                        "HOLDON = '" + value + "' must be 0 or 1");
      element.holdon = value == "1" ? 1 : 0;
    }
    elements.push_back(element);
  }
  return elements;
}

/// Groups tags into packet elements, in the order they first appear.
std::vector<RsiPacketElement> layoutOf(const std::vector<RsiConfigElement>& elements) {
  std::vector<RsiPacketElement> layout;
  auto element = [&](const std::string& name) -> RsiPacketElement& {
    for (RsiPacketElement& e : layout)
      if (e.name == name) return e;
    layout.push_back({name, {}, false});
    return layout.back();
  };
  auto add = [](RsiPacketElement& e, const std::string& attribute) {
    if (std::find(e.attributes.begin(), e.attributes.end(), attribute) == e.attributes.end())
      e.attributes.push_back(attribute);
  };
  for (const RsiConfigElement& c : elements) {
    const auto internal = std::find_if(kInternal.begin(), kInternal.end(),
                                       [&](const InternalValue& v) { return c.tag == v.tag; });
    if (internal != kInternal.end()) {
      RsiPacketElement& e = element(internal->element);
      for (const char* attribute : *internal->attributes) add(e, attribute);
      continue;
    }
    if (c.tag == "DEF_Delay") {
      add(element("Delay"), "D");
      continue;
    }
    std::string tag = c.tag;
    if (tag.rfind("DEF_", 0) == 0) tag = tag.substr(4);
    const auto dot = tag.find('.');
    if (c.tag.rfind("DEF_Tech.", 0) == 0) {
      // A technology parameter group (e.g. DEF_Tech.C1): <Tech C11=".." … C110=".."/>.
      RsiPacketElement& e = element("Tech");
      for (int k = 1; k <= 10; ++k) add(e, tag.substr(dot + 1) + std::to_string(k));
    } else if (dot == std::string::npos) {
      element(tag).text = true;
    } else {
      add(element(tag.substr(0, dot)), tag.substr(dot + 1));
    }
  }
  for (RsiPacketElement& e : layout)
    if (!e.attributes.empty()) e.text = false;
  return layout;
}

/// Appends to a fixed buffer; remembers overflow.
class ConfigWriter {
 public:
  explicit ConfigWriter(std::span<char> out) : m_pos(out.data()), m_end(out.data() + out.size()) {
    m_begin = m_pos;
  }
  void put(std::string_view text) {
    if (!m_ok || static_cast<std::size_t>(m_end - m_pos) < text.size()) {
      m_ok = false;
      return;
    }
    m_pos = std::copy(text.begin(), text.end(), m_pos);
  }
  void number(double value) {
    if (std::abs(value) < 0.5e-6) value = 0.0;
    step(std::to_chars(m_pos, m_end, value, std::chars_format::fixed, rsi::kAnswerDecimals));
  }
  void integer(std::uint64_t value) { step(std::to_chars(m_pos, m_end, value)); }
  std::size_t size() const { return m_ok ? static_cast<std::size_t>(m_pos - m_begin) : 0; }

 private:
  void step(std::to_chars_result r) {
    if (!m_ok || r.ec != std::errc()) {
      m_ok = false;
      return;
    }
    m_pos = r.ptr;
  }
  char* m_begin;
  char* m_pos;
  char* m_end;
  bool m_ok = true;
};

/// The packet's value of `element.attribute`, when it carries one.
bool knownValue(const rsi::RobotPacket& p, std::string_view element, std::string_view attribute,
                double& value) {
  const rsi::Axes* values = nullptr;
  const std::array<const char*, 6>* names = &kAxisNames;
  if (element == "RIst" && p.has_ist) {
    values = &p.ist;
    names = &kPose;
  } else if (element == "RSol" && p.has_sol) {
    values = &p.sol;
    names = &kPose;
  } else if (element == "AIPos" && p.has_actual) {
    values = &p.actual_deg;
  } else if (element == "ASPos" && p.has_setpoint) {
    values = &p.setpoint_deg;
  }
  if (values == nullptr) return false;
  for (std::size_t i = 0; i < names->size(); ++i)
    if (attribute == (*names)[i]) {
      value = (*values)[i];
      return std::isfinite(value);
    }
  return false;
}

/// The start tag `<name …>` of an element in `text`, or empty.
std::string_view startTag(std::string_view text, std::string_view name) {
  std::size_t from = 0;
  while (true) {
    const std::size_t at = text.find(name, from);
    if (at == std::string_view::npos) return {};
    from = at + 1;
    const std::size_t after = at + name.size();
    if (at == 0 || text[at - 1] != '<' || after >= text.size()) continue;
    const char next = text[after];
    if (next != ' ' && next != '/' && next != '>' && next != '\t' && next != '\n' && next != '\r')
      continue;
    const std::size_t end = text.find('>', after);
    if (end == std::string_view::npos) return {};
    return text.substr(at, end - at);
  }
}

bool hasAttribute(std::string_view tag, std::string_view attribute) {
  std::size_t from = 0;
  while (true) {
    const std::size_t at = tag.find(attribute, from);
    if (at == std::string_view::npos) return false;
    from = at + 1;
    const char before = at > 0 ? tag[at - 1] : '\0';
    std::size_t after = at + attribute.size();
    while (after < tag.size() && (tag[after] == ' ' || tag[after] == '\t')) ++after;
    if ((before == ' ' || before == '\t' || before == '\n' || before == '\r') &&
        after < tag.size() && tag[after] == '=')
      return true;
  }
}

}  // namespace

bool isIpv4Address(const std::string& text) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t j = text.find('.', i);
    if (j == std::string::npos) j = text.size();
    const std::string part = text.substr(i, j - i);
    if (part.empty() || part.size() > 3 || !std::all_of(part.begin(), part.end(), ::isdigit) ||
        std::stoi(part) > 255)
      return false;
    ++parts;
    i = j + 1;
  }
  return parts == 4;
}

RsiEthernetConfig parseRsiEthernetConfig(const std::string& text, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw LoadError(file, doc.ErrorLineNum(), "XML", doc.ErrorStr() ? doc.ErrorStr() : "invalid");
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "ROOT")
    throw LoadError(
        file, root ? root->GetLineNum() : 0, "ROOT",
        std::string("the root element must be <ROOT>, not <") + (root ? root->Name() : "") + ">");
  const tinyxml2::XMLElement* cfg = root->FirstChildElement("CONFIG");
  if (cfg == nullptr) throw LoadError(file, root->GetLineNum(), "CONFIG", "missing");
  auto value = [&](const char* name, bool required) -> std::string {
    const tinyxml2::XMLElement* e = cfg->FirstChildElement(name);
    if (e == nullptr) {
      if (required)
        throw LoadError(file, cfg->GetLineNum(), std::string("CONFIG ") + name, "missing");
      return {};
    }
    return trimmed(e->GetText());
  };
  auto line = [&](const char* name) {
    const tinyxml2::XMLElement* e = cfg->FirstChildElement(name);
    return e ? e->GetLineNum() : cfg->GetLineNum();
  };
  RsiEthernetConfig config;
  config.ip_number = value("IP_NUMBER", true);
  if (!isIpv4Address(config.ip_number))
    throw LoadError(file, line("IP_NUMBER"), "IP_NUMBER",
                    "'" + config.ip_number + "' is not an IPv4 address");
  const std::string port = value("PORT", true);
  int parsed = 0;
  const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), parsed);
  if (error != std::errc() || end != port.data() + port.size() || parsed < 1 || parsed > 65535)
    throw LoadError(file, line("PORT"), "PORT", "'" + port + "' must be a port in 1..65535");
  config.port = parsed;
  config.sen_type = value("SENTYPE", true);
  if (!rsi::isValidSenType(config.sen_type))
    throw LoadError(file, line("SENTYPE"), "SENTYPE",
                    "'" + config.sen_type + "' must be 1-32 letters, digits or '_'");
  const std::string only_send = value("ONLYSEND", false);
  if (only_send == "TRUE" || only_send == "true")
    config.only_send = true;
  else if (!only_send.empty() && only_send != "FALSE" && only_send != "false")
    throw LoadError(file, line("ONLYSEND"), "ONLYSEND",
                    "'" + only_send + "' must be TRUE or FALSE");
  config.send = readElements(root, "SEND", file);
  config.receive = readElements(root, "RECEIVE", file);
  return config;
}

RsiEthernetConfig loadRsiEthernetConfig(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(file.string(), 0, "ETHERNET configuration", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parseRsiEthernetConfig(text.str(), file.string());
}

RsiEthernetConfig handGuideEthernetConfig(const std::string& pc_address, int port,
                                          const std::string& sen_type) {
  RsiEthernetConfig config;
  config.ip_number = pc_address;
  config.port = port;
  config.sen_type = sen_type;
  for (const char* tag : {"DEF_RIst", "DEF_RSol", "DEF_AIPos", "DEF_ASPos"})
    config.send.push_back({tag, "DOUBLE", "INTERNAL", -1});
  config.send.push_back({"DEF_Delay", "LONG", "INTERNAL", -1});
  for (int i = 1; i <= rsi::kAxisCount; ++i)
    config.receive.push_back({"AK.A" + std::to_string(i), "DOUBLE", std::to_string(i), 1});
  return config;
}

std::string formatRsiEthernetConfig(const RsiEthernetConfig& c) {
  std::ostringstream out;
  out << "<ROOT>\n"
      << "  <CONFIG>\n"
      << "    <IP_NUMBER>" << c.ip_number << "</IP_NUMBER>"
      << "  <!-- the PC running HandGuide, on the RSI network -->\n"
      << "    <PORT>" << c.port << "</PORT>"
      << "  <!-- the UDP port HandGuide listens on -->\n"
      << "    <SENTYPE>" << c.sen_type << "</SENTYPE>"
      << "  <!-- HandGuide answers <Sen Type=\"" << c.sen_type << "\"> -->\n"
      << "    <ONLYSEND>" << (c.only_send ? "TRUE" : "FALSE") << "</ONLYSEND>"
      << "  <!-- FALSE: every packet is answered within its cycle -->\n"
      << "  </CONFIG>\n"
      << "  <!-- Sent every cycle (IPOC, the cycle stamp, is always sent and comes back):\n"
      << "       RIst/RSol Cartesian pose (mm, deg), AIPos/ASPos axis angles (deg),\n"
      << "       Delay the count of answers that came late. -->\n"
      << "  <SEND>\n    <ELEMENTS>\n";
  auto element = [&](const RsiConfigElement& e) {
    out << "      <ELEMENT TAG=\"" << e.tag << "\" TYPE=\"" << e.type << "\" INDX=\"" << e.index
        << "\"";
    if (e.holdon >= 0) out << " HOLDON=\"" << e.holdon << "\"";
    out << " />\n";
  };
  for (const RsiConfigElement& e : c.send) element(e);
  out << "    </ELEMENTS>\n  </SEND>\n"
      << "  <!-- Read from each answer: AK, the axis corrections in deg relative to the start\n"
      << "       pose (RSI_ON(#ABSOLUTE)); HOLDON=\"1\" keeps the last one over a missed answer;\n"
      << "       INDX is the ETHERNET object's output the AXISCORR object reads. -->\n"
      << "  <RECEIVE>\n    <ELEMENTS>\n";
  for (const RsiConfigElement& e : c.receive) element(e);
  out << "    </ELEMENTS>\n  </RECEIVE>\n</ROOT>\n";
  return out.str();
}

std::vector<std::string> checkRsiEthernetConfigForServer(const RsiEthernetConfig& config) {
  std::vector<std::string> problems;
  if (config.only_send)
    problems.push_back("ONLYSEND is TRUE: the controller takes no answers, so nothing corrects it");
  if (!rsi::isValidSenType(config.sen_type))
    problems.push_back("SENTYPE '" + config.sen_type + "' is not a valid Type");
  const auto sent = sentElements(config);
  if (std::none_of(sent.begin(), sent.end(),
                   [](const RsiPacketElement& e) { return e.name == "AIPos"; }))
    problems.push_back("SEND lacks DEF_AIPos: HandGuide reads the axes from <AIPos>");
  for (int i = 1; i <= rsi::kAxisCount; ++i) {
    const std::string tag = "AK.A" + std::to_string(i);
    if (std::none_of(config.receive.begin(), config.receive.end(),
                     [&](const RsiConfigElement& e) { return e.tag == tag; }))
      problems.push_back("RECEIVE lacks " + tag + ": HandGuide answers axis corrections <AK>");
  }
  return problems;
}

std::vector<RsiPacketElement> sentElements(const RsiEthernetConfig& config) {
  return layoutOf(config.send);
}

std::vector<RsiPacketElement> receivedElements(const RsiEthernetConfig& config) {
  return layoutOf(config.receive);
}

std::size_t formatConfiguredRobotPacket(const rsi::RobotPacket& packet,
                                        std::span<const RsiPacketElement> layout,
                                        std::span<char> out) {
  ConfigWriter w(out);
  w.put("<Rob TYPE=\"KUKA\">");
  for (const RsiPacketElement& e : layout) {
    w.put("<");
    w.put(e.name);
    if (e.text) {
      w.put(">0</");
      w.put(e.name);
      w.put(">");
      continue;
    }
    for (const std::string& attribute : e.attributes) {
      w.put(" ");
      w.put(attribute);
      w.put("=\"");
      double value = 0.0;
      if (e.name == "Delay" && attribute == "D")
        w.integer(packet.delay);
      else if (knownValue(packet, e.name, attribute, value))
        w.number(value);
      else
        w.put("0");
      w.put("\"");
    }
    w.put("/>");
  }
  w.put("<IPOC>");
  w.integer(packet.ipoc);
  w.put("</IPOC></Rob>");
  return w.size();
}

bool answerCarries(std::string_view answer, std::span<const RsiPacketElement> layout) {
  for (const RsiPacketElement& e : layout) {
    const std::string_view tag = startTag(answer, e.name);
    if (tag.empty()) return false;
    for (const std::string& attribute : e.attributes)
      if (!hasAttribute(tag, attribute)) return false;
  }
  return true;
}

}  // namespace hg
