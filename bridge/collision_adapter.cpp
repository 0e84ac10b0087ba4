#include "bridge/collision_adapter.hpp"

#include <cmath>

#include "bridge/number_format.hpp"
#include "bridge/scan_adapter.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/session_slot.hpp"

namespace hg {

CollisionAdapter::CollisionAdapter(SessionSlot& slot, const ScanAdapter& scans, QObject* parent)
    : QObject(parent), m_slot(slot), m_scans(scans) {
  connect(&scans, &ScanAdapter::scanChanged, this, &CollisionAdapter::refreshScan);
}

void CollisionAdapter::setChecking(bool on) {
  m_checking = on;
  if (m_slot.session) m_slot.session->guard().setCollisionEnabled(on);
  emit message(SessionController::Info,
               on ? tr("Collision checking on.") : tr("Collision checking off."));
}

bool CollisionAdapter::scanActive() const {
  return m_checking && m_slot.runner &&
         m_slot.runner->scene().status() == CollisionScene::Status::InPlace;
}

const CollisionScene* CollisionAdapter::scene() const {
  return m_slot.runner ? &m_slot.runner->scene() : nullptr;
}

void CollisionAdapter::sessionStarted() {
  if (m_slot.session) m_slot.session->guard().setCollisionEnabled(m_checking);
  refreshScan();
}

void CollisionAdapter::refreshScan() {
  if (!m_slot.runner || m_scans.generation() == m_scene_scan_generation) return;
  m_scene_scan_generation = m_scans.generation();
  const ScanData& scan = m_scans.scan();
  if (scan.empty())
    m_slot.runner->scene().clearScan();
  else
    m_slot.runner->scene().setScan(scan.points);
}

void CollisionAdapter::poll() {
  if (!m_slot.runner) return;
  CollisionScene& scene = m_slot.runner->scene();
  if (const auto report = scene.takeReport()) logSceneReport(*report);
  if (const auto cycle = scene.takeCycleCheckReport()) {
    const double cm = cycle->resolution_m * 100.0;
    if (cycle->ok)
      emit message(SessionController::Info,
                   tr("Per-cycle scan check on (%1 cm field).")
                       .arg(localNumber(cm, std::abs(cm - std::round(cm)) < 1e-9 ? 0 : 1)));
    else
      emit message(
          SessionController::Warning,
          tr("Per-cycle scan check not built: %1").arg(QString::fromStdString(cycle->error)));
  }
}

void CollisionAdapter::logSceneReport(const CollisionSceneReport& report) {
  if (!report.ok) {
    emit message(SessionController::Warning,
                 tr("Collision checking: %1").arg(QString::fromStdString(report.error)));
    return;
  }
  if (report.with_scan)
    emit message(SessionController::Info,
                 tr("Collision checking against the scan (%1 points): motion slows near it and "
                    "stops short of it.")
                     .arg(report.scan_points));
}

}  // namespace hg
