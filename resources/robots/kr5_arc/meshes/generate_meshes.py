#!/usr/bin/env python3
"""Generate the visual and collision meshes of the bundled KUKA KR 5 arc.

    python3 generate_meshes.py            # (re)write the STL files and check them
    python3 generate_meshes.py --check    # write nothing; fail unless the files on disk are
                                          # exactly what this script generates, and check them

Output, next to this script (binary STL, metres, each in its LINK's own frame):
    kr5_arc/visual/{base_link,link_1,...,link_6}.stl     detailed, for display
    kr5_arc/collision/{base_link,link_1,...,link_6}.stl  coarse, inflated, for collision checks

How the geometry is made
  * Every body is a union of closed primitives ("shells"): surfaces of revolution (cylinders,
    frustums, capsules, discs, all with caps), rounded boxes, and extruded hulls of circles
    (slabs with rounded edges, e.g. the upper arm). Shells may interpenetrate; each one is
    watertight, every edge is shared by exactly two triangles, the winding is counter-clockwise
    seen from outside (normals point out), and its signed volume is positive.
  * The parts are modelled in the robot BASE frame with the arm at the zero configuration
    (all joints 0: upper arm horizontal along +x, forearm along +x above it, flange facing +x).
    The anchor points (A2, A3, A4, wrist centre, flange) come from forward kinematics of
    ../urdf/kr5_arc.urdf, which this script parses. Each link's vertices are then mapped into
    that link's frame with the inverse of the link's zero-configuration pose. (The link frames
    of this description are unusual, e.g. link_1 is flipped by rpy = pi 0 0, so authoring in the
    base frame and transforming is much less error-prone than authoring in link frames.)
  * Collision meshes use the same parts with far fewer segments, polygons circumscribed about
    their circles, and every part inflated by COLLISION_MARGIN (the foot plate only upwards, so
    nothing reaches below the mounting plane z = 0). Each part is convex or nearly so, and the
    script checks that every visual vertex lies inside the collision mesh of its link.
  * Proportions follow the KR 5 arc silhouette: cast base (about 0.36 m footprint, 0.24 m high),
    carousel with the A1 motor at the back and the A2 motor on its -y side, a slender
    upper arm on the carousel's +y side, elbow housing with the A3 motor opposite the
    upper arm and the A4-A6 motor pack behind the elbow, forearm tube, wrist fork, wrist and a
    63 mm mounting flange.

The output is deterministic (no randomness, no time stamps): running the script twice gives
byte-identical files. Plain Python 3, standard library only.
"""

import math
import os
import struct
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
URDF = os.path.join(HERE, "..", "urdf", "kr5_arc.urdf")
SRDF = os.path.join(HERE, "..", "urdf", "kr5_arc.srdf")
OUT = os.path.join(HERE, "kr5_arc")
LINKS = ["base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"]
COLLISION_MARGIN = 0.006  # metres added around every collision part

# ---------------------------------------------------------------------------------------------
# Small linear algebra (3-vectors as tuples, 3x3 matrices as row tuples, poses as (R, t))


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def matmul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def matvec(A, v):
    return (dot(A[0], v), dot(A[1], v), dot(A[2], v))


def transpose(A):
    return tuple(tuple(A[j][i] for j in range(3)) for i in range(3))


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return ((1, 0, 0), (0, c, -s), (0, s, c))


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, 0, s), (0, 1, 0), (-s, 0, c))


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, -s, 0), (s, c, 0), (0, 0, 1))


def rpy_matrix(r, p, y):
    """URDF rpy: fixed-axis roll, pitch, yaw, R = Rz(yaw) * Ry(pitch) * Rx(roll)."""
    return matmul(rot_z(y), matmul(rot_y(p), rot_x(r)))


