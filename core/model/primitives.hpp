#pragma once
/// Tessellation of URDF primitives into closed, outward-facing triangle meshes.

#include "core/model/triangle_mesh.hpp"

namespace hg {

/// A box with the given full edge lengths, centred at the origin.
TriangleMesh makeBox(double size_x, double size_y, double size_z);
/// A cylinder along z, centred at the origin, with `segments` sides.
TriangleMesh makeCylinder(double radius, double length, int segments = 32);
/// A UV sphere centred at the origin.
TriangleMesh makeSphere(double radius, int rings = 16, int segments = 32);

}  // namespace hg
