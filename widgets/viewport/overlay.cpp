#include "widgets/viewport/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "core/model/primitives.hpp"

namespace hg {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A rotation taking z onto `axis`.
Eigen::Matrix3d alignZ(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
      .toRotationMatrix();
}

Eigen::Matrix4f pose(const Eigen::Vector3d& origin, const Eigen::Matrix3d& R,
                     const Eigen::Vector3d& scale) {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.translation() = origin;
  T.linear() = R * scale.asDiagonal();
  return T.matrix().cast<float>();
}

TriangleMesh makeCone(int segments) {
  TriangleMesh mesh;
  mesh.vertices.emplace_back(0, 0, 1);  // apex
  mesh.vertices.emplace_back(0, 0, 0);  // base centre
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * i / segments;
    mesh.vertices.emplace_back(std::cos(a), std::sin(a), 0);
  }
  for (int i = 0; i < segments; ++i) {
    const auto a = static_cast<std::uint32_t>(2 + i);
    const auto b = static_cast<std::uint32_t>(2 + (i + 1) % segments);
    mesh.triangles.emplace_back(a, b, 0);
    mesh.triangles.emplace_back(b, a, 1);
  }
  return mesh;
}

TriangleMesh makeTorus(int segments, int sides) {
  TriangleMesh mesh;
  for (int i = 0; i < segments; ++i) {
    const double u = 2 * kPi * i / segments;
    for (int j = 0; j < sides; ++j) {
      const double v = 2 * kPi * j / sides;
      const double r = 1.0 + kTorusTube * std::cos(v);
      mesh.vertices.emplace_back(r * std::cos(u), r * std::sin(u), kTorusTube * std::sin(v));
    }
  }
  auto index = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % segments) * sides + (j % sides));
  };
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < sides; ++j) {
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  return mesh;
}

}  // namespace

void Overlay::clear() {
  lines.clear();
  lines_on_top.clear();
  solids.clear();
}

void Overlay::line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color,
                   bool on_top) {
  auto& list = on_top ? lines_on_top : lines;
  list.push_back({a.cast<float>(), color});
  list.push_back({b.cast<float>(), color});
}

void Overlay::arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
                    const Eigen::Vector4f& color) {
  const Eigen::Vector3d d = to - from;
  const double length = d.norm();
  if (length < 1e-9) return;
  const Eigen::Matrix3d R = alignZ(d);
  const double head = std::min(length * 0.35, radius * 6);
  solids.push_back({Primitive::Cylinder, pose(from, R, {radius, radius, length - head}), color});
  solids.push_back(
      {Primitive::Cone,
       pose(from + d * ((length - head) / length), R, {radius * 2.5, radius * 2.5, head}), color});
}

void Overlay::sphere(const Eigen::Vector3d& center, double radius, const Eigen::Vector4f& color) {
  solids.push_back({Primitive::Sphere,
                    pose(center, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(radius)),
                    color});
}

void Overlay::ring(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius,
                   const Eigen::Vector4f& color) {
  solids.push_back(
      {Primitive::Torus, pose(center, alignZ(axis), Eigen::Vector3d::Constant(radius)), color});
}

void Overlay::box(const Eigen::Affine3d& T_world_box, const Eigen::Vector4f& color) {
  solids.push_back({Primitive::Cube, T_world_box.matrix().cast<float>(), color});
}

void addGrid(Overlay& overlay, double half_size_m, double step_m) {
  const int n = static_cast<int>(std::round(half_size_m / step_m));
  const Eigen::Vector4f minor(0.42f, 0.44f, 0.48f, 1.0f), major(0.55f, 0.57f, 0.62f, 1.0f);
  for (int i = -n; i <= n; ++i) {
    if (i == 0) continue;
    const double c = i * step_m;
    const Eigen::Vector4f& color = i % 5 == 0 ? major : minor;
    overlay.line({c, -half_size_m, 0}, {c, half_size_m, 0}, color);
    overlay.line({-half_size_m, c, 0}, {half_size_m, c, 0}, color);
  }
  overlay.line({-half_size_m, 0, 0}, {0, 0, 0}, major);
  overlay.line({0, 0, 0}, {half_size_m, 0, 0}, {0.85f, 0.3f, 0.3f, 1.0f});
  overlay.line({0, -half_size_m, 0}, {0, 0, 0}, major);
  overlay.line({0, 0, 0}, {0, half_size_m, 0}, {0.3f, 0.8f, 0.35f, 1.0f});
}

