#pragma once
/// KUKA KRL export (KR C4, KSS 8): a `.src`/`.dat` pair per module with DEF/END and the standard
/// INI fold (`BAS (#INITMOV,0 )`), axis velocity and acceleration via `BAS(#VEL_PTP,..)` and
/// `BAS(#ACC_PTP,..)`, then PTP motions to E6AXIS points in the controller's axis convention
/// (degrees, through a per-axis sign/offset mapping; identity for the bundled KR 5), with C_PTP
/// approximation (`$APO.CPTP`). The first point is approached exactly at a low velocity (the BCO
/// run); the path follows at the program velocity and ends exactly on the last point.
///
/// Long programs are split: at most max_points_per_module points per module NAME_P1, NAME_P2, …,
/// called in order from the main program NAME (which holds the first point and the settings).
/// Names follow the KRL identifier rules (≤ 24 characters, letters, digits and underscore, not
/// starting with a digit, not a keyword); a name that breaks them is sanitised and the program's
/// notes say so. The trajectory's times are not exported: the controller plans its own PTP
/// profiles (see FORMAT.md).
///
/// Points that move no axis by more than min_step_deg from the last point written (a recording's
/// standing still, 50 of them a second) are dropped before writing: each would cost the
/// controller an interpreter step and an approximation for no motion. The last point is always
/// written; a dropped point's segment velocity passes to the next point written (the larger).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

/// Controller axis angle = sign · degrees(joint value) + offset_deg, per axis A1 … A6.
struct KrlAxisMapping {
  std::array<double, 6> sign{1, 1, 1, 1, 1, 1};  ///< +1 or −1
  std::array<double, 6> offset_deg{};            ///< degrees
};

struct KrlSettings {
  std::string program_name = "HG_TRAJECTORY";  ///< sanitised to a KRL identifier
  double velocity_percent = 20.0;              ///< $VEL_AXIS along the path, (0, 100]
  double acceleration_percent = 50.0;          ///< $ACC_AXIS, (0, 100]
  double approach_velocity_percent = 10.0;     ///< the first PTP (BCO run), (0, 100]
  double approximation_percent = 50.0;         ///< $APO.CPTP for C_PTP, [1, 100]; 0: exact stops
  int max_points_per_module = 500;             ///< split above this many points (≥ 1)
  KrlAxisMapping axes;
  /// Per point 1 … n−1 the path velocity (percent of the axes' maximum speeds) of the motion
  /// that reaches it, as the retimed trajectory moves (retimedVelocityPercents()); when empty,
  /// velocity_percent holds for the whole path.
  std::vector<double> segment_velocity_percent;
  int decimals = 4;            ///< digits after the point in angles (1 … 6)
  double min_step_deg = 0.01;  ///< drop points closer than this in every axis (0: keep all)
  bool crlf = true;            ///< CRLF line ends, as the controller writes them
};

/// One file of the program, e.g. {"PICK.src", "..."}.
struct KrlFile {
  std::string name;
  std::string text;
};

struct KrlProgram {
  std::string program_name;        ///< the (sanitised) main program's name
  std::vector<KrlFile> files;      ///< main .src, main .dat, then each part's .src and .dat
  std::vector<std::string> notes;  ///< e.g. how a name was sanitised
  int points = 0;                  ///< E6AXIS points declared
  int dropped_points = 0;          ///< waypoints within min_step_deg of the point before
  int modules = 0;                 ///< modules written (main included)
};

/// A KRL identifier made from `wanted`, and whether (and why) it differs.
struct KrlIdentifier {
  std::string name;
  bool changed = false;
  std::string reason;  ///< empty when unchanged
};

/// True when `name` obeys the identifier rules within max_length characters.
bool isKrlIdentifier(const std::string& name, std::size_t max_length = 24);
/// Replaces runs of invalid characters by '_', prefixes a leading digit (or a keyword) with
/// "P_", truncates to max_length; empty input gives "HG_TRAJECTORY".
KrlIdentifier sanitizeKrlIdentifier(const std::string& wanted, std::size_t max_length = 24);

/// Succeeds when exportKrl() can run: 6 joints, finite values, settings within their ranges, and
/// every mapped angle finite.
Result<void> validateKrlExport(const Trajectory& trajectory, const KrlSettings& settings);

/// The velocity of each segment of a retimed trajectory as KRL PTP velocities: per segment the
/// largest of the joints' peak speeds over their maximum speeds (`max_speed_rad_s`, the URDF
/// limits the controller's machine data hold), in percent, at least 1 %. PTP synchronises the
/// axes, so the leading axis moves as fast as in the retimed motion and the others follow.
std::vector<double> retimedVelocityPercents(const Trajectory& trajectory,
                                            const Eigen::VectorXd& max_speed_rad_s);

/// Builds the program text (precondition: validateKrlExport() succeeds; throws LoadError if not).
KrlProgram exportKrl(const Trajectory& trajectory, const KrlSettings& settings = {});

/// Writes every file into `directory` (created if missing), each atomically.
void writeKrl(const KrlProgram& program, const std::filesystem::path& directory);

/// Syntax-level self-check of a generated program: balanced DEF/END and DEFDAT/ENDDAT and FOLDs,
/// file names matching their DEF/DEFDAT, every statement one of the forms the exporter writes,
/// every PTP point declared in its module's .dat, every called module present and declared EXT,
/// identifier rules, and numeric formats; also the RSI program's forms
/// (core/kuka/kuka_package.hpp): DECL INT before the first statement, RSI_CREATE/ON/OFF/DELETE on
/// declared variables, each checked by a balanced `IF (RET <> RSIOK) THEN HALT ENDIF`, and
/// RSI_MOVECORR(). Returns one line per problem ("FILE:LINE: problem").
std::vector<std::string> checkKrlProgram(const std::vector<KrlFile>& files);

}  // namespace hg