def axis_angle(axis, a):
    x, y, z = unit(axis)
    c, s, C = math.cos(a), math.sin(a), 1 - math.cos(a)
    return ((c + x * x * C, x * y * C - z * s, x * z * C + y * s),
            (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
            (z * x * C - y * s, z * y * C + x * s, c + z * z * C))


def compose(P, Q):
    """Pose product P * Q."""
    return (matmul(P[0], Q[0]), add(matvec(P[0], Q[1]), P[1]))


IDENTITY = (((1, 0, 0), (0, 1, 0), (0, 0, 1)), (0.0, 0.0, 0.0))

# ---------------------------------------------------------------------------------------------
def read_named_pose(path, name):
    """A <group_state name="..."> of an SRDF as {joint name: value}."""
    for state in ET.parse(path).getroot().iter("group_state"):
        if state.get("name") == name:
            return {j.get("name"): float(j.get("value")) for j in state.iter("joint")}
    sys.exit(f"{path}: no group_state named '{name}'")


# Forward kinematics from the URDF


def read_chain(path):
    root = ET.parse(path).getroot()
    joints = []
    for j in root.findall("joint"):
        o = j.find("origin")
        xyz = tuple(float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split())
        rpy = tuple(float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split())
        ax = j.find("axis")
        axis = tuple(float(v) for v in ax.get("xyz").split()) if ax is not None else (1.0, 0.0, 0.0)
        joints.append(dict(name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
                           child=j.find("child").get("link"), xyz=xyz, rpy=rpy, axis=axis))
    return joints


def forward_kinematics(joints, q=None):
    """Pose of every link in the root link's frame; q maps movable joint name -> angle."""
    q = q or {}
    children = {j["child"] for j in joints}
    roots = {j["parent"] for j in joints} - children
    assert len(roots) == 1, roots
    poses = {roots.pop(): IDENTITY}
    pending = list(joints)
    while pending:
        for j in list(pending):
            if j["parent"] in poses:
                T = compose(poses[j["parent"]], (rpy_matrix(*j["rpy"]), j["xyz"]))
                if j["type"] in ("revolute", "continuous"):
                    T = compose(T, (axis_angle(j["axis"], q.get(j["name"], 0.0)), (0.0, 0.0, 0.0)))
                poses[j["child"]] = T
                pending.remove(j)
    return poses


# ---------------------------------------------------------------------------------------------
# Shells: closed triangle meshes (vertex list + index triangles)


class Shell:
    def __init__(self, verts, tris):
        self.verts = verts
        self.tris = tris

    def mapped(self, f):
        return Shell([f(v) for v in self.verts], list(self.tris))


def place(shell, origin, X, Y):
    """Map local (x, y, z) to origin + x X + y Y + z (X x Y). X, Y orthonormal (right-handed)."""
    X, Y = unit(X), unit(Y)
    assert abs(dot(X, Y)) < 1e-12
    Z = cross(X, Y)
    return shell.mapped(lambda v: (origin[0] + v[0] * X[0] + v[1] * Y[0] + v[2] * Z[0],
                                   origin[1] + v[0] * X[1] + v[1] * Y[1] + v[2] * Z[1],
                                   origin[2] + v[0] * X[2] + v[1] * Y[2] + v[2] * Z[2]))


def revolve(profile, n):
    """Surface of revolution about local z. profile: [(z, r)] from pole (r = 0) to pole (r = 0),
    z non-decreasing; n segments around. Winding is outward for this profile direction."""
    assert profile[0][1] == 0 and profile[-1][1] == 0 and len(profile) >= 3
    rings = profile[1:-1]
    verts = [(0.0, 0.0, profile[0][0])]
    for z, r in rings:
        assert r > 0
        for k in range(n):
            a = 2 * math.pi * k / n
            verts.append((r * math.cos(a), r * math.sin(a), z))
    top = len(verts)
    verts.append((0.0, 0.0, profile[-1][0]))

    def ring(i, k):
        return 1 + i * n + k % n

    tris = [(0, ring(0, k + 1), ring(0, k)) for k in range(n)]
    for i in range(len(rings) - 1):
        for k in range(n):
            a, b, c, d = ring(i, k), ring(i, k + 1), ring(i + 1, k + 1), ring(i + 1, k)
            tris += [(a, b, c), (a, c, d)]
    last = len(rings) - 1
    tris += [(ring(last, k), ring(last, k + 1), top) for k in range(n)]
    return Shell(verts, tris)


def rounded_box(hx, hy, hz, r, k):
    """Box centred at the origin, half extents h, edges and corners rounded with radius r
    (k segments per quarter circle). Cube-sphere construction: grid on a cube, mapped onto
    inner box + r * normalised direction."""
    assert 0 < r < min(hx, hy, hz)

    def axis_samples(h):
        inner = h - r
        s = [(-inner, -(1 - i / k)) for i in range(k + 1)]
        s += [(inner, i / k) for i in range(k + 1)]
        return s

    X, Y, Z = axis_samples(hx), axis_samples(hy), axis_samples(hz)
    nx, ny, nz = len(X), len(Y), len(Z)
    index = {}
    verts = []

    def vid(i, j, l):
        key = (i, j, l)
        if key not in index:
            d = unit((X[i][1], Y[j][1], Z[l][1]))
            index[key] = len(verts)
            verts.append((X[i][0] + r * d[0], Y[j][0] + r * d[1], Z[l][0] + r * d[2]))
        return index[key]

    tris = []

    def quad(a, b, c, d):
        tris.extend([(a, b, c), (a, c, d)])

    for i in range(nx - 1):
        for j in range(ny - 1):
            quad(vid(i, j, nz - 1), vid(i + 1, j, nz - 1), vid(i + 1, j + 1, nz - 1), vid(i, j + 1, nz - 1))
            quad(vid(i, j, 0), vid(i, j + 1, 0), vid(i + 1, j + 1, 0), vid(i + 1, j, 0))
    for j in range(ny - 1):
        for l in range(nz - 1):
            quad(vid(nx - 1, j, l), vid(nx - 1, j + 1, l), vid(nx - 1, j + 1, l + 1), vid(nx - 1, j, l + 1))
            quad(vid(0, j, l), vid(0, j, l + 1), vid(0, j + 1, l + 1), vid(0, j + 1, l))
    for l in range(nz - 1):
        for i in range(nx - 1):
            quad(vid(i, ny - 1, l), vid(i, ny - 1, l + 1), vid(i + 1, ny - 1, l + 1), vid(i + 1, ny - 1, l))
            quad(vid(i, 0, l), vid(i + 1, 0, l), vid(i + 1, 0, l + 1), vid(i, 0, l + 1))
    return Shell(verts, tris)


def hull_slab(circles, w0, w1, e, n, ne):
    """Extrusion along local z (from w0 to w1) of the convex hull of circles [(u, v, r)] in the
    local x-y plane, with the edges of both end faces rounded by radius e (ne segments).
    The outline is sampled at n equally spaced outward normals, so every layer has the same
    vertex count and the mesh is closed."""

    def outline(d):
        pts = []
        for k in range(n):
            a = 2 * math.pi * k / n
            nu, nv = math.cos(a), math.sin(a)
            best = max(circles, key=lambda c: c[0] * nu + c[1] * nv + c[2])
            rr = best[2] - d
            assert rr > 0
            pts.append((best[0] + rr * nu, best[1] + rr * nv))
        return pts

    layers = []
    if e > 0:
        for i in range(ne + 1):
            t = 0.5 * math.pi * i / ne
            layers.append((w0 + e * (1 - math.cos(t)), e * (1 - math.sin(t))))
        for i in range(ne + 1):
            t = 0.5 * math.pi * i / ne
            layers.append((w1 - e + e * math.sin(t), e * (1 - math.cos(t))))
    else:
        layers = [(w0, 0.0), (w1, 0.0)]
    verts = []
    for w, d in layers:
        verts += [(u, v, w) for u, v in outline(d)]
    c0 = outline(layers[0][1])
    c1 = outline(layers[-1][1])
    b = len(verts)
    verts.append((sum(p[0] for p in c0) / n, sum(p[1] for p in c0) / n, layers[0][0]))
    t = len(verts)
    verts.append((sum(p[0] for p in c1) / n, sum(p[1] for p in c1) / n, layers[-1][0]))

    def at(i, k):
        return i * n + k % n

    tris = [(b, at(0, k + 1), at(0, k)) for k in range(n)]
    for i in range(len(layers) - 1):
        for k in range(n):
            a1, b1, c1_, d1 = at(i, k), at(i, k + 1), at(i + 1, k + 1), at(i + 1, k)
            tris += [(a1, b1, c1_), (a1, c1_, d1)]
    last = len(layers) - 1
    tris += [(at(last, k), at(last, k + 1), t) for k in range(n)]
    return Shell(verts, tris)


# ---------------------------------------------------------------------------------------------
# Parts in the base frame, with a quality setting (visual or collision)


class Quality:
    def __init__(self, name, n, n_slab, nf, k, margin):
        self.name = name
        self.n = n            # segments of a full circle
        self.n_slab = n_slab  # outline samples of a hull-of-circles slab
        self.nf = nf          # segments of a fillet (quarter circle)
        self.k = k            # segments of a rounded-box corner (quarter circle)
        self.margin = margin  # inflation in metres

    def segments(self, n=None):
        """Circle segments for a part that asks for n (small parts ask for fewer)."""
        return min(n or self.n, self.n)

    def fillet_segments(self, f, asked=None):
        """Segments of a quarter-circle fillet of radius f. An inflated (collision) part can
        use a single chamfer when the fillet is small against the margin."""
        nf = min(asked or self.nf, self.nf)
        if self.margin > 0 and f <= 2 * self.margin:
            return 1
        return nf

    def radius(self, r, n):
        """Radius of the n-gon to use for a circle of radius r (circumscribed when inflated)."""
        if self.margin > 0:
            return (r + self.margin) / math.cos(math.pi / n)
        return r


VISUAL = Quality("visual", n=48, n_slab=64, nf=4, k=4, margin=0.0)
# Two segments per quarter circle keep every chord outside the visual fillet once inflated, so
# each collision part contains its visual part (checked below).
COLLISION = Quality("collision", n=16, n_slab=20, nf=2, k=2, margin=COLLISION_MARGIN)


def perpendicular(a):
    a = unit(a)
    h = (1.0, 0.0, 0.0) if abs(a[0]) < 0.9 else (0.0, 1.0, 0.0)
    return unit(cross(a, h))


def body_of_revolution(q, p0, p1, radii, fillet0=0.0, fillet1=0.0, n=None):
    """Solid from p0 to p1: radius profile radii = [(t in [0,1], r)], end edges rounded with the
    given fillet radii. Caps are flat discs. Inflated by q.margin in every direction."""
    axis = sub(p1, p0)
    L = norm(axis)
    m = q.margin
    n = q.segments(n)
    prof = [(t * L, q.radius(r, n)) for t, r in radii]
    z0, z1 = -m, L + m
    prof[0] = (z0, prof[0][1])
    prof[-1] = (z1, prof[-1][1])
    pts = [(z0, 0.0)]
    if fillet0 > 0:
        r0 = prof[0][1]
        f = min(fillet0, 0.9 * r0)
        nf = q.fillet_segments(f)
        for i in range(nf + 1):
            a = 0.5 * math.pi * i / nf
            pts.append((z0 + f * (1 - math.cos(a)), r0 - f + f * math.sin(a)))
        mid = [p for p in prof[1:-1] if p[0] > z0 + f]
    else:
        pts.append(prof[0])
        mid = list(prof[1:-1])
    end = []
    if fillet1 > 0:
        r1 = prof[-1][1]
        f = min(fillet1, 0.9 * r1)
        nf = q.fillet_segments(f)
        for i in range(nf + 1):
            a = 0.5 * math.pi * i / nf
            end.append((z1 - f + f * math.sin(a), r1 - f * (1 - math.cos(a))))
        mid = [p for p in mid if p[0] < z1 - f]
    else:
        end.append(prof[-1])
    pts += mid + end + [(z1, 0.0)]
    X = perpendicular(axis)
    Y = cross(unit(axis), X)
    return place(revolve(pts, n), p0, X, Y)


def cylinder(q, p0, p1, r, fillet0=0.0, fillet1=0.0, r1=None, n=None):
    return body_of_revolution(q, p0, p1, [(0.0, r), (1.0, r if r1 is None else r1)], fillet0, fillet1, n)


def box(q, center, half, r, X=(1.0, 0.0, 0.0), Y=(0.0, 1.0, 0.0), k=None):
    m = q.margin
    shell = rounded_box(half[0] + m, half[1] + m, half[2] + m, r + m,
                        min(k or q.k, q.k) if q.margin == 0 else q.fillet_segments(r, q.k))
    return place(shell, center, X, Y)


def slab_y(q, circles_xz, y0, y1, e, ne=None):
    """Hull of circles [(x, z, r)] in the x-z plane, extruded from y0 to y1 (y0 < y1)."""
    m = q.margin
    circles = [(x, z, q.radius(r, q.n_slab)) for x, z, r in circles_xz]
    # local (u, v, w) = (x, z, -y): X = +x, Y = +z, Z = X x Y = -y
    shell = hull_slab(circles, -(y1 + m), -(y0 - m), e, q.n_slab, q.fillet_segments(e, ne))
    return place(shell, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0))


