#pragma once
/// The controller side of a KUKA RSI connection to HandGuide, generated for one robot model and
/// one network setup (docs/kuka.md): for a KR C4 with RSI 3.x (KSS 8.2/8.3) or RSI 4.x
/// (KSS 8.5 and later)
/// - the ETHERNET object's configuration (core/link/rsi_ethernet_config.hpp), matching what our
///   server parses and answers;
/// - the RSI context: RSI 3 `.rsi` + `.rsi.xml` + `.rsi.diagram`, RSI 4 `.rsix`, with ETHERNET →
///   AXISCORR (the model's joint limits relative to the start pose) and AXISCORRMON just outside
///   them, and the ETHERNET object's Timeout;
/// - the KRL program (`.src`, `.dat`): PTP to the start pose, RSI_CREATE, RSI_ON(#ABSOLUTE),
///   RSI_MOVECORR(), RSI_OFF, RSI_DELETE; it passes checkKrlProgram();
/// - INSTALL.txt: where each file goes, the network settings, the PC's command line.
/// Angles in the files are the controller's (degrees, through the axis mapping); the settings
/// are SI like the rest of core.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/rsi_link.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

struct KukaPackageSettings {
  std::string pc_address;  ///< the PC's IPv4 address on the RSI network (IP_NUMBER)
  int port = 49152;        ///< the PC's UDP port (PORT)
  int rsi_version = 4;     ///< 3 (RSI 3.x, KSS 8.2/8.3) or 4 (RSI 4.x, KSS 8.5+)
  int cycle_ms = 4;        ///< 4 (#IPO_FAST) or 12 (#IPO)
  JointVector start;       ///< the start pose, rad (callers pass homePose()); empty: zeros, clamped
  std::string name = "handguide_rsi";  ///< file stem, context and KRL program name
  std::string sen_type = "ImFree";     ///< SENTYPE: RsiLinkSettings' default
  int timeout = 100;                   ///< ETHERNET Timeout: late answers before RSI stops
  double monitor_margin_deg = 1.0;     ///< AXISCORRMON beyond the widest AXISCORR bound, deg
  double start_velocity_percent = 10;  ///< the PTP to the start pose, (0, 100]
  RsiAxisMapping mapping;              ///< URDF joints → controller axes (identity: the KR 5)
  std::string robot_name;              ///< for comments and the default home pose
  std::string model_file;              ///< MODEL in the PC's command line ("" : the bundled KR 5)
};

/// One generated file.
struct KukaPackageFile {
  std::string name;  ///< e.g. "handguide_rsi.src"
  std::string text;
  std::string destination;  ///< on the controller, e.g. "KRC:\R1\Program"
};

struct KukaPackage {
  std::vector<KukaPackageFile> files;  ///< ETHERNET xml, the context files, .src, .dat, INSTALL.txt
  std::array<double, 6> start_deg{};   ///< the start pose, controller axes
  std::array<double, 6> lower_deg{}, upper_deg{};  ///< AXISCORR, relative to the start
  std::array<double, 6> monitor_deg{};             ///< AXISCORRMON
  std::string serve_command;                       ///< the PC's `handguide-cli serve …` line
  std::string app_command;                         ///< the same for the desktop app
};

/// Succeeds when generateKukaPackage() can run; otherwise the first problem, naming the setting.
Result<void> validateKukaPackage(const KinematicModel& model, const KukaPackageSettings& settings);

/// Builds every file's text (throws LoadError when validateKukaPackage() fails).
KukaPackage generateKukaPackage(const KinematicModel& model, const KukaPackageSettings& settings);

/// Writes every file of `package` into `folder` (created when missing), each atomically, and
/// returns their paths in the package's order. Throws LoadError naming the folder ("cannot
/// create the folder: …") or the file that could not be written.
std::vector<std::filesystem::path> writeKukaPackage(const KukaPackage& package,
                                                    const std::filesystem::path& folder);

}  // namespace hg
