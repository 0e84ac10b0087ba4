#!/usr/bin/env python3
"""Checks that includes run strictly downward through the project's layers.

Usage: check_layers.py [REPO]   (exit 0 when every include runs downward, 1 with one line each)

The layers, lowest first, as docs/design.md#architecture lists them. A file may include files of its own
unit and of any unit on a lower level; nothing on its level that is another unit, nothing above.
Core headers also stay free of the heavy libraries' headers (Qt, ROS, PCL, VTK, OpenCV, FCL,
OpenVDB, octomap), so that every program can include them.
"""
import pathlib
import re
import sys

LEVELS = [
    ["core/common"],
    ["core/model"],
    ["core/kinematics"],
    ["core/motion"],
    ["core/registration", "core/guidance", "core/link"],
    ["core/trajectory", "core/placement"],
    ["core/kuka", "core/collision", "core/cell"],
    ["core/session"],
    ["core/headset"],
    ["server", "ros_bridge", "synthetic"],
    ["bridge"],
    ["widgets"],
    ["app/cli", "app/gui"],
]
LEVEL = {unit: level for level, units in enumerate(LEVELS) for unit in units}
HEAVY = re.compile(r"#include\s*<(Q\w+|qt\w*/|ros/|tf2\w*/|rosbag/|pcl/|vtk|opencv2/|fcl/|openvdb/|"
                   r"octomap/|dynamicEDT3D/)")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)


def unit_of(path: str):
    """The layer unit a repository path belongs to, or None outside the layered tree."""
    parts = path.split("/")
    for depth in (2, 1):
        unit = "/".join(parts[:depth])
        if unit in LEVEL:
            return unit
    return None


def check(repo: pathlib.Path):
    problems = []
    for file in sorted(repo.glob("**/*")):
        if file.suffix not in (".hpp", ".cpp", ".h") or not file.is_file():
            continue
        path = file.relative_to(repo).as_posix()
        if path.startswith(("build", "tests/", "resources/", "node_modules")):
            continue
        source = unit_of(path)
        if source is None:
            continue
        text = file.read_text(errors="replace")
        for match in INCLUDE.finditer(text):
            target = unit_of(match.group(1))
            if target is None or target == source:
                continue
            line = text.count("\n", 0, match.start()) + 1
            if LEVEL[target] >= LEVEL[source]:
                where = "above" if LEVEL[target] > LEVEL[source] else "beside"
                problems.append(f"{path}:{line}: includes {match.group(1)}, which is {where} "
                                f"{source} ({target} is on level {LEVEL[target]}, {source} on "
                                f"{LEVEL[source]})")
        if path.startswith("core/") and file.suffix == ".hpp":
            for match in HEAVY.finditer(text):
                line = text.count("\n", 0, match.start()) + 1
                problems.append(f"{path}:{line}: a core header includes <{match.group(1)}...>; "
                                "keep it in the .cpp file")
    return problems


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    problems = check(repo)
    for problem in problems:
        print(problem)
    if problems:
        print(f"check_layers: {len(problems)} include(s) against the layers", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
