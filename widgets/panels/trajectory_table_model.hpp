#pragma once
/// The waypoint table of a TrajectoryDocument (model/view, so 100,000 rows cost nothing until
/// shown): column 0 is the time (s), then one column per joint in degrees (commanded). Editing a
/// joint cell pushes the core's SetWaypointJointsCommand onto the document's undo stack;
/// values outside the robot's joint limits are refused before anything changes.

#include <Eigen/Core>
#include <QAbstractTableModel>
#include <QPointer>

#include "bridge/trajectory_document.hpp"  // QPointer<TrajectoryDocument> needs the whole type

namespace hg {

class TrajectoryTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  explicit TrajectoryTableModel(QObject* parent = nullptr);
  /// Shows `document` (null: nothing).
  void setDocument(TrajectoryDocument* document);
  TrajectoryDocument* document() const { return m_document; }
  /// The robot's joint limits (rad): edits outside them are refused. Empty: no check.
  void setJointLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;

 signals:
  /// An edit was refused by the core's validation (the message says why).
  void editRefused(const QString& message);

 private:
  QPointer<TrajectoryDocument> m_document;
  int m_rows = 0;  ///< rows the view knows of
  Eigen::VectorXd m_lower, m_upper;
};

}  // namespace hg
