// Closed-form inverse kinematics for ortho-parallel-wrist arms, following
// M. Brandstötter, A. Angerer, M. Hofbaur, "An analytical solution of the inverse kinematics
// problem of industrial serial manipulators with an ortho-parallel basis and a spherical wrist",
// Austrian Robotics Workshop 2014. Equation numbers below refer to that paper.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "core/kinematics/ik.hpp"

namespace hg {
namespace {

constexpr double kPi = std::numbers::pi;
using Arm = std::array<double, 6>;

/// The up to eight OPW-space solutions; NaN entries mark unreachable branches.
std::array<Arm, 8> opwSolutions(const OpwParameters& p, const Eigen::Isometry3d& T,
                                double theta4_hint = 0.0) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d c = T.translation() - p.c4 * R.col(2);  // wrist centre, Eq. (2)

  const double nx1 = std::sqrt(c.x() * c.x() + c.y() * c.y() - p.b * p.b) - p.a1;  // Eq. (5)
  const double tmp1 = std::atan2(c.y(), c.x());
  const double tmp2 = std::atan2(p.b, nx1 + p.a1);
  const double theta1_i = tmp1 - tmp2;  // Eq. (6)
  const double theta1_ii = tmp1 + tmp2 - kPi;

  const double tmp3 = c.z() - p.c1;
  const double s1_2 = nx1 * nx1 + tmp3 * tmp3;  // Eq. (7)
  const double tmp4 = nx1 + 2.0 * p.a1;
  const double s2_2 = tmp4 * tmp4 + tmp3 * tmp3;
  const double kappa_2 = p.a2 * p.a2 + p.c3 * p.c3;
  const double c2_2 = p.c2 * p.c2;
  const double s1 = std::sqrt(s1_2), s2 = std::sqrt(s2_2);

  const double tmp13 = std::acos((s1_2 + c2_2 - kappa_2) / (2.0 * s1 * p.c2));  // Eq. (8)
  const double tmp14 = std::atan2(nx1, tmp3);
  const double theta2_i = -tmp13 + tmp14;
  const double theta2_ii = tmp13 + tmp14;
  const double tmp15 = std::acos((s2_2 + c2_2 - kappa_2) / (2.0 * s2 * p.c2));
  const double tmp16 = std::atan2(tmp4, tmp3);
  const double theta2_iii = -tmp15 - tmp16;
  const double theta2_iv = tmp15 - tmp16;

  const double tmp9 = 2.0 * p.c2 * std::sqrt(kappa_2);  // Eq. (9)
  const double tmp10 = std::atan2(p.a2, p.c3);
  const double tmp11 = std::acos((s1_2 - c2_2 - kappa_2) / tmp9);
  const double tmp12 = std::acos((s2_2 - c2_2 - kappa_2) / tmp9);
  const double theta3_i = tmp11 - tmp10;
  const double theta3_ii = -tmp11 - tmp10;
  const double theta3_iii = tmp12 - tmp10;
  const double theta3_iv = -tmp12 - tmp10;

