#include "widgets/panels/trajectory_table_model.hpp"

#include "bridge/number_format.hpp"
#include "bridge/trajectory_document.hpp"

namespace hg {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

TrajectoryTableModel::TrajectoryTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void TrajectoryTableModel::setDocument(TrajectoryDocument* document) {
  beginResetModel();
  if (m_document) disconnect(m_document, nullptr, this, nullptr);
  m_document = document;
  if (m_document)
    connect(m_document, &TrajectoryDocument::changed, this, [this] {
      // The same rows: a value changed (the selection stays); otherwise the rows are new.
      if (rowCount() == m_rows) {
        if (m_rows > 0) emit dataChanged(index(0, 0), index(m_rows - 1, columnCount() - 1));
        return;
      }
      beginResetModel();
      m_rows = static_cast<int>(m_document->trajectory().size());
      endResetModel();
    });
  m_rows = m_document ? static_cast<int>(m_document->trajectory().size()) : 0;
  endResetModel();
}

void TrajectoryTableModel::setJointLimits(const Eigen::VectorXd& lower,
                                          const Eigen::VectorXd& upper) {
  m_lower = lower;
  m_upper = upper;
}

int TrajectoryTableModel::rowCount(const QModelIndex& parent) const {
  if (parent.isValid() || !m_document) return 0;
  return static_cast<int>(m_document->trajectory().size());
}

int TrajectoryTableModel::columnCount(const QModelIndex& parent) const {
  if (parent.isValid() || !m_document) return 0;
  return 1 + m_document->trajectory().dof();
}

QVariant TrajectoryTableModel::data(const QModelIndex& index, int role) const {
  if (!m_document || !index.isValid()) return {};
  const Waypoint& waypoint = m_document->trajectory().waypoints[index.row()];
  if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole && role != Qt::EditRole) return {};
  if (index.column() == 0)
    return role == Qt::EditRole ? waypoint.t_s : QVariant(localNumber(waypoint.t_s, 3));
  const double degrees = waypoint.q[index.column() - 1] / kDeg;
  return role == Qt::EditRole ? QVariant(degrees) : QVariant(localNumber(degrees, 2));
}

QVariant TrajectoryTableModel::headerData(int section, Qt::Orientation orientation,
                                          int role) const {
  if (role != Qt::DisplayRole) return {};
  if (orientation == Qt::Vertical) return section;
  if (section == 0) return tr("t (s)");
  if (!m_document) return {};
  const auto& names = m_document->trajectory().metadata.joint_names;
  return section - 1 < static_cast<int>(names.size())
             ? tr("%1 (°)").arg(QString::fromStdString(names[section - 1]))
             : QVariant();
}

Qt::ItemFlags TrajectoryTableModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags flags = QAbstractTableModel::flags(index);
  if (index.isValid() && index.column() > 0) flags |= Qt::ItemIsEditable;
  return flags;
}

bool TrajectoryTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!m_document || role != Qt::EditRole || index.column() < 1) return false;
  bool ok = false;
  const double degrees = value.toDouble(&ok);
  if (!ok) return false;
  const int joint = index.column() - 1;
  Eigen::VectorXd q = m_document->trajectory().waypoints[index.row()].q;
  q[joint] = degrees * kDeg;
  if (joint < m_lower.size() && joint < m_upper.size() &&
      (q[joint] < m_lower[joint] || q[joint] > m_upper[joint])) {
    emit editRefused(tr("%1 = %2° is outside its limits %3° … %4°")
                         .arg(headerData(index.column(), Qt::Horizontal, Qt::DisplayRole)
                                  .toString()
                                  .section(' ', 0, 0))
                         .arg(localNumber(degrees, 2))
                         .arg(localNumber(m_lower[joint] / kDeg, 1))
                         .arg(localNumber(m_upper[joint] / kDeg, 1)));
    return false;
  }
  const QString why =
      m_document->push(std::make_unique<SetWaypointJointsCommand>(index.row(), std::move(q)));
  if (!why.isEmpty()) {
    emit editRefused(why);
    return false;
  }
  return true;
}

}  // namespace hg
