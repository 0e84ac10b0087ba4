#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/) from the project's
test data plus known-bad cases: truncated files, huge counts in headers, NaN and inf, deep
nesting and xacro recursion. Deterministic; run it from anywhere after changing the test data.
Files found by fuzzing (crash regressions) are added by hand and never removed by this script.
Targets with a selector byte (trajectory, mesh, scan) get it as the first byte of each seed."""
import pathlib
import struct

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests/fuzz/corpus"
DATA = ROOT / "tests/data"
KR5 = ROOT / "resources/robots/kr5_arc/urdf"


def put(target, name, content, selector=None):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    if isinstance(content, str):
        content = content.encode()
    if selector is not None:
        content = bytes([selector]) + content
    (folder / name).write_bytes(content)


def lzf_literals(raw):
    """LZF stream of literal runs only (valid input for any LZF decoder)."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def trajectory():
    pick = (DATA / "trajectory/pick_and_place.json").read_text()
    put("trajectory", "pick_and_place", pick, 0)
    put("trajectory", "corrupted", (DATA / "trajectory/corrupted.json").read_bytes(), 0)
    put("trajectory", "truncated", (DATA / "trajectory/truncated.json").read_bytes(), 0)
    put("trajectory", "newer_schema", pick.replace('"schema_version": 1', '"schema_version": 7'), 0)
    put("trajectory", "nan_literal", pick.replace("[0.3,-1.4,", "[NaN,-1.4,", 1), 0)
    put("trajectory", "huge_number", pick.replace("[0.3,-1.4,", "[1e999,-1.4,", 1), 0)
    put("trajectory", "deep_nesting", "[" * 5000 + "]" * 5000, 0)
    put("trajectory", "deep_object", '{"a":' * 3000 + "1" + "}" * 3000, 0)
    journal = (DATA / "trajectory/crashed_recording.jsonl").read_text()
    put("trajectory", "journal", journal, 1)
    put("trajectory", "journal_newer_schema",
        journal.replace('"schema_version":1', '"schema_version":2', 1), 1)
    put("trajectory", "journal_header_only", journal.split("\n")[0] + "\n", 1)
    csv = "\n".join((DATA / "trajectory/taught_15.csv").read_text().split("\n")[:6]) + "\n"
    put("trajectory", "taught", csv, 2)
    put("trajectory", "csv_bom_crlf", "\ufeff" + csv.replace("\n", "\r\n"), 2)
    put("trajectory", "csv_nan", csv.replace("\n0", "\nnan", 1), 2)
    put("trajectory", "csv_inf", csv.replace("\n0", "\ninf", 1), 2)
    put("trajectory", "csv_short_row", csv.rsplit(",", 2)[0] + "\n", 2)


def rsi():
    kr_c4 = ('<Rob TYPE="KUKA">\r\n'
             '  <RIst X="445.0001" Y="-0.0002" Z="890.0" A="180.0" B="0.0" C="-180.0" />\r\n'
             '  <RSol X="445.0" Y="0.0" Z="890.0" A="180.0" B="0.0" C="-180.0" />\r\n'
             '  <AIPos A1="0.0012" A2="-90.0003" A3="89.9998" A4="0.0" A5="90.0001" A6="-0.0005" />\r\n'
             '  <ASPos A1="0.0" A2="-90.0" A3="90.0" A4="0.0" A5="90.0" A6="0.0" />\r\n'
             '  <EIPos E1="0.0" E2="0.0" E3="0.0" E4="0.0" E5="0.0" E6="0.0" />\r\n'
             '  <Delay D="3" />\r\n  <DiL>0</DiL>\r\n  <IPOC>4208758</IPOC>\r\n</Rob>\r\n')
    put("rsi_packet", "kr_c4", kr_c4)
    put("rsi_packet", "kr_c2_first", '<Rob TYPE="KUKA"><IPOC>123645634563</IPOC></Rob>')
    put("rsi_packet", "truncated", kr_c4[:200])
    put("rsi_packet", "nan", kr_c4.replace('A1="0.0012"', 'A1="nan"'))
    put("rsi_packet", "inf", kr_c4.replace('A1="0.0012"', 'A1="1e400"'))
    put("rsi_packet", "deep", '<Rob TYPE="KUKA">' + "<X>" * 50 + "</X>" * 50 + "<IPOC>1</IPOC></Rob>")
    put("rsi_packet", "huge_ipoc", '<Rob TYPE="KUKA"><IPOC>99999999999999999999999</IPOC></Rob>')
    put("rsi_packet", "sen", '<Sen Type="ImFree"><AK A1="0.1" A2="0" A3="0" A4="0" A5="0" A6="-0.2"/>'
        "<IPOC>4208758</IPOC></Sen>")
    put("rsi_packet", "sen_missing_ak", '<Sen Type="ImFree"><IPOC>1</IPOC></Sen>')
    put("rsi_packet", "binary", bytes(range(256)))


