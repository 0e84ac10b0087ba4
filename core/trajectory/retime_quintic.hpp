#pragma once
/// The Quintic law's retiming (used by retimeTrajectory(); see retime.hpp for the guarantees).

#include <Eigen/Core>
#include <vector>

#include "core/trajectory/retime.hpp"

namespace hg {

/// Segment durations at 100 % for the Quintic law: starting from `initial` (feasible or not),
/// one uniform scale makes the largest limit ratio 1, then Gauss–Seidel sweeps shorten each
/// segment as far as the segments its duration influences stay within the limits. `moving`
/// flags the segments in which some joint moves (the others keep their duration). Returns
/// false when `progress` cancelled.
bool quinticDurations(const Eigen::MatrixXd& q, const std::vector<bool>& moving,
                      const MotionLimits& limits, const RetimeSettings& settings,
                      std::vector<double>& h, int& iterations, ProgressSink* progress);

/// Each segment's binding limit (the planning limits: acceleration and jerk at (1 − margin),
/// the TCP cap at (1 − tcp_margin) when settings.tcp_model is set).
std::vector<SegmentLimit> quinticLimits(const Eigen::MatrixXd& q, const std::vector<double>& h,
                                        const MotionLimits& limits, const RetimeSettings& settings);

}  // namespace hg
