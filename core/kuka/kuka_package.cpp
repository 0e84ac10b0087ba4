#include "core/kuka/kuka_package.hpp"
#include "core/link/rsi_protocol.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <system_error>

#include "core/common/atomic_file.hpp"
#include "core/common/error.hpp"
#include "core/link/rsi_ethernet_config.hpp"
#include "core/trajectory/krl_export.hpp"

namespace hg {
namespace {

constexpr int kAxes = 6;
constexpr const char* kSensorFolder = "C:\\KRC\\ROBOTER\\Config\\User\\Common\\SensorInterface";
constexpr const char* kProgramFolder = "KRC:\\R1\\Program";
constexpr const char* kStartPoint = "XHG_START";

/// Up to 4 decimals, trailing zeros dropped (one kept), never "-0.0".
std::string decimal4(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4f", value);
  std::string s = text;
  while (s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  if (s == "-0.0") s = "0.0";
  return s;
}

/// Rounds to 1e-4 towards zero (a bound is never widened by its printing).
double inward(double value) {
  const double scaled = value * 1e4;
  return (value < 0 ? std::ceil(scaled - 1e-6) : std::floor(scaled + 1e-6)) / 1e4;
}

/// Lines joined with CRLF, as the controller writes its files.
class Lines {
 public:
  explicit Lines(const char* end = "\r\n") : m_end(end) {}
  Lines& operator<<(const std::string& line) {
    m_text += line + m_end;
    return *this;
  }
  const std::string& text() const { return m_text; }

 private:
  const char* m_end;
  std::string m_text;
};

/// A stable GUID-like id for the RSIVisual diagram (FNV-1a of the shape's name).
std::string shapeId(const std::string& name) {
  std::uint64_t a = 1469598103934665603ull, b = 1099511628211ull ^ 0x9e3779b97f4a7c15ull;
  for (unsigned char c : name) {
    a = (a ^ c) * 1099511628211ull;
    b = (b ^ c) * 1099511628211ull + 0x632be59bd9b4e019ull;
  }
  char text[40];
  std::snprintf(text, sizeof text, "%08x-%04x-%04x-%04x-%012llx", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xffff),
                static_cast<unsigned>(b >> 48),
                static_cast<unsigned long long>(b & 0xffffffffffffull));
  return text;
}

struct Context {
  const KukaPackageSettings& s;
  KukaPackage& p;
  std::string ethernet_file;
  std::string robot;  // for comments
};

std::string limitsComment(const Context& c) {
  std::string text = "start pose A1..A6 =";
  for (int i = 0; i < kAxes; ++i) text += (i ? ", " : " ") + decimal4(c.p.start_deg[i]);
  return text + " deg";
}

// --- RSI 3.x (KSS 8.2/8.3): .rsi.xml (read by the controller), .rsi and .rsi.diagram (RSIVisual)

std::string rsi3Xml(const Context& c) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n"
    << "<!-- HandGuide RSI context for " << c.robot << " (RSI 3.x): the ETHERNET object's AK\n"
    << "     outputs 1..6 drive AXISCORR; AXISCORR bounds each axis correction to the model's\n"
    << "     joint limits relative to the " << limitsComment(c) << ";\n"
    << "     AXISCORRMON stops RSI just beyond them. Written by handguide-cli kuka-package. -->\n"
    << "<RSIObjects xsi:noNamespaceSchemaLocation=\"/Roboter/Config/System/Common/Schemes/"
       "RSIContext.xsd\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
    << "  <RSIObject ObjType=\"ETHERNET\" ObjTypeID=\"64\" ObjID=\"ETHERNET1\">\n"
    << "    <Parameters>\n"
    << "      <Parameter Name=\"ConfigFile\" ParamID=\"1\" ParamValue=\"" << c.ethernet_file
    << "\" IsRuntime=\"false\" />\n"
    << "      <Parameter Name=\"Timeout\" ParamID=\"1\" ParamValue=\"" << c.s.timeout << "\" />\n"
    << "      <Parameter Name=\"Flag\" ParamID=\"4\" ParamValue=\"1\" />\n"
    << "      <Parameter Name=\"Precision\" ParamID=\"8\" ParamValue=\"6\" />\n"
    << "    </Parameters>\n"
    << "  </RSIObject>\n"
    << "  <RSIObject ObjType=\"AXISCORR\" ObjTypeID=\"33\" ObjID=\"AXISCORR1\">\n"
    << "    <Inputs>\n";
  for (int i = 1; i <= kAxes; ++i)
    o << "      <Input InIdx=\"" << i << "\" OutObjID=\"ETHERNET1\" OutIdx=\"" << i << "\" />\n";
  o << "    </Inputs>\n    <Parameters>\n";
  for (int i = 0; i < kAxes; ++i)
    o << "      <Parameter Name=\"LowerLimA" << i + 1 << "\" ParamID=\"" << i + 1
      << "\" ParamValue=\"" << decimal4(c.p.lower_deg[i]) << "\" />\n";
  for (int i = 0; i < kAxes; ++i)
    o << "      <Parameter Name=\"UpperLimA" << i + 1 << "\" ParamID=\"" << i + 13
      << "\" ParamValue=\"" << decimal4(c.p.upper_deg[i]) << "\" />\n";
  o << "    </Parameters>\n  </RSIObject>\n"
    << "  <RSIObject ObjType=\"AXISCORRMON\" ObjTypeID=\"82\" ObjID=\"AXISCORRMON1\">\n"
    << "    <Parameters>\n";
  for (int i = 0; i < kAxes; ++i)
    o << "      <Parameter Name=\"MaxA" << i + 1 << "\" ParamID=\"" << i + 1 << "\" ParamValue=\""
      << decimal4(c.p.monitor_deg[i]) << "\" />\n";
  for (int i = 0; i < kAxes; ++i)
    o << "      <Parameter Name=\"MaxE" << i + 1 << "\" ParamID=\"" << i + 7
      << "\" ParamValue=\"6.0\" />\n";
  o << "    </Parameters>\n  </RSIObject>\n</RSIObjects>\n";
  return o.str();
}

void rsiParameter(std::ostringstream& o, const std::string& name, const std::string& value,
                  const std::string& type, const std::string& min, int index, bool runtime = true) {
  o << "        <rSIParameter name=\"" << name << "\" value=\"" << value << "\" paramType=\""
    << type << "\" minVal=\"" << min << "\" maxVal=\"2147483647\" isEnum=\"false\""
    << (runtime ? "" : " isRuntime=\"false\"") << " index=\"" << index << "\" />\n";
}

std::string rsi3Model(const Context& c) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<rSIModel dslVersion=\"1.0.0.0\" name=\"" << c.s.name
    << "\" xmlns=\"http://schemas.microsoft.com/dsltools/RSIVisual\">\n"
    << "  <rSIObjects>\n"
    << "    <rSIElement name=\"ETHERNET1\" objType=\"ETHERNET\" objTypeID=\"64\" maxInputs=\"64\" "
       "maxOutputs=\"64\">\n"
    << "      <rSIInPorts>\n        <rSIInPort name=\"In1\" mandatory=\"false\" />\n"
    << "      </rSIInPorts>\n      <rSIOutPorts>\n";
  for (int i = 1; i <= kAxes; ++i) o << "        <rSIOutPort name=\"Out" << i << "\" />\n";
  o << "      </rSIOutPorts>\n      <rSIParameters>\n";
  rsiParameter(o, "ConfigFile", c.ethernet_file, "System.FileName", "-2147483648", 1, false);
  rsiParameter(o, "Timeout", std::to_string(c.s.timeout), "System.Int32", "0", 1);
  rsiParameter(o, "Flag", "1", "System.Int32", "-1", 4);
  rsiParameter(o, "Precision", "6", "System.Int32", "1", 8);
  o << "      </rSIParameters>\n    </rSIElement>\n"
    << "    <rSIElement name=\"AXISCORR1\" objType=\"AXISCORR\" objTypeID=\"33\" maxInputs=\"0\" "
       "maxOutputs=\"0\">\n"
    << "      <rSIInPorts>\n";
  for (int i = 1; i <= kAxes; ++i)
    o << "        <rSIInPort name=\"CorrA" << i << "\" mandatory=\"false\">\n"
      << "          <source>\n            <rSIOutPortMoniker name=\"//ETHERNET1/Out" << i
      << "\" />\n          </source>\n        </rSIInPort>\n";
  o << "      </rSIInPorts>\n      <rSIOutPorts>\n"
    << "        <rSIOutPort name=\"Stat\" signalType=\"Int\" />\n";
  for (int i = 1; i <= kAxes; ++i) o << "        <rSIOutPort name=\"A" << i << "\" />\n";
  o << "      </rSIOutPorts>\n      <rSIParameters>\n";
  for (int i = 0; i < kAxes; ++i)
    rsiParameter(o, "LowerLimA" + std::to_string(i + 1), decimal4(c.p.lower_deg[i]),
                 "System.Double", "-2147483648", i + 1);
  for (int i = 0; i < kAxes; ++i)
    rsiParameter(o, "UpperLimA" + std::to_string(i + 1), decimal4(c.p.upper_deg[i]),
                 "System.Double", "-2147483648", i + 13);
  o << "      </rSIParameters>\n    </rSIElement>\n"
    << "    <rSIElement name=\"AXISCORRMON1\" objType=\"AXISCORRMON\" objTypeID=\"82\" "
       "maxInputs=\"0\" maxOutputs=\"0\">\n"
    << "      <rSIOutPorts>\n";
  for (const char* axis : {"A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2", "E3", "E4", "E5", "E6"})
    o << "        <rSIOutPort name=\"" << axis << "\" />\n";
  o << "      </rSIOutPorts>\n      <rSIParameters>\n";
  for (int i = 0; i < kAxes; ++i)
    rsiParameter(o, "MaxA" + std::to_string(i + 1), decimal4(c.p.monitor_deg[i]), "System.Double",
                 "0", i + 1);
  for (int i = 0; i < kAxes; ++i)
    rsiParameter(o, "MaxE" + std::to_string(i + 1), "6.0", "System.Double", "0", i + 7);
  o << "      </rSIParameters>\n    </rSIElement>\n  </rSIObjects>\n</rSIModel>\n";
  return o.str();
}