def urdf():
    kr5 = (KR5 / "kr5_arc.urdf").read_text()
    put("urdf", "kr5_arc", kr5)
    put("urdf", "seven_dof", (DATA / "robots/seven_dof.urdf").read_text())
    put("urdf", "truncated", kr5[: len(kr5) // 2])
    put("urdf", "nan_limit", kr5.replace('lower="', 'lower="nan" x="', 1))
    put("urdf", "inf_origin", kr5.replace('xyz="', 'xyz="inf 0 0" x="', 1))
    put("urdf", "huge_number", kr5.replace('upper="', 'upper="1e999" x="', 1))
    put("urdf", "deep_nesting", '<robot name="r">' + "<a>" * 20000 + "</a>" * 20000 + "</robot>")
    put("urdf", "cycle", '<robot name="r"><link name="a"/><link name="b"/>'
        '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '<joint name="j2" type="revolute"><parent link="b"/><child link="a"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    put("urdf", "empty_robot", '<robot name="r"/>')


def xacro():
    macro = (KR5 / "kr5_arc_macro.xacro").read_text()
    put("xacro", "kr5_arc", macro.replace("</robot>", '<xacro:kuka_kr5_arc prefix=""/>\n</robot>')
        .replace("<robot ", '<robot name="kuka_kr5_arc" ', 1))
    arm = (DATA / "xacro/fake_robot_support/urdf/fake_arm_macro.xacro").read_text()
    put("xacro", "fake_arm", arm.replace("</robot>", '<xacro:fake_arm prefix="p_"/>\n</robot>')
        .replace("<robot ", '<robot name="fake_arm" ', 1))
    head = '<robot xmlns:xacro="http://wiki.ros.org/xacro" name="r">'
    put("xacro", "macro_recursion", head + '<xacro:macro name="m"><xacro:m/></xacro:macro><xacro:m/></robot>')
    put("xacro", "mutual_recursion", head + '<xacro:macro name="a"><xacro:b/></xacro:macro>'
        '<xacro:macro name="b"><xacro:a/></xacro:macro><xacro:a/></robot>')
    put("xacro", "block_recursion", head + '<xacro:macro name="m" params="*b"><xacro:m><xacro:insert_block name="b"/>'
        '</xacro:m></xacro:macro><xacro:m><link name="l"/></xacro:m></robot>')
    put("xacro", "self_include", head + '<xacro:include filename="$(dirname)/hg_fuzz_self.xacro"/></robot>')
    put("xacro", "circular_property", head + '<xacro:property name="a" value="${b}"/>'
        '<xacro:property name="b" value="${a}"/><link name="${a}"/></robot>')
    put("xacro", "deep_expression", head + '<link name="${' + "(" * 3000 + "1" + ")" * 3000 + '}"/></robot>')
    put("xacro", "deep_unary", head + '<link name="${' + "-" * 3000 + "1" + '}"/></robot>')
    put("xacro", "deep_not", head + '<link name="${' + "not " * 2000 + "1" + '}"/></robot>')
    put("xacro", "expressions", head + '<xacro:property name="x" value="${2**10 // 3 % 7 + pi * radians(90)}"/>'
        '<xacro:property name="s" value="${\'a\' + str(x) if x > 1 else \'b\'}"/>'
        '<xacro:if value="${x &gt; 0 and not False}"><link name="${s}"/></xacro:if>'
        '<xacro:unless value="0"><link name="u${int(1e3)}"/></xacro:unless></robot>')
    put("xacro", "huge_power", head + '<link name="${10**10**10}"/></robot>')
    put("xacro", "division_by_zero", head + '<link name="${1/0}"/><link name="${1%0}"/></robot>')
    put("xacro", "nan_inf", head + '<link name="${float(\'nan\') + float(\'inf\')}"/></robot>')
    put("xacro", "truncated", macro[: len(macro) // 3])
    put("xacro", "deep_xml", head + "<a>" * 20000 + "</a>" * 20000 + "</robot>")


def meshes(target, order):
    """order: extension -> selector byte of the target."""
    for path in sorted((DATA / "meshes").iterdir()):
        ext = path.suffix.lower()
        if ext in order:
            put(target, path.stem + ext.replace(".", "_"), path.read_bytes(), order[ext])
    huge_ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4294967296\nproperty float x\n" \
               b"property float y\nproperty float z\nend_header\n" + b"\0" * 12
    put(target, "ply_huge_vertex_count", huge_ply, order[".ply"])
    huge_faces = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" \
                 b"property float z\nelement face 99999999999\nproperty list uchar int vertex_indices\n" \
                 b"end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    put(target, "ply_huge_face_count", huge_faces, order[".ply"])
    put(target, "ply_ascii_nan", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
        b"property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        b"end_header\nnan 0 0\ninf 0 0\n0 -inf 0\n3 0 1 2\n", order[".ply"])
    put(target, "stl_huge_count", b"\0" * 80 + struct.pack("<I", 0xFFFFFFFF) + b"\0" * 50, order[".stl"])
    put(target, "obj_negative_index", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", order[".obj"])


def scan():
    order = {".ply": 0, ".obj": 1, ".stl": 2, ".pcd": 3}
    meshes("scan", order)
    header = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
              "WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {enc}\n")
    points = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.5), (float("nan"),) * 3]
    ascii_body = "".join(f"{x} {y} {z}\n" for x, y, z in points)
    put("scan", "pcd_ascii", header.format(n=4, enc="ascii") + ascii_body, 3)
    binary = b"".join(struct.pack("<fff", *p) for p in points)
    put("scan", "pcd_binary", header.format(n=4, enc="binary").encode() + binary, 3)
    soa = b"".join(struct.pack("<" + "f" * 4, *[p[k] for p in points]) for k in range(3))
    packed = lzf_literals(soa)
    put("scan", "pcd_compressed", header.format(n=4, enc="binary_compressed").encode()
        + struct.pack("<II", len(packed), len(soa)) + packed, 3)
    put("scan", "pcd_compressed_back_reference", header.format(n=4, enc="binary_compressed").encode()
        + struct.pack("<II", 6, 48) + bytes([3, 0, 0, 128, 63, 0xE0, 36 - 2, 3]), 3)
    put("scan", "pcd_huge_points", header.format(n=4294967295, enc="binary").encode() + binary, 3)
    put("scan", "pcd_huge_width_height", header.format(n=4, enc="ascii")
        .replace("WIDTH 4", "WIDTH 4294967295").replace("HEIGHT 1", "HEIGHT 4294967295")
        .replace("POINTS 4\n", "") + ascii_body, 3)
    put("scan", "pcd_huge_compressed", header.format(n=1073741824, enc="binary_compressed").encode()
        + struct.pack("<II", 4, 4294967295) + b"\x1f\0\0\0", 3)
    put("scan", "pcd_truncated", header.format(n=4, enc="binary").encode() + binary[:20], 3)


def mesh():
    meshes("mesh", {".stl": 0, ".obj": 1, ".ply": 2, ".dae": 3})
    dae = (DATA / "meshes/cube_mm_yup.dae").read_text()
    put("mesh", "dae_truncated", dae[: len(dae) // 2], 3)
    put("mesh", "dae_deep", "<COLLADA>" + "<node>" * 5000 + "</node>" * 5000 + "</COLLADA>", 3)


if __name__ == "__main__":
    trajectory()
    rsi()
    urdf()
    xacro()
    scan()
    mesh()
