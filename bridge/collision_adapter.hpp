#pragma once
/// Collision checking in the desktop app (core/collision): on by default; off withdraws every
/// check, the links' own pairs too. The scan joins the collision world whenever the robot has a
/// place in it (an accepted registration, from the app or a headset, a restored or manual
/// placement), and is rebuilt or withdrawn when the scan or that place changes (the runner's
/// CollisionScene, as in every driver). This hands the scan over and logs what the scene did.
///
/// Threading: GUI thread only.

#include <QObject>
#include <QString>
#include <cstdint>

namespace hg {

class CollisionScene;
class ScanAdapter;
struct CollisionSceneReport;
struct SessionSlot;

class CollisionAdapter : public QObject {
  Q_OBJECT

 public:
  /// `slot` and `scans` outlive this adapter.
  CollisionAdapter(SessionSlot& slot, const ScanAdapter& scans, QObject* parent = nullptr);

  bool checking() const { return m_checking; }
  void setChecking(bool on);
  /// Whether the scan is in the collision world now, as the session's place stands.
  bool scanActive() const;
  /// The runner's collision scene (null without a session).
  const CollisionScene* scene() const;
  /// The Session started (the first model loaded): it takes the checking switch and the scan.
  /// A robot switched in later keeps both (the runner's scene builds the world anew).
  void sessionStarted();
  /// Logs what the scene's builds did since the last poll (SessionController::poll()).
  void poll();

 signals:
  /// A line for the session log (SessionController::Level).
  void message(int level, const QString& text);

 private:
  /// Hands the scan to the collision scene when it changed (not for a recolouring).
  void refreshScan();
  void logSceneReport(const CollisionSceneReport& report);

  SessionSlot& m_slot;
  const ScanAdapter& m_scans;
  bool m_checking = true;
  std::uint64_t m_scene_scan_generation = 0;  ///< ScanAdapter::generation() in the scene
};

}  // namespace hg