std::string rsi3Diagram(const Context& c) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<rSIObjectDiagram dslVersion=\"1.0.0.0\" absoluteBounds=\"0, 0, 12, 8\" name=\"" << c.s.name
    << "\">\n"
    << "  <rSIModelMoniker name=\"/\" />\n  <nestedChildShapes>\n";
  struct Shape {
    const char* name;
    double x, y;
    std::vector<std::string> in, out;
  };
  std::vector<Shape> shapes = {{"ETHERNET1", 1.0, 1.0, {"In1"}, {}},
                               {"AXISCORR1", 5.0, 1.0, {}, {"Stat"}},
                               {"AXISCORRMON1", 9.0, 1.0, {}, {}}};
  for (int i = 1; i <= kAxes; ++i) {
    shapes[0].out.push_back("Out" + std::to_string(i));
    shapes[1].in.push_back("CorrA" + std::to_string(i));
    shapes[1].out.push_back("A" + std::to_string(i));
  }
  for (const char* axis : {"A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2", "E3", "E4", "E5", "E6"})
    shapes[2].out.push_back(axis);
  auto port_y = [](const Shape& s, std::size_t k) { return s.y + 0.25 + 0.4 * double(k); };
  for (const Shape& s : shapes) {
    const std::size_t rows = std::max(s.in.size(), s.out.size());
    o << "    <rSIElementShape Id=\"" << shapeId(s.name) << "\" absoluteBounds=\"" << s.x << ", "
      << s.y << ", 1.5, " << 0.5 + 0.4 * double(rows) << "\" fillColor=\"BlanchedAlmond\">\n"
      << "      <rSIElementMoniker name=\"//" << s.name << "\" />\n"
      << "      <relativeChildShapes>\n";
    auto port = [&](const std::string& name, bool in, std::size_t k) {
      const char* kind = in ? "rSIInPort" : "rSIOutPort";
      o << "        <" << kind << "Shape Id=\"" << shapeId(std::string(s.name) + "/" + name)
        << "\" absoluteBounds=\"" << (in ? s.x - 0.4 : s.x + 1.5) << ", " << port_y(s, k)
        << ", 0.4, 0.075\" fillColor=\"White\">\n"
        << "          <" << kind << "Moniker name=\"//" << s.name << "/" << name << "\" />\n"
        << "          <relativeChildShapes />\n        </" << kind << "Shape>\n";
    };
    for (std::size_t k = 0; k < s.in.size(); ++k) port(s.in[k], true, k);
    for (std::size_t k = 0; k < s.out.size(); ++k) port(s.out[k], false, k);
    o << "      </relativeChildShapes>\n    </rSIElementShape>\n";
  }
  // ETHERNET1/Out<i> → AXISCORR1/CorrA<i>
  for (int i = 0; i < kAxes; ++i) {
    const double y = port_y(shapes[0], i) + 0.0375;
    const double y_to = port_y(shapes[1], i) + 0.0375;
    o << "    <rSISignalConnector edgePoints=\"[(" << shapes[1].x - 0.4 << " : " << y_to << "); ("
      << shapes[0].x + 1.9 << " : " << y << ")]\" fixedFrom=\"Caller\" fixedTo=\"Caller\">\n"
      << "      <nodes>\n"
      << "        <rSIInPortShapeMoniker Id=\""
      << shapeId("AXISCORR1/CorrA" + std::to_string(i + 1)) << "\" />\n"
      << "        <rSIOutPortShapeMoniker Id=\"" << shapeId("ETHERNET1/Out" + std::to_string(i + 1))
      << "\" />\n"
      << "      </nodes>\n    </rSISignalConnector>\n";
  }
  o << "  </nestedChildShapes>\n</rSIObjectDiagram>\n";
  return o.str();
}