# ---------------------------------------------------------------------------------------------
# The robot, link by link (base frame, zero configuration)


def anchors(joints):
    P = forward_kinematics(joints)
    a = dict(A2=P["link_2"][1], A3=P["link_3"][1], A4=P["link_4"][1], WC=P["link_5"][1],
             FL=P["flange"][1])
    # The parts below are laid out for the zero configuration of this URDF: upper arm along +x
    # from A2, forearm offset upwards (+z) and along +x, flange facing +x, A2/A3/A5 axes along y.
    expect = dict(A2=(0.18, 0, 0.4), A3=(0.78, 0, 0.4), A4=(0.78, 0, 0.52), WC=(1.4, 0, 0.52),
                  FL=(1.515, 0, 0.52))
    for k, v in expect.items():
        assert norm(sub(a[k], v)) < 1e-9, (k, a[k], v)
    for link, ax in (("link_2", (0, 1, 0)), ("link_3", (0, 1, 0)), ("link_5", (0, 1, 0)),
                     ("link_1", (0, 0, -1)), ("link_4", (-1, 0, 0)), ("link_6", (-1, 0, 0))):
        z = tuple(P[link][0][i][2] for i in range(3))
        assert norm(sub(z, ax)) < 1e-9, (link, z)
    return a


def part_base_link(q, A):
    s = []
    # foot plate, 0.36 m square, 35 mm thick; the collision part is inflated sideways and
    # upwards only, so that nothing reaches below the mounting plane z = 0
    m = q.margin
    h = 0.5 * (0.035 + m)
    s.append(place(rounded_box(0.18 + m, 0.18 + m, h, 0.008, q.fillet_segments(0.008, q.k)),
                   (0.0, 0.0, h),
                   (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
    body = [(0.0, 0.165), (0.15, 0.16), (0.75, 0.14), (1.0, 0.128)]
    s.append(body_of_revolution(q, (0, 0, 0.03), (0, 0, 0.236), body, 0.0, 0.02))
    s.append(box(q, (-0.145, 0.0, 0.10), (0.05, 0.075, 0.065), 0.012))  # connector housing
    for x in (-0.15, 0.15):
        for y in (-0.15, 0.15):
            s.append(cylinder(q, (x, y, 0.03), (x, y, 0.046), 0.016, 0.0, 0.003, n=16))
    s.append(cylinder(q, (-0.195, 0.03, 0.12), (-0.215, 0.03, 0.12), 0.022, 0.0, 0.004, n=24))
    s.append(cylinder(q, (-0.195, -0.035, 0.12), (-0.215, -0.035, 0.12), 0.018, 0.0, 0.004, n=24))
    return s


def part_link_1(q, A):
    x2, z2 = A["A2"][0], A["A2"][2]
    s = []
    s.append(cylinder(q, (0, 0, 0.238), (0, 0, 0.275), 0.14, 0.006, 0.01))  # turntable
    # carousel casting: from the turntable up into the A2 bearing housing, y in [-0.085, 0.078]
    s.append(slab_y(q, [(x2, z2, 0.105), (-0.085, 0.30, 0.045), (x2 - 0.02, 0.30, 0.05)],
                    -0.085, 0.078, 0.02))
    s.append(cylinder(q, (-0.125, 0, 0.27), (-0.125, 0, 0.47), 0.048, 0.0, 0.012))  # A1 motor
    s.append(cylinder(q, (x2, -0.08, z2), (x2, -0.11, z2), 0.088, 0.0, 0.006))  # A2 gear flange
    s.append(cylinder(q, (x2, -0.11, z2), (x2, -0.225, z2), 0.056, 0.0, 0.014))  # A2 motor
    s.append(box(q, (-0.125, 0.0, 0.482), (0.03, 0.025, 0.015), 0.005))  # A1 motor plug
    s.append(box(q, (x2, -0.17, z2 + 0.068), (0.025, 0.022, 0.014), 0.005))  # A2 motor plug
    s.append(cylinder(q, (x2, 0.078, z2), (x2, 0.083, z2), 0.075, 0.0, 0.0))  # A2 bearing seal
    return s


def part_link_2(q, A):
    x2, z2 = A["A2"][0], A["A2"][2]
    x3, z3 = A["A3"][0], A["A3"][2]
    s = []
    s.append(slab_y(q, [(x2, z2, 0.085), (x3, z3, 0.058)], 0.092, 0.152, 0.015))  # arm
    s.append(cylinder(q, (x2, 0.084, z2), (x2, 0.17, z2), 0.102, 0.006, 0.016))  # A2 hub
    s.append(cylinder(q, (x3, 0.086, z3), (x3, 0.162, z3), 0.072, 0.006, 0.012))  # A3 hub
    s.append(cylinder(q, (x2, 0.165, z2), (x2, 0.178, z2), 0.058, 0.0, 0.004))  # hub covers
    s.append(cylinder(q, (x3, 0.158, z3), (x3, 0.169, z3), 0.042, 0.0, 0.003))
    # stiffening rib along the arm's outer face
    s.append(slab_y(q, [(x2 + 0.09, z2, 0.02), (x3 - 0.07, z3, 0.015)], 0.15, 0.158, 0.003, 2))
    return s


def part_link_3(q, A):
    x3, z3 = A["A3"][0], A["A3"][2]
    z4 = A["A4"][2]
    s = []
    # elbow housing: around A3 and up to the forearm axis, y in [-0.078, 0.08]
    s.append(slab_y(q, [(x3, z3, 0.078), (x3 - 0.12, z4, 0.07), (x3 + 0.11, z4, 0.07)],
                    -0.078, 0.08, 0.02))
    s.append(box(q, (x3 - 0.165, 0.0, z4 + 0.005), (0.075, 0.072, 0.068), 0.022))  # motor pack
    s.append(cylinder(q, (x3, -0.078, z3), (x3, -0.165, z3), 0.05, 0.0, 0.012))  # A3 motor
    # forearm housing in front of the elbow, up to the A4 rotation at x = 1.0
    s.append(cylinder(q, (x3 + 0.1, 0, z4), (1.0, 0, z4), 0.066, 0.0, 0.006, r1=0.062))
    for y, z in ((0.035, z4 + 0.03), (-0.035, z4 + 0.03), (0.0, z4 - 0.03)):  # A4-A6 motors
        s.append(cylinder(q, (x3 - 0.235, y, z), (x3 - 0.275, y, z), 0.026, 0.0, 0.006, n=32))
    s.append(box(q, (x3 - 0.15, 0.0, z4 + 0.078), (0.045, 0.03, 0.012), 0.005))  # plug
    s.append(cylinder(q, (x3, -0.165, z3), (x3, -0.18, z3), 0.03, 0.0, 0.004, n=32))
    return s


def part_link_4(q, A):
    z4 = A["A4"][2]
    xw = A["WC"][0]
    s = []
    tube = [(0.0, 0.058), (0.2, 0.056), (0.85, 0.048), (1.0, 0.046)]
    s.append(body_of_revolution(q, (1.002, 0, z4), (xw - 0.095, 0, z4), tube, 0.004, 0.02))
    for y0, y1 in ((0.043, 0.066), (-0.066, -0.043)):  # wrist fork
        s.append(slab_y(q, [(xw - 0.13, z4, 0.046), (xw, z4, 0.046)], y0, y1, 0.008))
    s.append(cylinder(q, (xw, 0.066, z4), (xw, 0.071, z4), 0.034, 0.0, 0.002))  # A5 caps
    s.append(cylinder(q, (xw, -0.066, z4), (xw, -0.071, z4), 0.034, 0.0, 0.002))
    s.append(cylinder(q, (1.0, 0, z4), (1.004, 0, z4), 0.06, 0.0, 0.0))  # A4 seal ring
    return s


def part_link_5(q, A):
    xw, zw = A["WC"][0], A["WC"][2]
    xf = A["FL"][0]
    s = []
    s.append(cylinder(q, (xw, -0.041, zw), (xw, 0.041, zw), 0.043, 0.008, 0.008))  # A5 hub
    s.append(cylinder(q, (xw, 0, zw), (xf - 0.018, 0, zw), 0.039, 0.0, 0.005, r1=0.036))  # A6
    return s


def part_link_6(q, A):
    zw = A["WC"][2]
    xf = A["FL"][0]
    s = [cylinder(q, (xf - 0.015, 0, zw), (xf, 0, zw), 0.0315, 0.0, 0.0015)]  # 63 mm flange
    s.append(cylinder(q, (xf - 0.0178, 0, zw), (xf - 0.015, 0, zw), 0.029, 0.0, 0.0))  # neck
    return s


PARTS = dict(base_link=part_base_link, link_1=part_link_1, link_2=part_link_2,
             link_3=part_link_3, link_4=part_link_4, link_5=part_link_5, link_6=part_link_6)

# ---------------------------------------------------------------------------------------------
# Checks


def signed_volume(verts, tris):
    v = 0.0
    for a, b, c in tris:
        v += dot(verts[a], cross(verts[b], verts[c]))
    return v / 6.0


def check_shell(shell, what):
    verts, tris = shell.verts, shell.tris
    directed = {}
    used = set()
    for t in tris:
        a, b, c = t
        assert len({a, b, c}) == 3, f"{what}: repeated vertex in triangle {t}"
        area = 0.5 * norm(cross(sub(verts[b], verts[a]), sub(verts[c], verts[a])))
        assert area > 1e-10, f"{what}: degenerate triangle {t} (area {area})"
        for e in ((a, b), (b, c), (c, a)):
            directed[e] = directed.get(e, 0) + 1
        used.update(t)
    for (a, b), k in directed.items():
        assert k == 1, f"{what}: edge {a}-{b} used {k} times in the same direction"
        assert directed.get((b, a)) == 1, f"{what}: edge {a}-{b} has no opposite edge (open)"
    assert len(used) == len(verts), f"{what}: unused vertices"
    edges = len(directed) // 2
    assert len(verts) - edges + len(tris) == 2, f"{what}: not a sphere-like closed surface"
    vol = signed_volume(verts, tris)
    assert vol > 0, f"{what}: signed volume {vol} <= 0 (inward-facing)"
    return vol


def read_stl(path):
    data = open(path, "rb").read()
    (count,) = struct.unpack_from("<I", data, 80)
    assert len(data) == 84 + 50 * count, f"{path}: size does not match {count} triangles"
    tris = []
    for i in range(count):
        vals = struct.unpack_from("<12f", data, 84 + 50 * i)
        tris.append((vals[3:6], vals[6:9], vals[9:12]))
    return tris


def check_stl(path):
    """Re-read a written file and weld vertices by exact coordinates (as a loader does): across
    the whole file every directed edge must occur exactly once and its opposite exactly once,
    so shells touch nowhere along an edge, and the enclosed volume must be positive."""
    tris = read_stl(path)
    ids = {}
    directed = {}
    vol = 0.0
    lo = [float("inf")] * 3
    hi = [float("-inf")] * 3
    for t in tris:
        k = [ids.setdefault(p, len(ids)) for p in t]
        assert len(set(k)) == 3, f"{path}: triangle with coincident vertices"
        for a, b in ((k[0], k[1]), (k[1], k[2]), (k[2], k[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
        vol += dot(t[0], cross(t[1], t[2])) / 6.0
        for p in t:
            for i in range(3):
                lo[i] = min(lo[i], p[i])
                hi[i] = max(hi[i], p[i])
    for (a, b), n in directed.items():
        assert n == 1 and directed.get((b, a), 0) == 1, f"{path}: open, shared or misoriented edge"
    assert vol > 0
    return len(tris), vol, lo, hi


# ---------------------------------------------------------------------------------------------
# Output


def to_link_frame(shells, pose):
    R, t = pose
    Rt = transpose(R)
    return [s.mapped(lambda v: matvec(Rt, sub(v, t))) for s in shells]


def stl_bytes(shells, header):
    f32 = struct.Struct("<f")

    def r32(x):
        return f32.unpack(f32.pack(x))[0]

    out = bytearray(header.encode("ascii")[:80].ljust(80, b" "))
    assert not out.startswith(b"solid")  # would look like ASCII STL to some readers
    count = sum(len(s.tris) for s in shells)
    out += struct.pack("<I", count)
    for s in shells:
        v32 = [tuple(r32(c) for c in v) for v in s.verts]
        for a, b, c in s.tris:
            nrm = cross(sub(v32[b], v32[a]), sub(v32[c], v32[a]))
            nrm = unit(nrm) if norm(nrm) > 0 else (0.0, 0.0, 0.0)
            out += struct.pack("<12fH", *nrm, *v32[a], *v32[b], *v32[c], 0)
    return bytes(out)


def fmt(v):
    return "(" + ", ".join(f"{x:+.4f}" for x in v) + ")"


def face_planes(shell):
    planes = []
    for a, b, c in shell.tris:
        va, vb, vc = shell.verts[a], shell.verts[b], shell.verts[c]
        nrm = unit(cross(sub(vb, va), sub(vc, va)))
        planes.append((nrm, dot(nrm, va)))
    return planes


def check_containment(visual, collision, what, tol=1e-6):
    """Every visual vertex must lie behind all face planes of some collision shell. (For a
    convex shell that is exactly "inside"; for any shell it is a sufficient condition.)"""
    hulls = [face_planes(s) for s in collision]
    boxes = [(tuple(min(v[i] for v in s.verts) for i in range(3)),
              tuple(max(v[i] for v in s.verts) for i in range(3))) for s in collision]
    last = 0
    for shell in visual:
        for p in shell.verts:
            for i in [last] + [i for i in range(len(hulls)) if i != last]:
                lo, hi = boxes[i]
                if all(lo[k] - tol <= p[k] <= hi[k] + tol for k in range(3)) and \
                        all(dot(nrm, p) - off <= tol for nrm, off in hulls[i]):
                    last = i
                    break
            else:
                raise AssertionError(f"{what}: visual vertex {fmt(p)} is outside the collision mesh")


def build(link, q, A, pose):
    """Shells of a link in the base frame (zero configuration), checked, and the STL bytes."""
    shells = PARTS[link](q, A)
    for i, s in enumerate(shells):
        check_shell(s, f"{q.name}/{link} shell {i}")
    local = to_link_frame(shells, pose)
    for i, s in enumerate(local):
        check_shell(s, f"{q.name}/{link} shell {i} (link frame)")
    data = stl_bytes(local, f"HandGuide KUKA KR 5 arc {link} {q.name} mesh, metres, {link} frame")
    return shells, data


def main(argv):
    check_only = "--check" in argv
    joints = read_chain(URDF)
    P0 = forward_kinematics(joints)
    print("zero-configuration link origins in the base frame (m):")
    for link in LINKS + ["flange", "tool0", "base"]:
        R, t = P0[link]
        z = tuple(R[i][2] for i in range(3))
        print(f"  {link:10s} origin {fmt(t)}  z axis {fmt(z)}")
    home = read_named_pose(SRDF, "home")
    Ph = forward_kinematics(joints, home)
    home_deg = ",".join(f"{math.degrees(home[j]):g}" for j in sorted(home))
    print(f"tool0 at zero: {fmt(P0['tool0'][1])}; "
          f"at home (A1..A6 = {home_deg} deg, from the SRDF): {fmt(Ph['tool0'][1])}")
    A = anchors(joints)

    stale = []
    for link in LINKS:
        vis, vis_data = build(link, VISUAL, A, P0[link])
        col, col_data = build(link, COLLISION, A, P0[link])
        check_containment(vis, col, link)
        for q, data in ((VISUAL, vis_data), (COLLISION, col_data)):
            path = os.path.join(OUT, q.name, link + ".stl")
            if check_only:
                if not os.path.exists(path) or open(path, "rb").read() != data:
                    stale.append(path)
            else:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "wb") as f:
                    f.write(data)
    total = {}
    for q in (VISUAL, COLLISION):
        print(f"{q.name} meshes (re-read from disk; bounding boxes in the base frame at zero):")
        total[q.name] = 0
        for link in LINKS:
            path = os.path.join(OUT, q.name, link + ".stl")
            if not os.path.exists(path):
                continue
            n, vol, lo, hi = check_stl(path)
            total[q.name] += n
            R, t = P0[link]
            pts = [add(matvec(R, p), t) for tri in read_stl(path) for p in tri]
            blo = [min(p[i] for p in pts) for i in range(3)]
            bhi = [max(p[i] for p in pts) for i in range(3)]
            print(f"  {link:9s} {n:6d} triangles  bbox {fmt(blo)} .. {fmt(bhi)}")
        print(f"  total {total[q.name]} triangles")
    assert total["visual"] < 40000
    if stale:
        print("out of date (rerun without --check):\n  " + "\n  ".join(stale))
        return 1
    print("all shells closed, consistently wound, positive volume; collision contains visual")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