void addAxes(Overlay& overlay, const Eigen::Isometry3d& T_world_frame, double length_m) {
  const Eigen::Vector3d o = T_world_frame.translation();
  const Eigen::Matrix3d R = T_world_frame.linear();
  const double r = length_m * 0.025;
  overlay.arrow(o, o + R.col(0) * length_m, r, {0.9f, 0.2f, 0.2f, 1.0f});
  overlay.arrow(o, o + R.col(1) * length_m, r, {0.2f, 0.8f, 0.25f, 1.0f});
  overlay.arrow(o, o + R.col(2) * length_m, r, {0.25f, 0.45f, 1.0f, 1.0f});
}

void addWireBox(Overlay& overlay, const Eigen::Affine3d& T_world_box, const Eigen::Vector3d& size,
                const Eigen::Vector4f& color) {
  auto corner = [&](int i) {
    const Eigen::Vector3d c((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                            (i & 4 ? 0.5 : -0.5) * size.z());
    return T_world_box * c;
  };
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) overlay.line(corner(i), corner(i | bit), color);
}

void addHullWireframe(Overlay& overlay, const TriangleMesh& hull, const Eigen::Vector3d& centroid,
                      double factor, const Eigen::Affine3d& T_world_link,
                      const Eigen::Vector4f& color) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& tri : hull.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  auto inflated = [&](std::uint32_t i) {
    return T_world_link * (centroid + factor * (hull.vertices[i].cast<double>() - centroid));
  };
  for (const auto& [a, b] : edges) overlay.line(inflated(a), inflated(b), color);
}

void addClearanceLine(Overlay& overlay, const PairClearance* closest,
                      const Eigen::Affine3d& T_world_base, double slow_down_m, double show_m) {
  if (!closest || !(closest->distance_m <= show_m)) return;
  const Eigen::Vector4f color = clearanceColor(closest->distance_m, closest->stop_m, slow_down_m);
  const Eigen::Vector3d a = T_world_base * closest->point_a;
  const Eigen::Vector3d b = T_world_base * closest->point_b;
  overlay.line(a, b, color, true);
  overlay.sphere(a, 0.008, color);
  overlay.sphere(b, 0.008, color);
}

Eigen::Vector4f clearanceColor(double distance_m, double stop_m, double slow_down_m) {
  return distance_m <= stop_m       ? Eigen::Vector4f(1.0f, 0.15f, 0.1f, 1.0f)
         : distance_m < slow_down_m ? Eigen::Vector4f(1.0f, 0.7f, 0.1f, 1.0f)
                                    : Eigen::Vector4f(0.3f, 0.9f, 0.4f, 0.8f);
}

std::vector<FrameTint> clearanceTints(const PairClearance* closest,
                                      const std::function<int(int)>& frameOfObject,
                                      double slow_down_m) {
  std::vector<FrameTint> tints;
  if (!closest || !(closest->distance_m < slow_down_m)) return tints;
  const Eigen::Vector4f color = clearanceColor(closest->distance_m, closest->stop_m, slow_down_m);
  for (const int object : {closest->object_a, closest->object_b})
    if (const int frame = object >= 0 ? frameOfObject(object) : -1; frame >= 0)
      tints.push_back({frame, color});
  return tints;
}

TriangleMesh makeUnitPrimitive(Primitive shape) {
  switch (shape) {
    case Primitive::Sphere:
      return makeSphere(1.0, 16, 24);
    case Primitive::Cylinder: {
      TriangleMesh mesh = makeCylinder(1.0, 1.0, 20);
      for (auto& v : mesh.vertices) v.z() += 0.5f;  // from z = 0 to z = 1
      return mesh;
    }
    case Primitive::Cone:
      return makeCone(24);
    case Primitive::Torus:
      return makeTorus(64, 10);
    case Primitive::Cube:
      return makeBox(1.0, 1.0, 1.0);
  }
  return {};
}

}  // namespace hg
