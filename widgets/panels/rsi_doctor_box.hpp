#pragma once
/// "Test Connection" in the Connections panel: the RSI doctor (core/link/rsi_doctor.hpp, as
/// `handguide-cli rsi-doctor` runs it) on the RSI address and port for a chosen number of
/// seconds, optionally against the controller's ETHERNET configuration file, with a progress
/// bar and Cancel; then its verdict and the measurements, the lines the CLI prints. It refuses
/// while our RSI server serves on that port (both would bind it).
///
/// Threading: GUI thread; the doctor runs on a worker thread with copies of the settings and
/// the model, and finished() is emitted on the GUI thread.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QStringList>
#include <QTimer>
#include <QWidget>
#include <atomic>
#include <memory>

#include "core/link/rsi_doctor.hpp"

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace hg {

class SessionController;

class RsiDoctorBox : public QWidget {
  Q_OBJECT

 public:
  /// Listens where `host` and `port` (the panel's RSI fields) say when a test starts.
  RsiDoctorBox(SessionController& controller, const QLineEdit& host, const QSpinBox& port,
               QWidget* parent = nullptr);
  ~RsiDoctorBox() override;

  /// Starts a test; false with the reason shown when it cannot run.
  bool start();
  /// Ends a running test early; nothing is judged.
  void cancel();
  /// From start() until its result is shown (finished() is emitted).
  bool running() const { return m_running; }

  QDoubleSpinBox* secondsBox() const { return m_seconds; }
  QLineEdit* configEdit() const { return m_config; }
  QPushButton* testButton() const { return m_test; }
  QProgressBar* progressBar() const { return m_progress; }
  /// What the box says now: the verdict and the measurements, or why it did not run.
  const QStringList& resultLines() const { return m_lines; }

 signals:
  void runningChanged(bool running);
  void finished();

 private:
  /// The report, or why nothing ran (the error's `where` is the address listened on).
  void showResult(const Result<RsiDoctorReport>& ran);
  void showLines(const QStringList& lines);
  void updateControls();

  SessionController& m_controller;
  const QLineEdit& m_host;
  const QSpinBox& m_port;
  QDoubleSpinBox* m_seconds = nullptr;
  QLineEdit* m_config = nullptr;
  QPushButton* m_browse = nullptr;
  QPushButton* m_test = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_result = nullptr;
  QStringList m_lines;
  std::shared_ptr<std::atomic<bool>> m_stop;
  bool m_running = false;
  bool m_cancelled = false;
  double m_duration_s = 0.0;
  QElapsedTimer m_clock;
  QTimer m_tick;
  QFutureWatcher<Result<RsiDoctorReport>> m_watcher;
};

}  // namespace hg