// --- RSI 4.x (KSS 8.5 and later): one .rsix

std::string rsix(const Context& c) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<!-- HandGuide RSI context for " << c.robot << " (RSI 4.x): the Ethernet object's AK\n"
    << "     outputs 0..5 drive AxisCorr; AxisCorr bounds each axis correction to the model's\n"
    << "     joint limits relative to the " << limitsComment(c) << ";\n"
    << "     AxisCorrMon stops RSI just beyond them. Written by handguide-cli kuka-package;\n"
    << "     WorkVisual's RSIVisual opens it and adds its editor data when it saves. -->\n"
    << "<RsiContext xsi:schemaLocation=\"RsiContext RsiContext.xsd\" SchemaVersion=\"2.0.0\" "
       "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xmlns=\"RsiContext\">\n"
    << "  <RsiObjects xmlns=\"RsiDriver\">\n"
    << "    <RsiObject ObjTypeId=\"64\" ObjType=\"Ethernet\" ObjId=\"Ethernet_1\">\n"
    << "      <Parameters>\n"
    << "        <Parameter IsRuntime=\"false\" Name=\"ConfigFile\" ParamId=\"0\" ParamValue=\""
    << c.ethernet_file << "\" />\n"
    << "        <Parameter Name=\"Timeout\" ParamId=\"0\" ParamValue=\"" << c.s.timeout << "\" />\n"
    << "        <Parameter Name=\"Flag\" ParamId=\"3\" ParamValue=\"1\" />\n"
    << "        <Parameter Name=\"Precision\" ParamId=\"7\" ParamValue=\"6\" />\n"
    << "      </Parameters>\n"
    << "    </RsiObject>\n"
    << "    <RsiObject ObjTypeId=\"33\" ObjType=\"AxisCorr\" ObjId=\"AxisCorr_1\">\n"
    << "      <Inputs>\n";
  for (int i = 0; i < kAxes; ++i)
    o << "        <Input InIdx=\"" << i << "\" OutObjId=\"Ethernet_1\" OutIdx=\"" << i << "\" />\n";
  o << "      </Inputs>\n      <Parameters>\n";
  for (int i = 0; i < kAxes; ++i)
    o << "        <Parameter Name=\"LowerLimA" << i + 1 << "\" ParamId=\"" << i
      << "\" ParamValue=\"" << decimal4(c.p.lower_deg[i]) << "\" />\n";
  for (int i = 0; i < kAxes; ++i)
    o << "        <Parameter Name=\"UpperLimA" << i + 1 << "\" ParamId=\"" << i + 6
      << "\" ParamValue=\"" << decimal4(c.p.upper_deg[i]) << "\" />\n";
  o << "      </Parameters>\n    </RsiObject>\n"
    << "    <RsiObject ObjTypeId=\"82\" ObjType=\"AxisCorrMon\" ObjId=\"AxisCorrMon_1\">\n"
    << "      <Parameters>\n";
  for (int i = 0; i < kAxes; ++i)
    o << "        <Parameter Name=\"MaxA" << i + 1 << "\" ParamId=\"" << i << "\" ParamValue=\""
      << decimal4(c.p.monitor_deg[i]) << "\" />\n";
  for (int i = 0; i < kAxes; ++i)
    o << "        <Parameter Name=\"MaxE" << i + 1 << "\" ParamId=\"" << i + 6
      << "\" ParamValue=\"6.0\" />\n";
  o << "      </Parameters>\n    </RsiObject>\n  </RsiObjects>\n</RsiContext>\n";
  return o.str();
}

