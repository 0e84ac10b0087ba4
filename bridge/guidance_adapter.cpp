#include "bridge/guidance_adapter.hpp"

#include "bridge/session_controller.hpp"
#include "bridge/session_slot.hpp"
#include "core/kinematics/home_pose.hpp"

namespace hg {

GuidanceAdapter::GuidanceAdapter(SessionSlot& slot, QObject* parent)
    : QObject(parent), m_slot(slot) {}

JointVector GuidanceAdapter::commandedJoints() const {
  return m_slot.session ? m_slot.session->guidance().joints() : JointVector();
}

bool GuidanceAdapter::commandJoints(const JointVector& q) {
  Session* session = m_slot.session.get();
  if (!session) return false;
  if (const Result<void> sent = session->commandJoints(q); !sent) {
    const std::string why = sent.error().text();
    // A slider drag sends many: the log says it once until a command goes through.
    if (why != m_last_refusal)
      emit message(SessionController::Warning,
                   tr("Joint command refused: %1").arg(QString::fromStdString(why)));
    m_last_refusal = why;
    return false;
  }
  m_last_refusal.clear();
  emit targetsChanged();
  return true;
}

JointVector GuidanceAdapter::homeJoints() const {
  const Session* session = m_slot.session.get();
  if (!session) return {};
  return homePose(session->robot().model(), session->robot().kinematics()).q;
}

bool GuidanceAdapter::home() {
  if (!commandJoints(homeJoints())) return false;
  emit message(SessionController::Info, tr("Moving home."));
  return true;
}

void GuidanceAdapter::setGain(double gain) {
  if (!m_slot.session) return;
  m_slot.session->guidance().setGain(gain);
  emit settingsChanged();
}

void GuidanceAdapter::setZoneFactor(double factor) {
  if (!m_slot.session) return;
  m_slot.session->guidance().setZoneFactor(factor);
  emit settingsChanged();
}

void GuidanceAdapter::setFilterSettings(const HandFilterSettings& filter) {
  if (!m_slot.session) return;
  m_slot.session->guidance().setFilterSettings(filter);
  emit settingsChanged();
}

Result<RobotLink*> GuidanceAdapter::beginReplay() {
  if (!m_slot.session) return fail(ErrorKind::Unavailable, "", "no robot model is loaded");
  return m_slot.session->control().beginReplay();
}

void GuidanceAdapter::endReplay() {
  if (!m_slot.session) return;
  m_slot.session->control().endReplay();
  emit targetsChanged();
}

}  // namespace hg
