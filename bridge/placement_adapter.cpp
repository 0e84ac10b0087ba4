#include "bridge/placement_adapter.hpp"

#include <cmath>

#include "bridge/session_slot.hpp"

namespace hg {

Eigen::Isometry3d T_world_seed(const CellSeed& seed) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = seed.position_m;
  T.linear() = Eigen::AngleAxisd(seed.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

PlacementAdapter::PlacementAdapter(SessionSlot& slot, QObject* parent)
    : QObject(parent), m_slot(slot) {}

const Eigen::Isometry3d& PlacementAdapter::T_world_base() const {
  static const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  return m_slot.session ? m_slot.session->placement().T_world_base() : identity;
}

void PlacementAdapter::setT_world_base(const Eigen::Isometry3d& T_world_base) {
  Session* session = m_slot.session.get();
  if (!session) return;
  session->placement().setT_world_base(T_world_base);
  m_announced_generation = session->placement().generation();
  emit placementChanged();
}

void PlacementAdapter::acceptRegistration(const RobotPlacement& registration) {
  Session* session = m_slot.session.get();
  if (!session) return;
  session->placement().acceptRegistration(registration);
  m_announced_generation = session->placement().generation();
  emit placementChanged();
}

void PlacementAdapter::restoreRegistration(const RobotPlacement& registration) {
  Session* session = m_slot.session.get();
  if (!session) return;
  session->placement().restoreRegistration(registration);
  m_announced_generation = session->placement().generation();
  emit placementChanged();
}

const RobotPlacement& PlacementAdapter::current() const {
  static const RobotPlacement none;
  return m_slot.session ? m_slot.session->placement().current() : none;
}

void PlacementAdapter::placeManually(const Eigen::Isometry3d& T_world_base) {
  Session* session = m_slot.session.get();
  if (!session) return;
  session->placement().placeManually(T_world_base);
  m_announced_generation = session->placement().generation();
  emit placementChanged();
}

bool PlacementAdapter::sessionPlacementChanged() {
  const Session* session = m_slot.session.get();
  if (!session || session->placement().generation() == m_announced_generation) return false;
  m_announced_generation = session->placement().generation();
  emit placementChanged();
  return true;
}

Placement PlacementAdapter::placement() const {
  return m_slot.session ? m_slot.session->placement().kind() : Placement::None;
}

void PlacementAdapter::setDisplayScale(double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) return;
  m_display_scale = scale;
  emit placementChanged();
}

Eigen::Affine3d PlacementAdapter::T_world_display() const {
  return Eigen::Affine3d(T_world_base().matrix()) * Eigen::Scaling(m_display_scale);
}

void PlacementAdapter::setSeed(const CellSeed& seed) {
  m_seed = seed;
  emit seedChanged();
}

}  // namespace hg