// --- KRL

std::string e6axis(const std::array<double, 6>& deg) {
  std::string text = "{";
  for (int i = 0; i < kAxes; ++i) {
    char value[32];
    std::snprintf(value, sizeof value, "%.4f", deg[i]);
    std::string v = value;
    if (v[0] == '-' && v.find_first_not_of("-0.") == std::string::npos) v.erase(0, 1);
    text += "A" + std::to_string(i + 1) + " " + v + ",";
  }
  for (int e = 1; e <= 6; ++e) text += "E" + std::to_string(e) + " 0.0000" + (e < 6 ? "," : "}");
  return text;
}

std::string upper(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return text;
}

std::string percent(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void checkedCall(Lines& src, const std::string& call) {
  src << call << "IF (RET <> RSIOK) THEN"
      << "  HALT"
      << "ENDIF";
}

std::string krlSource(const Context& c) {
  const std::string module = upper(c.s.name);
  const bool fast = c.s.cycle_ms == 4;
  Lines src;
  src << "&ACCESS RVP"
      << "&REL 1"
      << "DEF " + module + "( )"
      << "; HandGuide hand guidance of " + c.robot + " over KUKA RSI " +
             std::to_string(c.s.rsi_version) + ".x, " + std::to_string(c.s.cycle_ms) + " ms cycle"
      << "; Start handguide-cli serve on the PC first (INSTALL.txt). The robot then follows"
      << "; the PC's axis corrections until RSI stops; test in T1 first."
      << "DECL INT RET"
      << "DECL INT CONTID"
      << ";FOLD INI"
      << "  ;FOLD BASISTECH INI"
      << "    GLOBAL INTERRUPT DECL 3 WHEN $STOPMESS==TRUE DO IR_STOPM ( )"
      << "    INTERRUPT ON 3"
      << "    BAS (#INITMOV,0 )"
      << "  ;ENDFOLD (BASISTECH INI)"
      << ";ENDFOLD (INI)"
      << ""
      << "; 1. Slowly to the start pose (BCO run): every correction is relative to it"
      << "BAS(#VEL_PTP," + percent(c.s.start_velocity_percent) + ")"
      << std::string("PTP ") + kStartPoint << ""
      << "; 2. Load the RSI context " + c.s.name + (c.s.rsi_version == 3 ? ".rsi" : ".rsix") +
             " (ETHERNET, AXISCORR, AXISCORRMON)";
  checkedCall(src, "RET = RSI_CREATE(\"" + c.s.name + "\",CONTID,TRUE)");
  src << ""
      << std::string("; 3. Start RSI: absolute axis corrections, one packet every ") +
             (fast ? "4 ms (#IPO_FAST)" : "12 ms (#IPO)");
  checkedCall(src, fast ? "RET = RSI_ON(#ABSOLUTE)" : "RET = RSI_ON(#ABSOLUTE,#IPO)");
  src << ""
      << "; 4. Follow the PC; returns when RSI stops (the PC stopped answering: more than"
      << ";    " + std::to_string(c.s.timeout) + " late answers, or an AXISCORRMON limit)"
      << "RSI_MOVECORR()"
      << ""
      << "; 5. Stop RSI and free the context; the robot stays where it was guided";
  checkedCall(src, "RET = RSI_OFF()");
  src << "RET = RSI_DELETE(CONTID)"
      << "END";
  return src.text();
}

std::string krlData(const Context& c) {
  Lines dat;
  dat << "&ACCESS RVP"
      << "&REL 1"
      << "DEFDAT " + upper(c.s.name) << ";FOLD EXTERNAL DECLARATIONS"
      << "EXT BAS (BAS_COMMAND :IN,REAL :IN )"
      << ";ENDFOLD (EXTERNAL DECLARATIONS)"
      << "; The start pose (deg); AXISCORR's limits in the RSI context are relative to it"
      << "DECL E6AXIS " + std::string(kStartPoint) + "=" + e6axis(c.p.start_deg) << "ENDDAT";
  return dat.text();
}

// --- INSTALL.txt

/// An example controller RSI address on the PC's /24 subnet.
std::string controllerExample(const std::string& pc) {
  const auto dot = pc.rfind('.');
  const int last = std::stoi(pc.substr(dot + 1));
  return pc.substr(0, dot + 1) + (last == 20 ? "21" : "20");
}

std::string install(const Context& c) {
  const KukaPackageSettings& s = c.s;
  const bool rsi3 = s.rsi_version == 3;
  std::ostringstream o;
  o << "HandGuide over KUKA RSI: controller files for " << c.robot << "\n"
    << "KR C4 with RSI " << s.rsi_version << ".x (" << (rsi3 ? "KSS 8.2/8.3" : "KSS 8.5 and later")
    << "), " << s.cycle_ms << " ms cycle (" << (s.cycle_ms == 4 ? "#IPO_FAST" : "#IPO") << "), PC "
    << s.pc_address << ":" << s.port << "\n\n"
    << "1. Copy the files to the controller (USB stick, user group Expert):\n";
  std::size_t width = 0;
  for (const KukaPackageFile& f : c.p.files) width = std::max(width, f.name.size());
  for (const KukaPackageFile& f : c.p.files)
    if (!f.destination.empty())
      o << "   " << f.name << std::string(width - f.name.size() + 2, ' ') << "-> " << f.destination
        << "\n";
  o << "\n2. Network. RSI runs on its own network card, not on the KLI (KUKA Line Interface,\n"
    << "   the controller's Windows network for WorkVisual and file shares):\n"
    << "   - on the controller, minimize the smartHMI, start RSI-Network from the Windows start\n"
    << "     menu and give \"RSI Ethernet\" an address on the PC's subnet, for example\n"
    << "     " << controllerExample(s.pc_address)
    << " / 255.255.255.0 (not on the KLI's subnet); then reboot\n"
    << "     with a cold start and \"Reload files\";\n"
    << "   - on the PC, give the network card wired to that port the address " << s.pc_address
    << "\n"
    << "     (IP_NUMBER in " << c.ethernet_file << ") and allow UDP port " << s.port
    << " in its firewall;\n"
    << "   - check with ping from the controller's Windows (cmd.exe) to " << s.pc_address << ".\n\n"
    << "3. On the PC, before starting the program:\n"
    << "   check the connection first (it answers with zero corrections only):\n"
    << "     handguide-cli rsi-doctor --listen " << s.pc_address << ":" << s.port << " --config "
    << c.ethernet_file << " --seconds 10\n"
    << "   then serve:\n"
    << "     " << c.p.serve_command << "\n"
    << "   or in the desktop app:\n"
    << "     " << c.p.app_command << "\n"
    << "   (or Connections: RSI address " << s.pc_address << ", port " << s.port << ", RSI cycle "
    << s.cycle_ms << " ms, then Serve KUKA RSI).\n\n"
    << "4. On the teach pendant, in T1 first: select " << s.name << ".src in " << kProgramFolder
    << ", hold an\n"
    << "   enabling switch and Start. The robot moves to the start pose (BCO); start again,\n"
    << "   confirm \"Attention - Sensor correction goes active\" and start once more: RSI runs\n"
    << "   and HandGuide guides the robot. RSI stops after " << s.timeout
    << " late answers (the ETHERNET\n"
    << "   object's Timeout) or when a correction passes AXISCORRMON.\n\n"
    << "Start pose (deg): ";
  for (int i = 0; i < kAxes; ++i)
    o << (i ? ", " : "") << "A" << i + 1 << " " << decimal4(c.p.start_deg[i]);
  o << "\nAXISCORR limits relative to it (deg):\n";
  for (int i = 0; i < kAxes; ++i)
    o << "   A" << i + 1 << " " << decimal4(c.p.lower_deg[i]) << " ... "
      << decimal4(c.p.upper_deg[i]) << "  (AXISCORRMON " << decimal4(c.p.monitor_deg[i]) << ")\n";
  return o.str();
}

double controllerAngle(const RsiAxisMapping& m, int axis, double q_rad) {
  return m.sign[axis] * q_rad * rsi::kDegPerRad + m.offset_deg[axis];
}

}  // namespace

