#pragma once
/// The Registration panel: the scan (a file, or the mesh the connected headset uploaded), the
/// seed pose (the cube placed on the robot base in the scan: gizmo or typed numbers),
/// registration of the robot to the scan from the seed (on a worker thread, with progress and
/// cancel), the verdict with Accept / Reject, which call the Session, the result's figures
/// (metrics, residual per iteration, the scan coloured by distance to the model, the hologram
/// moved to the result), and the parameters, folded in an "Advanced" section.
/// Manual placement (teleoperation mode) is the other way to reference the robot. The panel
/// shows what the Session's "registration first" rule allows now; it does not decide it.

#include <QWidget>
#include <optional>
#include <string>
#include <vector>

#include "bridge/scan_adapter.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/session/session_types.hpp"

class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace hg {

class CollapsibleSection;
class HeadsetServerAdapter;
class RegistrationJob;
class RegistrationResults;
class RegistrationSettingsForm;
class SessionController;
struct RegistrationJobResult;

class RegistrationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RegistrationPanel(SessionController& controller, QWidget* parent = nullptr);

  /// The headset server whose uploaded mesh "Use Headset Mesh" takes (may be null).
  void setHeadset(HeadsetServerAdapter* headset);
  /// Starts registration (the "Register" button); false when it cannot start (reason shown).
  bool startRegistration();
  RegistrationJob* job() const { return m_job; }
  /// The result line ("RMS 3.1 mm, fitness 0.93, … — passes the gate").
  QString resultText() const;
  /// The one-line summary of a finished run: "RMS 3.1 mm, fitness 0.93, overlap 0.41, 900 ms —
  /// passes the gate", with ": Accept or Reject it" while it waits for that decision; numbers
  /// in the user's locale.
  static QString summary(const RegistrationResult& result, const RegistrationSettings& settings,
                         bool awaiting_decision);
  /// Accepts the shown result (PlacementKeeper::acceptRegistration); false when there is none
  /// or the gate failed it.
  bool acceptResult();
  /// Rejects the shown result: the placement before the run comes back.
  bool rejectResult();
  /// A result waits for Accept or Reject.
  bool hasPendingResult() const { return m_pending.has_value(); }
  RegistrationSettingsForm* settingsForm() const { return m_settings; }
  /// The folded "Advanced" section that holds the settings form.
  CollapsibleSection* advancedSection() const { return m_advanced; }
  RegistrationResults* results() const { return m_results; }
  /// The result whose figures are shown (pending, accepted or rejected); none before a run.
  const std::optional<RegistrationResult>& shownResult() const { return m_shown; }
  /// Shows a result's figures restored from a cell file, judged by the current settings, with
  /// no decision pending; none clears them.
  void showRestoredResult(const std::optional<RegistrationResult>& result);
  /// What the Session allows headset input to do now, as shown.
  QString ruleText() const;
  /// Takes the connected headset's uploaded mesh as the scan; false when there is none.
  bool useHeadsetMesh();

 private:
  void showSeed();
  void showPlacement();
  void showScan();
  void showRule();
  void applySeed();
  void applyPlacement();
  void showProgress();
  void registrationFinished(const RegistrationJobResult& result);
  void updateDecisionButtons();
  /// Parks the focus on Register (or the panel) before a focused button goes away.
  void keepFocusInRun();

  /// The placement before the pending result was previewed, to restore on Reject.
  struct Previous {
    RobotPlacement placement;  ///< as the Session kept it, figures and date included
    std::vector<Eigen::Vector4f> colors;
    ScanColoring coloring = ScanColoring::Height;
  };

  SessionController& m_controller;
  HeadsetServerAdapter* m_headset = nullptr;
  QDoubleSpinBox* m_seed[4] = {};   ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_place[4] = {};  ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_scale = nullptr;
  QLabel* m_scan = nullptr;
  QPushButton* m_headset_mesh = nullptr;
  RegistrationSettingsForm* m_settings = nullptr;
  CollapsibleSection* m_advanced = nullptr;
  QPushButton* m_register = nullptr;
  QPushButton* m_cancel = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_result = nullptr;
  RegistrationResults* m_results = nullptr;
  QPushButton* m_accept = nullptr;
  QPushButton* m_reject = nullptr;
  QLabel* m_rule = nullptr;
  QTimer* m_poll = nullptr;
  RegistrationJob* m_job = nullptr;
  std::optional<RegistrationResult> m_pending;
  std::optional<RegistrationResult> m_shown;  ///< the figures in m_results
  RegistrationSettings m_pending_settings;    ///< what the shown result was judged against
  Previous m_previous;
};

}  // namespace hg
