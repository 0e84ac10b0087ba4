#pragma once
/// Everything the viewport draws besides the robot and the scan, built on the CPU each frame as
/// plain data: coloured line pairs (grid, axes, zone wireframes, tracers) and instances of a few
/// primitive solids (spheres, rings, arrows, the seed cube). The renderer only uploads and draws.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "core/collision/collision_world.hpp"
#include "core/model/triangle_mesh.hpp"

namespace hg {

struct LineVertex {
  Eigen::Vector3f position;
  Eigen::Vector4f color;
};

enum class Primitive { Sphere, Cylinder, Cone, Torus, Cube };

/// A unit primitive drawn at `T_world` (which scales it). Sphere: radius 1; cylinder and cone:
/// radius 1 from z = 0 to z = 1; torus: ring radius 1 about z, tube radius kTorusTube; cube:
/// edge 1, centred.
struct Solid {
  Primitive shape = Primitive::Sphere;
  Eigen::Matrix4f T_world = Eigen::Matrix4f::Identity();
  Eigen::Vector4f color{1, 1, 1, 1};  ///< alpha < 1: drawn translucent after the opaque pass
};

inline constexpr float kTorusTube = 0.035f;

struct Overlay {
  std::vector<LineVertex> lines;         ///< pairs, depth tested
  std::vector<LineVertex> lines_on_top;  ///< pairs, drawn over everything
  std::vector<Solid> solids;

  void clear();
  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color,
            bool on_top = false);
  /// A shaft and a cone from `from` to `to`.
  void arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
             const Eigen::Vector4f& color);
  void sphere(const Eigen::Vector3d& center, double radius, const Eigen::Vector4f& color);
  /// A ring of `radius` about `axis` through `center`; the tube scales with the radius.
  void ring(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius,
            const Eigen::Vector4f& color);
  void box(const Eigen::Affine3d& T_world_box, const Eigen::Vector4f& color);
};

/// A square grid in the world xy plane (z = 0), with the x and y axes brighter.
void addGrid(Overlay& overlay, double half_size_m, double step_m);
/// An RGB axis triad (x red, y green, z blue) drawn as arrows.
void addAxes(Overlay& overlay, const Eigen::Isometry3d& T_world_frame, double length_m);
/// The edges of a box of `size` centred on `T_world_box`.
void addWireBox(Overlay& overlay, const Eigen::Affine3d& T_world_box, const Eigen::Vector3d& size,
                const Eigen::Vector4f& color);
/// A hull's edges, inflated by `factor` about `centroid` (both in the link frame).
void addHullWireframe(Overlay& overlay, const TriangleMesh& hull, const Eigen::Vector3d& centroid,
                      double factor, const Eigen::Affine3d& T_world_link,
                      const Eigen::Vector4f& color);

/// The closest pair of a clearance report (base frame, drawn through `T_world_base`) as a line
/// between its two points, over everything, with a dot at each end: green beyond `slow_down_m`,
/// amber inside it (the motion slows), red within the pair's stop distance. Nothing when there
/// is no pair or it is farther than `show_m`.
void addClearanceLine(Overlay& overlay, const PairClearance* closest,
                      const Eigen::Affine3d& T_world_base, double slow_down_m = 0.10,
                      double show_m = 0.15);

/// The colour of a clearance: green beyond `slow_down_m`, amber inside it, red within `stop_m`.
Eigen::Vector4f clearanceColor(double distance_m, double stop_m, double slow_down_m);

/// A link drawn in another colour (RenderInput::tints).
struct FrameTint {
  int frame = -1;  ///< kinematic frame
  Eigen::Vector4f color = Eigen::Vector4f::Ones();
};

/// The links of the closest pair while it slows or stops the motion (inside `slow_down_m`),
/// amber or red as addClearanceLine draws the pair: one link against the scene or a box, both of
/// a self pair. `frameOfObject` gives a collision object's kinematic frame (< 0: not a link).
std::vector<FrameTint> clearanceTints(const PairClearance* closest,
                                      const std::function<int(int)>& frameOfObject,
                                      double slow_down_m = 0.10);

/// Unit primitive meshes (see Solid), tessellated once.
TriangleMesh makeUnitPrimitive(Primitive shape);

}  // namespace hg