Result<void> validateKukaPackage(const KinematicModel& model, const KukaPackageSettings& s) {
  if (model.dof() != kAxes)
    return invalid("the model has " + std::to_string(model.dof()) +
                   " joints; KUKA RSI axis correction needs 6 (A1..A6)");
  if (!isIpv4Address(s.pc_address))
    return invalid("pc_address", "pc_address = '" + s.pc_address +
                                     "' must be an IPv4 address (the PC's RSI address)");
  if (s.pc_address == "0.0.0.0" || s.pc_address == "255.255.255.255")
    return invalid("pc_address", "pc_address = " + s.pc_address +
                                     " is not an address the controller can send to");
  if (s.port < 1 || s.port > 65535)
    return invalid("port", "port = " + std::to_string(s.port) + " must be in 1..65535");
  if (s.rsi_version != 3 && s.rsi_version != 4)
    return invalid("rsi_version",
                   "rsi_version = " + std::to_string(s.rsi_version) + " must be 3 or 4");
  if (s.cycle_ms != 4 && s.cycle_ms != 12)
    return invalid("cycle_ms", "cycle_ms = " + std::to_string(s.cycle_ms) +
                                   " must be 4 (#IPO_FAST) or 12 (#IPO)");
  if (s.timeout < 1 || s.timeout > 100000)
    return invalid("timeout", "timeout = " + std::to_string(s.timeout) + " must be in 1..100000");
  if (!(s.monitor_margin_deg > 0.0 && s.monitor_margin_deg <= 90.0))
    return invalid("monitor_margin_deg", "monitor_margin_deg must be in (0, 90]");
  if (!(s.start_velocity_percent > 0.0 && s.start_velocity_percent <= 100.0))
    return invalid("start_velocity_percent", "start_velocity_percent must be in (0, 100]");
  if (!isKrlIdentifier(upper(s.name)) || s.name.size() > 24)
    return invalid("name", "name = '" + s.name +
                               "' must be a KRL identifier (letters, digits, _; at most 24)");
  if (!rsi::isValidSenType(s.sen_type))
    return invalid("sen_type",
                   "sen_type = '" + s.sen_type + "' must be 1-32 letters, digits or '_'");
  for (int i = 0; i < kAxes; ++i) {
    if (s.mapping.sign[i] != 1.0 && s.mapping.sign[i] != -1.0)
      return invalid("mapping.sign[A" + std::to_string(i + 1) + "]",
                     "mapping.sign[A" + std::to_string(i + 1) + "] must be +1 or -1");
    if (!std::isfinite(model.lower[i]) || !std::isfinite(model.upper[i]))
      return invalid("joint " + model.joint_names[i] +
                     " has no finite limits: AXISCORR needs them (give it limits in the URDF)");
  }
  if (s.start.size() != 0) {
    if (s.start.size() != kAxes)
      return invalid("start", "start has " + std::to_string(s.start.size()) +
                                  " values; the model has 6 joints");
    for (int i = 0; i < kAxes; ++i) {
      if (!std::isfinite(s.start[i]))
        return invalid("start[" + model.joint_names[i] + "]",
                       "start[" + model.joint_names[i] + "] is not a finite number");
      if (s.start[i] <= model.lower[i] || s.start[i] >= model.upper[i])
        return invalid("start[" + model.joint_names[i] + "]",
                       "start[" + model.joint_names[i] +
                           "] = " + decimal4(s.start[i] * rsi::kDegPerRad) +
                           " deg must lie inside the joint's limits " +
                           decimal4(model.lower[i] * rsi::kDegPerRad) + " ... " +
                           decimal4(model.upper[i] * rsi::kDegPerRad) + " deg");
    }
  }
  return ok();
}