  const std::array<std::array<double, 3>, 4> arms = {{{theta1_i, theta2_i, theta3_i},
                                                      {theta1_i, theta2_ii, theta3_ii},
                                                      {theta1_ii, theta2_iii, theta3_iii},
                                                      {theta1_ii, theta2_iv, theta3_iv}}};
  std::array<Arm, 8> out;
  for (int k = 0; k < 4; ++k) {
    const auto [t1, t2, t3] = arms[k];
    const double sin1 = std::sin(t1), cos1 = std::cos(t1);
    const double s23 = std::sin(t2 + t3), c23 = std::cos(t2 + t3);
    // Wrist orientation R_ce = R_0cᵀ R, Eq. (10)-(12).
    const double m = R(0, 2) * s23 * cos1 + R(1, 2) * s23 * sin1 + R(2, 2) * c23;
    double theta5 = std::atan2(std::sqrt(std::max(0.0, 1.0 - m * m)), m);
    double theta4 = std::atan2(R(1, 2) * cos1 - R(0, 2) * sin1,
                               R(0, 2) * c23 * cos1 + R(1, 2) * c23 * sin1 - R(2, 2) * s23);
    double theta6 = std::atan2(R(0, 1) * s23 * cos1 + R(1, 1) * s23 * sin1 + R(2, 1) * c23,
                               -R(0, 0) * s23 * cos1 - R(1, 0) * s23 * sin1 - R(2, 0) * c23);
    if (std::abs(std::sin(theta5)) < 1e-10) {
      // Wrist singularity: only θ4 ± θ6 is defined. Keep θ4 at the hint (the seed's value).
      const Eigen::Matrix3d R0c = (Eigen::AngleAxisd(t1, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(t2 + t3, Eigen::Vector3d::UnitY()))
                                      .toRotationMatrix();
      const Eigen::Matrix3d Rce = R0c.transpose() * R;
      theta4 = theta4_hint;
      if (m > 0) {  // R_ce = Rz(θ4 + θ6)
        theta5 = 0.0;
        theta6 = std::atan2(Rce(1, 0), Rce(0, 0)) - theta4;
      } else {  // R_ce = Ry(π) Rz(θ6 − θ4)
        theta5 = kPi;
        theta6 = std::atan2(Rce(1, 0), Rce(1, 1)) + theta4;
      }
    }
    out[2 * k] = {t1, t2, t3, theta4, theta5, theta6};
    out[2 * k + 1] = {t1, t2, t3, theta4 + kPi, -theta5, theta6 - kPi};
  }
  return out;
}

/// The OPW arm's forward kinematics in its canonical frame (OPW-space angles).
Eigen::Isometry3d opwForward(const OpwParameters& p, const Arm& q) {
  const double psi3 = std::atan2(p.a2, p.c3);
  const double k = std::sqrt(p.a2 * p.a2 + p.c3 * p.c3);
  const double cx1 = p.c2 * std::sin(q[1]) + k * std::sin(q[1] + q[2] + psi3) + p.a1;
  const double cy1 = p.b;
  const double cz1 = p.c2 * std::cos(q[1]) + k * std::cos(q[1] + q[2] + psi3);
  const Eigen::Vector3d c(cx1 * std::cos(q[0]) - cy1 * std::sin(q[0]),
                          cx1 * std::sin(q[0]) + cy1 * std::cos(q[0]), cz1 + p.c1);
  const Eigen::Matrix3d R0c = (Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(q[1] + q[2], Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
  const Eigen::Matrix3d Rce = (Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R0c * Rce;
  T.translation() = c + p.c4 * T.linear().col(2);
  return T;
}

double wrapToPi(double angle) { return std::remainder(angle, 2.0 * kPi); }

/// The 2π-equivalent of `value` within [lower, upper] nearest `target`, or NaN when none fits.
double nearestEquivalent(double value, double target, double lower, double upper) {
  double best = std::numeric_limits<double>::quiet_NaN();
  const double base = value + 2.0 * kPi * std::round((target - value) / (2.0 * kPi));
  for (int k = -2; k <= 2; ++k) {
    const double candidate = base + 2.0 * kPi * k;
    if (candidate < lower - 1e-12 || candidate > upper + 1e-12) continue;
    if (std::isnan(best) || std::abs(candidate - target) < std::abs(best - target))
      best = candidate;
  }
  return std::isnan(best) ? best : std::clamp(best, lower, upper);
}

}  // namespace

OpwSolver::OpwSolver(const KinematicModel& model, const OpwParameters& params) : m_params(params) {
  for (int i = 0; i < 6; ++i) {
    m_lower[i] = model.lower[i];
    m_upper[i] = model.upper[i];
  }
}

std::optional<OpwSolver> OpwSolver::create(const KinematicModel& model,
                                           const OpwParameters& params) {
  if (model.dof() != 6) return std::nullopt;
  for (auto type : model.joint_types)
    if (type == JointType::Prismatic) return std::nullopt;
  OpwSolver solver(model, params);
  KinematicData data(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  solver.m_T_opw_tip = Eigen::Isometry3d::Identity();
  solver.m_T_opw_tip = solver.forward(zero).inverse() * tipPose(model, data, zero);
  // The parameters describe this model only if the OPW FK matches the model's FK everywhere.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 32; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    const auto [position, orientation] = poseError(solver.forward(q), tipPose(model, data, q));
    if (position > 1e-9 || orientation > 1e-9) return std::nullopt;
  }
  return solver;
}

Eigen::Isometry3d OpwSolver::forward(const Eigen::VectorXd& q) const {
  Arm opw;
  for (int i = 0; i < 6; ++i) opw[i] = q[i] * m_params.signs[i] - m_params.offsets[i];
  return opwForward(m_params, opw) * m_T_opw_tip;
}

int OpwSolver::configuration(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Arm t;
  for (int i = 0; i < 6; ++i) t[i] = q[i] * m_params.signs[i] - m_params.offsets[i];
  const OpwParameters& p = m_params;
  const double psi3 = std::atan2(p.a2, p.c3);
  const double k = std::sqrt(p.a2 * p.a2 + p.c3 * p.c3);
  const double cx1 = p.c2 * std::sin(t[1]) + k * std::sin(t[1] + t[2] + psi3) + p.a1;
  int bits = 0;
  if (cx1 >= 0) bits |= 1;
  if (t[2] + psi3 >= 0) bits |= 2;
  if (std::sin(t[4]) >= 0) bits |= 4;
  return bits;
}

void OpwSolver::solveAll(const Eigen::Isometry3d& T_base_tip,
                         std::vector<Eigen::VectorXd>& solutions) const {
  solutions.clear();
  for (const Arm& opw : opwSolutions(m_params, T_base_tip * m_T_opw_tip.inverse())) {
    std::array<std::vector<double>, 6> choices;
    bool valid = true;
    for (int i = 0; i < 6 && valid; ++i) {
      const double q = wrapToPi((opw[i] + m_params.offsets[i]) * m_params.signs[i]);
      if (!std::isfinite(q)) valid = false;
      for (int k = -2; k <= 2 && valid; ++k) {
        const double candidate = q + 2.0 * kPi * k;
        if (candidate >= m_lower[i] - 1e-12 && candidate <= m_upper[i] + 1e-12)
          choices[i].push_back(std::clamp(candidate, m_lower[i], m_upper[i]));
      }
      if (choices[i].empty()) valid = false;
    }
    if (!valid) continue;
    std::array<std::size_t, 6> pick{};
    while (true) {
      Eigen::VectorXd q(6);
      for (int i = 0; i < 6; ++i) q[i] = choices[i][pick[i]];
      solutions.push_back(q);
      int i = 0;
      while (i < 6 && ++pick[i] == choices[i].size()) pick[i++] = 0;
      if (i == 6) break;
    }
  }
}

IkResult OpwSolver::solve(const Eigen::Isometry3d& T_base_tip, const Eigen::VectorXd& seed) const {
  IkResult result;
  if (seed.size() != 6 || !seed.allFinite() || !T_base_tip.matrix().allFinite()) return result;
  result.status = IkStatus::NotReached;
  result.q = seed;
  double best_change = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 6, 1> best;
  const double theta4_hint = seed[3] * m_params.signs[3] - m_params.offsets[3];
  for (const Arm& opw : opwSolutions(m_params, T_base_tip * m_T_opw_tip.inverse(), theta4_hint)) {
    Eigen::Matrix<double, 6, 1> q;
    double change = 0;
    for (int i = 0; i < 6; ++i) {
      q[i] = nearestEquivalent((opw[i] + m_params.offsets[i]) * m_params.signs[i], seed[i],
                               m_lower[i], m_upper[i]);
      change += std::abs(q[i] - seed[i]);
    }
    if (std::isfinite(change) && change < best_change) {
      best_change = change;
      best = q;
    }
  }
  if (!std::isfinite(best_change)) {
    result.position_error_m = std::numeric_limits<double>::infinity();
    result.orientation_error_rad = std::numeric_limits<double>::infinity();
    return result;
  }
  result.q = best;
  std::tie(result.position_error_m, result.orientation_error_rad) =
      poseError(T_base_tip, forward(result.q));
  result.status = result.position_error_m < 1e-6 && result.orientation_error_rad < 1e-6
                      ? IkStatus::Success
                      : IkStatus::NotReached;
  return result;
}

}  // namespace hg
