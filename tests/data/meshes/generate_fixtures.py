#!/usr/bin/env python3
"""Write the mesh-loader test fixtures of this directory (see README.md for what each file is).

    python3 generate_fixtures.py

Deterministic (no randomness, no time stamps; garbage.stl comes from a fixed SHA-256 chain), so
rerunning it reproduces the committed files byte for byte. Plain Python 3, standard library only.
Every closed fixture is checked here: each edge is shared by exactly two triangles with opposite
directions, and the signed volume is positive (counter-clockwise seen from outside).
"""

import hashlib
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

# Unit cube corners (scaled per fixture) and its 12 outward (counter-clockwise) triangles.
CORNERS = [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
           (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]
QUADS = [(0, 3, 2, 1),  # -z
         (4, 5, 6, 7),  # +z
         (0, 1, 5, 4),  # -y
         (3, 7, 6, 2),  # +y
         (0, 4, 7, 3),  # -x
         (1, 2, 6, 5)]  # +x
TRIS = [t for a, b, c, d in QUADS for t in ((a, b, c), (a, c, d))]


def box(hx, hy, hz):
    return [(x * hx, y * hy, z * hz) for x, y, z in CORNERS]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normal(v, t):
    n = cross(sub(v[t[1]], v[t[0]]), sub(v[t[2]], v[t[0]]))
    length = sum(c * c for c in n) ** 0.5
    return tuple(c / length for c in n)


def check_closed(verts, tris):
    directed = {}
    for a, b, c in tris:
        for e in ((a, b), (b, c), (c, a)):
            assert e not in directed, "edge used twice in the same direction"
            directed[e] = True
    assert all((b, a) in directed for a, b in directed), "open edge"
    volume = sum(sum(p * q for p, q in zip(verts[a], cross(verts[b], verts[c]))) for a, b, c in tris)
    assert volume > 0, "inward-facing"


def num(x):
    return f"{x:g}"


def binary_stl(verts, tris, header, claimed=None, keep=None):
    head = header.encode("ascii")[:80].ljust(80, b" ")
    out = bytearray(head)
    out += struct.pack("<I", len(tris) if claimed is None else claimed)
    for t in tris[:keep]:
        out += struct.pack("<12fH", *normal(verts, t), *verts[t[0]], *verts[t[1]], *verts[t[2]], 0)
    return bytes(out)


def ascii_stl(verts, tris, name):
    lines = [f"solid {name}"]
    for t in tris:
        lines.append("  facet normal " + " ".join(num(c) for c in normal(verts, t)))
        lines.append("    outer loop")
        for i in t:
            lines.append("      vertex " + " ".join(num(c) for c in verts[i]))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def obj(verts, tris):
    lines = ["# HandGuide test fixture: 1 m cube centred at the origin, 8 vertices, 12 triangles",
             "o cube"]
    lines += ["v " + " ".join(num(c) for c in v) for v in verts]
    lines += ["f " + " ".join(str(i + 1) for i in t) for t in tris]
    return "\n".join(lines) + "\n"


def ply(verts, tris):
    lines = ["ply", "format ascii 1.0",
             "comment HandGuide test fixture: 1 m cube centred at the origin",
             f"element vertex {len(verts)}", "property float x", "property float y",
             "property float z", f"element face {len(tris)}",
             "property list uchar int vertex_indices", "end_header"]
    lines += [" ".join(num(c) for c in v) for v in verts]
    lines += ["3 " + " ".join(str(i) for i in t) for t in tris]
    return "\n".join(lines) + "\n"


def collada(verts, tris):
    positions = " ".join(num(c) for v in verts for c in v)
    indices = " ".join(str(i) for t in tris for i in t)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- HandGuide test fixture: a box 100 mm x 200 mm x 300 mm along its own x, y, z, centred at
     the origin, authored in millimetres (unit meter="0.001") with up_axis Y_UP. A loader that
     honours the unit and ignores the up axis yields a 0.1 x 0.2 x 0.3 m box along x, y, z. -->
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor>
      <authoring_tool>HandGuide generate_fixtures.py</authoring_tool>
    </contributor>
    <created>2024-01-01T00:00:00Z</created>
    <modified>2024-01-01T00:00:00Z</modified>
    <unit name="millimeter" meter="0.001"/>
    <up_axis>Y_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="box-mesh" name="box">
      <mesh>
        <source id="box-positions">
          <float_array id="box-positions-array" count="{3 * len(verts)}">{positions}</float_array>
          <technique_common>
            <accessor source="#box-positions-array" count="{len(verts)}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="box-vertices">
          <input semantic="POSITION" source="#box-positions"/>
        </vertices>
        <triangles count="{len(tris)}">
          <input semantic="VERTEX" source="#box-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="box" name="box" type="NODE">
        <instance_geometry url="#box-mesh"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#scene"/>
  </scene>
</COLLADA>
"""


def garbage(size):
    out = b""
    block = b"HandGuide garbage.stl"
    while len(out) < size:
        block = hashlib.sha256(block).digest()
        out += block
    out = out[:size]
    if out.startswith(b"solid"):
        out = b"x" + out[1:]
    (count,) = struct.unpack_from("<I", out, 80)
    assert 84 + 50 * count != size
    return out


def write(name, data):
    mode = "w" if isinstance(data, str) else "wb"
    kwargs = {"newline": "\n"} if mode == "w" else {}
    with open(os.path.join(HERE, name), mode, **kwargs) as f:
        f.write(data)


def main():
    cube = box(0.5, 0.5, 0.5)
    check_closed(cube, TRIS)
    write("cube_ascii.stl", ascii_stl(cube, TRIS, "cube"))
    write("cube_binary.stl", binary_stl(cube, TRIS, "HandGuide test fixture: 1 m cube centred at the origin, binary STL"))
    write("cube_binary_solid_header.stl",
          binary_stl(cube, TRIS, "solid cube (binary STL whose header starts with 'solid')"))
    write("cube.obj", obj(cube, TRIS))
    write("cube.ply", ply(cube, TRIS))
    write("cube_mm_yup.dae", collada(box(50.0, 100.0, 150.0), TRIS))
    write("cube_mm.stl", binary_stl(box(500.0, 500.0, 500.0), TRIS,
                                    "HandGuide test fixture: 1000 mm cube (authored in millimetres)"))
    write("empty.stl", binary_stl(cube, [], "HandGuide test fixture: binary STL with zero triangles"))
    write("garbage.stl", garbage(1000))
    write("truncated.stl",
          binary_stl(cube, TRIS, "HandGuide test fixture: header claims 12 triangles, file holds 5",
                     claimed=12, keep=5) + b"\0" * 20)


if __name__ == "__main__":
    main()