KukaPackage generateKukaPackage(const KinematicModel& model, const KukaPackageSettings& s) {
  if (const Result<void> valid = validateKukaPackage(model, s); !valid)
    throw LoadError("", 0, "KUKA package", valid.error().text());
  KukaPackage p;
  const JointVector start =
      s.start.size() ? s.start
                     : JointVector(model.clampToLimits(Eigen::VectorXd::Zero(model.dof())));
  for (int i = 0; i < kAxes; ++i) {
    const double a = controllerAngle(s.mapping, i, model.lower[i]);
    const double b = controllerAngle(s.mapping, i, model.upper[i]);
    p.start_deg[i] = controllerAngle(s.mapping, i, start[i]);
    p.lower_deg[i] = inward(std::min(a, b) - p.start_deg[i]);
    p.upper_deg[i] = inward(std::max(a, b) - p.start_deg[i]);
    p.monitor_deg[i] =
        std::max(std::abs(p.lower_deg[i]), std::abs(p.upper_deg[i])) + s.monitor_margin_deg;
  }
  const std::string model_arg = s.model_file.empty() ? "" : " " + s.model_file;
  const std::string robot_arg = " --robot rsi:" + s.pc_address + ":" + std::to_string(s.port);
  p.serve_command =
      "handguide-cli serve" + model_arg + robot_arg + (s.cycle_ms == 12 ? " --cycle-ms 12" : "");
  p.app_command = "handguide" + model_arg + robot_arg;

  Context c{s, p, s.name + "_ethernet.xml", s.robot_name.empty() ? "the robot" : s.robot_name};
  p.files.push_back(
      {c.ethernet_file,
       formatRsiEthernetConfig(handGuideEthernetConfig(s.pc_address, s.port, s.sen_type)),
       kSensorFolder});
  if (s.rsi_version == 3) {
    p.files.push_back({s.name + ".rsi", rsi3Model(c), kSensorFolder});
    p.files.push_back({s.name + ".rsi.xml", rsi3Xml(c), kSensorFolder});
    p.files.push_back({s.name + ".rsi.diagram", rsi3Diagram(c), kSensorFolder});
  } else {
    p.files.push_back({s.name + ".rsix", rsix(c), kSensorFolder});
  }
  p.files.push_back({s.name + ".src", krlSource(c), kProgramFolder});
  p.files.push_back({s.name + ".dat", krlData(c), kProgramFolder});
  p.files.push_back({"INSTALL.txt", "", ""});
  p.files.back().text = install(c);
  return p;
}

std::vector<std::filesystem::path> writeKukaPackage(const KukaPackage& package,
                                                    const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
    throw LoadError(folder.string(), 0, "folder", "cannot create the folder: " + ec.message());
  std::vector<std::filesystem::path> written;
  for (const KukaPackageFile& file : package.files) {
    writeFileAtomically(folder / file.name, file.text);
    written.push_back(folder / file.name);
  }
  return written;
}

}  // namespace hg
