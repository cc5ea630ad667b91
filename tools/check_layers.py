#!/usr/bin/env python3
"""Checks that the folders (concerns) of am_planning and am_mapping include each other one way.

Every source and header file belongs to the folder it sits in (src/<folder>/..., or
include/<pkg>/<folder>/...; am_mapping's flat include/am_mapping/*.h are its core). A file may
include the headers of its own folder and of the folders LAYERS allows it, nothing else of the
two packages. The order (lowest first) is stated once, here, and in am_planning/src/README.md:

  am_mapping:  core <- io <- ros <- nodelets;  core, io <- tools
  am_planning: model <- trajectory <- safety <- planner <- io <- scenes
               planner <- online;  safety <- execution;  model <- sim
               every ROS-free layer (not scenes) <- ros <- nodelets/<one nodelet>
               every ROS-free layer, scenes included <- tools

So the scene generators never reach a nodelet, one nodelet never includes another, and no
ROS-free layer includes a ROS adapter. Usage: check_layers.py [junit.xml]; exit 1 on a
violation, naming the file, the line and the folder it may not include.
"""
import os
import re
import sys

from check_report import report

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

MAPPING = {
    "core": set(),
    "io": {"core"},
    "ros": {"core", "io"},
    "nodelets": {"core", "io", "ros"},
    "tools": {"core", "io"},
}

_BELOW = {
    "model": set(),
    "trajectory": {"model"},
    "safety": {"model", "trajectory"},
    "planner": {"model", "trajectory", "safety"},
    "execution": {"model", "trajectory", "safety"},
    "sim": {"model"},
    "io": {"model", "trajectory", "safety", "planner"},
    "online": {"model", "trajectory", "safety", "planner"},
}
_BELOW["scenes"] = _BELOW["io"] | {"io"}
_ROS_FREE = set(_BELOW) - {"scenes"}
_BELOW["ros"] = set(_ROS_FREE)
_BELOW["tools"] = set(_ROS_FREE) | {"scenes"}
for nodelet in ("planning", "bridge", "sim", "goal_marker", "sensor"):
    _BELOW["nodelets/" + nodelet] = _ROS_FREE | {"ros"}
PLANNING = _BELOW

# Each layer may always use am_mapping's ROS-free core; ROS adapters may use its ros/ too.
MAPPING_FROM_PLANNING = {layer: {"core", "io"} for layer in PLANNING}
for layer in ("ros",) + tuple(k for k in PLANNING if k.startswith("nodelets/")):
    MAPPING_FROM_PLANNING[layer] = {"core", "io", "ros"}

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def folder_of(pkg, rel):
    """The layer of a file at `rel` (relative to the package), or None when not layered."""
    parts = rel.split("/")
    if parts[0] == "src" and len(parts) > 2:
        if parts[1] == "nodelets" and pkg == "am_planning" and len(parts) > 3:
            return "nodelets/" + parts[2]
        return parts[1]
    if parts[0] == "include" and len(parts) > 2 and parts[1] == pkg:
        if len(parts) == 3:
            return "core"  # am_mapping's flat headers
        if parts[2] == "nodelets" and len(parts) > 4:
            return "nodelets/" + parts[3]
        return parts[2]
    return None


def header_layer(pkg, path):
    """The layer of an included `pkg/...` header, or None."""
    parts = path.split("/")
    if len(parts) == 2:
        return "core"
    if parts[1] == "nodelets" and len(parts) > 3:
        return "nodelets/" + parts[2]
    return parts[1]


def check():
    problems, files = [], 0
    for pkg, rules in (("am_mapping", MAPPING), ("am_planning", PLANNING)):
        root = os.path.join(REPO, pkg)
        for base in ("src", "include"):
            for dirpath, _, names in os.walk(os.path.join(root, base)):
                for name in sorted(names):
                    if not name.endswith((".h", ".hpp", ".cpp")):
                        continue
                    full = os.path.join(dirpath, name)
                    rel = os.path.relpath(full, root)
                    layer = folder_of(pkg, rel)
                    if layer is None:
                        continue
                    if layer not in rules:
                        problems.append("%s/%s: folder '%s' has no place in the layer order" % (pkg, rel, layer))
                        continue
                    files += 1
                    problems += check_file(pkg, rel, full, layer)
    return problems, files


def check_file(pkg, rel, full, layer):
    problems = []
    with open(full, encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            inc = m.group(1)
            target_pkg = inc.split("/")[0]
            if target_pkg not in ("am_mapping", "am_planning") or "/" not in inc:
                continue
            target = header_layer(target_pkg, inc)
            if target_pkg == pkg:
                allowed = (MAPPING if pkg == "am_mapping" else PLANNING)[layer] | {layer}
            else:
                allowed = MAPPING_FROM_PLANNING.get(layer, set()) if pkg == "am_planning" else set()
            if target not in allowed:
                problems.append("%s/%s:%d: layer '%s' includes %s (layer '%s' of %s)"
                                % (pkg, rel, lineno, layer, inc, target, target_pkg))
    return problems


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else None
    problems, files = check()
    return report("check_layers", "one_way_includes", problems, out, "includes against the layer order", "ok (%d files)" % files)


if __name__ == "__main__":
    sys.exit(main())
