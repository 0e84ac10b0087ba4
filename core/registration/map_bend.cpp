#include "core/registration/map_bend.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace hg {
namespace {

constexpr double kBandM = 0.04;
constexpr std::size_t kMinPoints = 500;
constexpr double kMinSpanM = 1.0;

/// Mean square residual of the least-squares fit of h over the basis rows of `A`.
double meanSquareResidual(const Eigen::MatrixXd& A, const Eigen::VectorXd& h) {
  const Eigen::VectorXd x = (A.transpose() * A).ldlt().solve(A.transpose() * h);
  return (A * x - h).squaredNorm() / static_cast<double>(h.size());
}

}  // namespace

double mapBend(const PointCloud& scan, const std::vector<Eigen::Vector4d>& planes,
               const Eigen::Vector3d& centre, double radius_m) {
  double sum = 0.0;
  std::size_t weight = 0;
  const double r2 = radius_m * radius_m;
  for (const Eigen::Vector4d& plane : planes) {
    const Eigen::Vector3d n = plane.head<3>().normalized();
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    std::vector<Eigen::Vector3d> local;  // (along u, along v, height) about the centre
    for (const Eigen::Vector3f& p : scan.points) {
      const Eigen::Vector3d x = p.cast<double>();
      const double height = n.dot(x) + plane[3];
      if (std::abs(height) >= kBandM || (x - centre).squaredNorm() > r2) continue;
      local.emplace_back(u.dot(x - centre), v.dot(x - centre), height);
    }
    if (local.size() < kMinPoints) continue;
    double min_u = 1e9, max_u = -1e9, min_v = 1e9, max_v = -1e9;
    for (const auto& l : local) {
      min_u = std::min(min_u, l.x()), max_u = std::max(max_u, l.x());
      min_v = std::min(min_v, l.y()), max_v = std::max(max_v, l.y());
    }
    if (std::max(max_u - min_u, max_v - min_v) < kMinSpanM) continue;
    const auto count = static_cast<Eigen::Index>(local.size());
    Eigen::MatrixXd flat(count, 3), quadric(count, 6);
    Eigen::VectorXd h(count);
    for (Eigen::Index i = 0; i < count; ++i) {
      const double a = local[i].x(), b = local[i].y();
      flat.row(i) << 1.0, a, b;
      quadric.row(i) << 1.0, a, b, a * a, a * b, b * b;
      h[i] = local[i].z();
    }
    const double bend2 = meanSquareResidual(flat, h) - meanSquareResidual(quadric, h);
    sum += std::max(0.0, bend2) * static_cast<double>(local.size());
    weight += local.size();
  }
  return weight > 0 ? std::sqrt(sum / static_cast<double>(weight)) : 0.0;
}

}  // namespace hg
