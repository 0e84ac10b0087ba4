#include "core/trajectory/trajectory.hpp"

#include <cmath>
#include <cstring>
#include <ctime>
#include <set>
#include <sstream>

namespace hg {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  return a.size() == 0 ||
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

std::string number(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

}  // namespace

bool Waypoint::operator==(const Waypoint& other) const {
  return sameBits(t_s, other.t_s) && sameBits(q, other.q) && sameBits(measured, other.measured);
}

double Trajectory::duration() const {
  return waypoints.size() < 2 ? 0.0 : waypoints.back().t_s - waypoints.front().t_s;
}

bool Trajectory::operator==(const Trajectory& other) const {
  return metadata == other.metadata && interpolation == other.interpolation &&
         waypoints == other.waypoints;
}

std::vector<TrajectoryProblem> validateTrajectory(const Trajectory& trajectory) {
  std::vector<TrajectoryProblem> problems;
  const auto& names = trajectory.metadata.joint_names;
  if (names.empty()) problems.push_back({-1, "joint_names", "is empty"});
  std::set<std::string> seen;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (names[j].empty())
      problems.push_back({-1, "joint_names[" + std::to_string(j) + "]", "is empty"});
    else if (!seen.insert(names[j]).second)
      problems.push_back(
          {-1, "joint_names[" + std::to_string(j) + "]", "repeats '" + names[j] + "'"});
  }
  const int dof = trajectory.dof();
  const auto checkVector = [&](int index, const char* field, const Eigen::VectorXd& v) {
    if (v.size() != dof) {
      problems.push_back({index, field,
                          "has " + std::to_string(v.size()) + " values, the trajectory has " +
                              std::to_string(dof) + " joints"});
      return;
    }
    for (int j = 0; j < dof; ++j)
      if (!std::isfinite(v[j]))
        problems.push_back(
            {index, std::string(field) + "[" + std::to_string(j) + "]", "is " + number(v[j])});
  };
  for (std::size_t i = 0; i < trajectory.waypoints.size(); ++i) {
    const Waypoint& w = trajectory.waypoints[i];
    const int index = static_cast<int>(i);
    if (!std::isfinite(w.t_s) || w.t_s < 0.0)
      problems.push_back({index, "t", number(w.t_s) + " is not a finite time ≥ 0"});
    else if (i > 0 && std::isfinite(trajectory.waypoints[i - 1].t_s) &&
             !(w.t_s > trajectory.waypoints[i - 1].t_s))
      problems.push_back({index, "t",
                          number(w.t_s) + " does not come after the previous waypoint's " +
                              number(trajectory.waypoints[i - 1].t_s)});
    checkVector(index, "q", w.q);
    if (w.measured.size() != 0) checkVector(index, "measured", w.measured);
  }
  return problems;
}

std::string describe(const TrajectoryProblem& problem) {
  std::string text;
  if (problem.waypoint >= 0) text = "waypoint " + std::to_string(problem.waypoint) + ", ";
  return text + problem.field + ": " + problem.reason;
}

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

const char* interpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Pchip:
      return "pchip";
    case Interpolation::StopAtWaypoints:
      return "stop_at_waypoints";
    case Interpolation::Quintic:
      return "quintic";
  }
  return "pchip";
}

}  // namespace hg
