#!/usr/bin/python3
"""Tests tools/deps.sh (`make deps`) without touching the machine.

Runs deps.sh with a fake os-release (Ubuntu 20.04 + ROS Noetic, Debian 12), a fake
/opt/ros and rosdep sources folder, and stub `apt-get`, `dpkg-query`, `rosdep`, `sudo` and
`id` first on PATH. The stubs keep a small package database and append every call to a
log; each test asserts the exact sequence of calls and the outcome.

The stubs behave like the real tools where it matters:
  - `apt-get install` fails while there are no package lists (minimal images delete them);
  - `apt-get` refuses to work without root; `sudo` without -n "prompts" (fails: no stdin);
  - `rosdep` exists only once python3-rosdep is installed, `rosdep update` needs
    `rosdep init` and skips the end-of-life Noetic unless asked for it (rosdep >= 0.14),
    and `rosdep resolve` fails on a key that has no Noetic/focal rule (like `nlopt`).
The key -> package table below is Noetic's (rosdistro rosdep/base.yaml, python.yaml,
noetic/distribution.yaml); a new package.xml key must be added here once checked there.

Usage: tools/test_deps.py [result.xml]   (JUnit XML for tools/summarize_tests.py)
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DEPS = REPO / "tools" / "deps.sh"
PACKAGE_PATHS = ["am_msgs", "am_mapping", "am_planning", "am_bringup"]

# Noetic on focal: system keys -> apt packages.
SYSTEM_RULES = {
    "eigen": "libeigen3-dev", "gtest": "libgtest-dev", "yaml-cpp": "libyaml-cpp-dev",
    "libnlopt-dev": "libnlopt-dev", "libnlopt-cxx-dev": "libnlopt-cxx-dev",
    "python3-rospkg": "python3-rospkg", "python3-yaml": "python3-yaml",
    "xvfb": "xvfb", "imagemagick": "imagemagick",
    "python3-matplotlib": "python3-matplotlib", "python3-numpy": "python3-numpy",
    "liburdfdom-dev": "liburdfdom-dev", "libconsole-bridge-dev": "libconsole-bridge-dev",
}
# Noetic's released ROS packages among our keys -> ros-noetic-<name>.
ROS_PACKAGES = {
    "catkin", "roscpp", "rospy", "nodelet", "pluginlib", "std_msgs", "std_srvs", "geometry_msgs",
    "sensor_msgs", "nav_msgs", "visualization_msgs", "trajectory_msgs", "tf2", "tf2_ros",
    "tf2_eigen", "tf2_sensor_msgs", "interactive_markers", "octomap", "ompl", "rviz", "rosbash",
    "rosgraph", "rosgraph_msgs", "rostest", "rosunit", "message_generation", "message_runtime", "urdf",
    "robot_state_publisher", "kdl_parser", "actionlib", "actionlib_msgs", "dynamic_reconfigure", "rosbag",
}
TOOLS = ["python3-rosdep", "xvfb", "xauth", "mesa-utils", "imagemagick", "x11-utils"]
ROSDEP_ARGS = "--rosdistro noetic --from-paths " + " ".join(PACKAGE_PATHS) + " --ignore-src"
DPKG_QUERY = "dpkg-query -W -f=${Package} ${Status}\\n "
APT_INSTALL = "DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "

UBUNTU_FOCAL = """NAME="Ubuntu"
VERSION="20.04.6 LTS (Focal Fossa)"
ID=ubuntu
ID_LIKE=debian
PRETTY_NAME="Ubuntu 20.04.6 LTS"
VERSION_ID="20.04"
VERSION_CODENAME=focal
UBUNTU_CODENAME=focal
"""
UBUNTU_JAMMY = UBUNTU_FOCAL.replace("20.04.6", "22.04.4").replace("20.04", "22.04").replace("focal", "jammy")
DEBIAN_12 = """PRETTY_NAME="Debian GNU/Linux 12 (bookworm)"
NAME="Debian GNU/Linux"
VERSION_ID="12"
VERSION="12 (bookworm)"
VERSION_CODENAME=bookworm
ID=debian
"""

# ---- the stubs (bash, and python for rosdep) ----
STUB_COMMON = """\
who() { if [ "${STUB_ROOT:-0}" = 1 ] || [ "$STUB_UID" = 0 ]; then echo "[root] "; fi; }
"""
STUBS = {
    "id": """\
#!/bin/bash
if [ "$1" = -u ]; then if [ "${STUB_ROOT:-0}" = 1 ]; then echo 0; else echo "$STUB_UID"; fi; else /usr/bin/id "$@"; fi
""",
    "sudo": """\
#!/bin/bash
echo "sudo $*" >> "$STUB_STATE/calls"
if [ "$1" != -n ]; then echo "[sudo] password for user: sudo: no tty present and no askpass program specified" >&2; exit 1; fi
if [ "$STUB_SUDO_OK" != 1 ]; then echo "sudo: a password is required" >&2; exit 1; fi
shift
STUB_ROOT=1 exec "$@"
""",
    "dpkg-query": """\
#!/bin/bash
echo "dpkg-query $*" >> "$STUB_STATE/calls"
rc=0
shift 2   # -W -f=FORMAT
for p in "$@"; do
  if grep -qxF -- "-$p" "$STUB_STATE/installed"; then ok=0
  elif grep -qxF -- "$p" "$STUB_STATE/installed" || grep -qxF '*' "$STUB_STATE/installed"; then ok=1
  else ok=0; fi
  if [ $ok = 1 ]; then echo "$p install ok installed"; else echo "dpkg-query: no packages found matching $p" >&2; rc=1; fi
done
exit $rc
""",
    "apt-get": STUB_COMMON.join(["#!/bin/bash\n", """\
fe=""; [ -n "${DEBIAN_FRONTEND:-}" ] && fe="DEBIAN_FRONTEND=$DEBIAN_FRONTEND "
echo "$(who)${fe}apt-get $*" >> "$STUB_STATE/calls"
if [ -z "$(who)" ]; then echo "E: Could not open lock file /var/lib/dpkg/lock-frontend - open (13: Permission denied)" >&2; exit 100; fi
case "$1" in
  update) touch "$STUB_STATE/lists" ;;
  install)
    shift
    for p in "$@"; do
      case "$p" in -*) continue ;; esac
      [ -f "$STUB_STATE/lists" ] || { echo "E: Unable to locate package $p" >&2; exit 100; }
    done
    for p in "$@"; do
      case "$p" in -*) continue ;; esac
      sed -i "/^-$p\\$/d" "$STUB_STATE/installed"; echo "$p" >> "$STUB_STATE/installed"
      [ "$p" = python3-rosdep ] && cp "$STUB_STATE/rosdep.stub" "$STUB_BIN/rosdep"
    done ;;
  *) echo "apt-get stub: unexpected $1" >&2; exit 100 ;;
esac
exit 0
"""]),
}
ROSDEP_STUB = """\
#!/usr/bin/python3
import os, subprocess, sys, xml.etree.ElementTree as ET
from pathlib import Path
state = Path(os.environ["STUB_STATE"])
root = os.environ.get("STUB_ROOT") == "1" or os.environ["STUB_UID"] == "0"
with open(state / "calls", "a") as f:
    f.write(("[root] " if root else "") + "rosdep " + " ".join(sys.argv[1:]) + "\\n")
SYSTEM_RULES = %(system)r
ROS_PACKAGES = %(ros)r
sources = Path(os.environ["ROSDEP_SOURCE_PATH"])
cmd, args = sys.argv[1], sys.argv[2:]

def fail(msg, rc=1):
    print(msg, file=sys.stderr)
    sys.exit(rc)

def need_cache():
    if not (sources / "20-default.list").exists():
        fail("ERROR: no sources directory exists on the system meaning rosdep has not yet been initialized.")
    if not (state / "cache_noetic").exists():
        fail("ERROR: Rosdistro noetic not found in the cache: run 'rosdep update'")

def keys():
    paths = args[args.index("--from-paths") + 1:]
    paths = paths[:next((i for i, a in enumerate(paths) if a.startswith("--")), len(paths))]
    found, own = set(), set()
    for p in paths:
        t = ET.parse(Path(p) / "package.xml").getroot()
        own.add(t.find("name").text)
        found |= {e.text.strip() for e in t if e.tag.endswith("depend")}
    return sorted(found - own)

def resolve(k):
    if k in SYSTEM_RULES:
        return SYSTEM_RULES[k]
    if k in ROS_PACKAGES:
        return "ros-noetic-" + k.replace("_", "-")
    return None

def installed(p):
    lines = (state / "installed").read_text().split()
    return ("-" + p) not in lines and (p in lines or "*" in lines)

if cmd == "init":
    if not root:
        fail("ERROR: cannot create default sources list file: permission denied")
    if (sources / "20-default.list").exists():
        fail("ERROR: default sources list file already exists")
    sources.mkdir(parents=True, exist_ok=True)
    (sources / "20-default.list").write_text("yaml https://raw.githubusercontent.com/ros/rosdistro/master/rosdep/base.yaml\\n")
elif cmd == "update":
    if not (sources / "20-default.list").exists():
        fail("ERROR: no sources directory exists on the system meaning rosdep has not yet been initialized.")
    distro = args[args.index("--rosdistro") + 1] if "--rosdistro" in args else None
    if "--include-eol-distros" in args or distro == "noetic":
        (state / "cache_noetic").touch()
    else:
        print("Skip end-of-life distro \\"noetic\\"")
elif cmd == "keys":
    print("\\n".join(keys()))
elif cmd == "resolve":
    need_cache()
    ks = [a for a in args[2:] if not a.startswith("--")] if args[:1] == ["--rosdistro"] else args
    bad = [k for k in ks if resolve(k) is None]
    for k in ks:
        if resolve(k):
            print("#ROSDEP[%%s]\\n#apt\\n%%s" %% (k, resolve(k)))
    for k in bad:
        print("ERROR: no rosdep rule for %%r" %% k, file=sys.stderr)
    sys.exit(1 if bad else 0)
elif cmd == "check":
    need_cache()
    unresolved = [k for k in keys() if resolve(k) is None]
    if unresolved:
        fail("ERROR[am_planning]: Cannot locate rosdep definition for [%%s]" %% unresolved[0], 2)
    missing = sorted({resolve(k) for k in keys()} - {p for p in map(resolve, keys()) if installed(p)})
    if missing:
        print("System dependencies have not been satisfied:")
        print("\\n".join("apt\\t" + p for p in missing))
        sys.exit(1)
    print("All system dependencies have been satisfied")
else:
    fail("rosdep stub: unexpected " + cmd)
""" % {"system": SYSTEM_RULES, "ros": ROS_PACKAGES}


def package_keys():
    found, own = set(), set()
    for p in PACKAGE_PATHS:
        t = ET.parse(REPO / p / "package.xml").getroot()
        own.add(t.find("name").text)
        found |= {e.text.strip() for e in t if e.tag.endswith("depend")}
    return sorted(found - own)


def resolved_packages():
    out = set()
    for k in package_keys():
        out.add(SYSTEM_RULES[k] if k in SYSTEM_RULES else "ros-noetic-" + k.replace("_", "-"))
    return sorted(out)


class DepsSh(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="am_test_deps_"))
        self.state = self.tmp / "state"
        self.bin = self.tmp / "bin"
        self.sources = self.tmp / "etc/ros/rosdep/sources.list.d"
        self.ros_root = self.tmp / "opt/ros"
        for d in (self.state, self.bin):
            d.mkdir(parents=True)
        for name, text in STUBS.items():
            (self.bin / name).write_text(text)
            (self.bin / name).chmod(0o755)
        (self.state / "rosdep.stub").write_text(ROSDEP_STUB)
        (self.state / "rosdep.stub").chmod(0o755)
        (self.state / "calls").write_text("")
        (self.state / "installed").write_text("")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    # -- machine set-up --
    def machine(self, os_release, uid=0, sudo_ok=False, installed=(), rosdep=False, initialised=False,
                updated=False, lists=False, ros=True):
        (self.tmp / "os-release").write_text(os_release)
        (self.state / "installed").write_text("".join(p + "\n" for p in installed))
        if rosdep:
            shutil.copy(self.state / "rosdep.stub", self.bin / "rosdep")
        if initialised:
            self.sources.mkdir(parents=True)
            (self.sources / "20-default.list").write_text("yaml base.yaml\n")
        if updated:
            (self.state / "cache_noetic").touch()
        if lists:
            (self.state / "lists").touch()
        if ros:
            (self.ros_root / "noetic").mkdir(parents=True)
            (self.ros_root / "noetic/setup.bash").write_text("export ROS_DISTRO=noetic ROS_VERSION=1 ROS_PYTHON_VERSION=3\n")
        self.env = {
            "PATH": "%s:/usr/bin:/bin" % self.bin, "HOME": str(self.tmp), "LANG": "C.UTF-8",
            "AM_OS_RELEASE": str(self.tmp / "os-release"), "AM_ROS_ROOT": str(self.ros_root),
            "ROSDEP_SOURCE_PATH": str(self.sources), "STUB_STATE": str(self.state),
            "STUB_BIN": str(self.bin), "STUB_UID": str(uid), "STUB_SUDO_OK": "1" if sudo_ok else "0",
        }

    def run_deps(self):
        p = subprocess.run(["bash", str(DEPS)], env=self.env, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
        self.out = p.stdout + p.stderr
        self.calls = (self.state / "calls").read_text().splitlines()
        return p.returncode

    def assertCalls(self, expected):
        self.assertEqual(self.calls, expected, "deps.sh output:\n" + self.out)

    def installed(self):
        return set((self.state / "installed").read_text().split())

    # -- Ubuntu 20.04 + Noetic --
    def test_noetic_fresh_image_as_root(self):
        """Official noetic core image: root, no python3-rosdep, never initialised, no apt lists."""
        self.machine(UBUNTU_FOCAL, uid=0)
        self.assertEqual(self.run_deps(), 0, self.out)
        pkgs = resolved_packages()
        self.assertCalls([
            DPKG_QUERY + " ".join(TOOLS),
            "[root] apt-get update -qq",
            "[root] " + APT_INSTALL + " ".join(TOOLS),
            "[root] rosdep init",
            "[root] rosdep update --rosdistro noetic",
            "[root] rosdep keys " + ROSDEP_ARGS,
            "[root] rosdep resolve --rosdistro noetic " + " ".join(package_keys()),
            DPKG_QUERY + " ".join(pkgs),
            "[root] " + APT_INSTALL + " ".join(p for p in pkgs if p not in TOOLS),
            "[root] rosdep check " + ROSDEP_ARGS,
        ])
        self.assertTrue(set(pkgs) <= self.installed())
        self.assertIn("ros-noetic-rosbash", pkgs)
        self.assertIn("libnlopt-cxx-dev", pkgs)

    def test_noetic_initialised_everything_installed(self):
        """Nothing to do: no install, no update, no sudo (a non-root account without sudo)."""
        self.machine(UBUNTU_FOCAL, uid=1000, sudo_ok=False, installed=["*"], rosdep=True,
                     initialised=True, updated=True, lists=True)
        self.assertEqual(self.run_deps(), 0, self.out)
        self.assertCalls([DPKG_QUERY + " ".join(TOOLS), "rosdep check " + ROSDEP_ARGS])
        self.assertIn("all present", self.out)

    def test_noetic_non_root_without_passwordless_sudo(self):
        """Something missing, no root, sudo wants a password: a clear message and exit 1, no prompt."""
        self.machine(UBUNTU_FOCAL, uid=1000, sudo_ok=False, installed=["*", "-libnlopt-cxx-dev"],
                     rosdep=True, initialised=True, updated=True, lists=True)
        self.assertNotEqual(self.run_deps(), 0, self.out)
        self.assertCalls([DPKG_QUERY + " ".join(TOOLS), "rosdep check " + ROSDEP_ARGS, "sudo -n true"])
        self.assertIn("needs root", self.out)
        self.assertIn("sudo -n", self.out)

    def test_noetic_non_root_with_passwordless_sudo(self):
        """Fresh image, non-root with passwordless sudo: root only for apt-get and rosdep init."""
        self.machine(UBUNTU_FOCAL, uid=1000, sudo_ok=True)
        self.assertEqual(self.run_deps(), 0, self.out)
        pkgs = resolved_packages()
        new = " ".join(p for p in pkgs if p not in TOOLS)  # xvfb, imagemagick: already there
        sudo_env = "sudo -n env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "
        self.assertCalls([
            DPKG_QUERY + " ".join(TOOLS),
            "sudo -n true",
            "sudo -n apt-get update -qq", "[root] apt-get update -qq",
            sudo_env + " ".join(TOOLS), "[root] " + APT_INSTALL + " ".join(TOOLS),
            "sudo -n rosdep init", "[root] rosdep init",
            "rosdep update --rosdistro noetic",
            "rosdep keys " + ROSDEP_ARGS,
            "rosdep resolve --rosdistro noetic " + " ".join(package_keys()),
            DPKG_QUERY + " ".join(pkgs),
            sudo_env + new, "[root] " + APT_INSTALL + new,
            "rosdep check " + ROSDEP_ARGS,
        ])

    def test_noetic_needs_ros(self):
        self.machine(UBUNTU_FOCAL, uid=0, ros=False)
        self.assertNotEqual(self.run_deps(), 0)
        self.assertCalls([])
        self.assertIn("ros-noetic-ros-base", self.out)

    def test_other_ubuntu_refused(self):
        self.machine(UBUNTU_JAMMY, uid=0)
        self.assertNotEqual(self.run_deps(), 0)
        self.assertCalls([])
        self.assertIn("20.04", self.out)

    # -- Debian 12 --
    def test_debian_everything_installed(self):
        self.machine(DEBIAN_12, uid=1000, sudo_ok=False, installed=["*"], ros=False)
        self.assertEqual(self.run_deps(), 0, self.out)
        self.assertEqual(len(self.calls), 1, self.calls)
        self.assertTrue(self.calls[0].startswith(DPKG_QUERY + "cmake g++ make catkin"), self.calls)
        self.assertIn("x11-utils", self.calls[0])

    def test_debian_missing_package_as_root(self):
        self.machine(DEBIAN_12, uid=0, installed=["*", "-x11-utils", "-libnlopt-cxx-dev"], ros=False)
        self.assertEqual(self.run_deps(), 0, self.out)
        self.assertEqual(self.calls[1:], ["[root] apt-get update -qq",
                                          "[root] " + APT_INSTALL + "libnlopt-cxx-dev x11-utils"], self.out)
        self.assertTrue({"x11-utils", "libnlopt-cxx-dev"} <= self.installed())

    def test_debian_non_root_without_passwordless_sudo(self):
        self.machine(DEBIAN_12, uid=1000, sudo_ok=False, installed=["*", "-x11-utils"], ros=False)
        self.assertNotEqual(self.run_deps(), 0)
        self.assertEqual(self.calls[1:], ["sudo -n true"], self.out)
        self.assertIn("x11-utils", self.out)


def write_junit(result, tests, seconds, path):
    suite = ET.Element("testsuite", name="deps_sh", tests=str(tests), time="%.2f" % seconds,
                       failures=str(len(result.failures)), errors=str(len(result.errors)))
    bad = {t.id(): ("failure", msg) for t, msg in result.failures}
    bad.update({t.id(): ("error", msg) for t, msg in result.errors})
    for test_id in result.all_ids:
        case = ET.SubElement(suite, "testcase", classname="deps_sh", name=test_id.split(".")[-1])
        if test_id in bad:
            kind, msg = bad[test_id]
            ET.SubElement(case, kind, message=kind).text = msg
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(suite).write(path, encoding="unicode")


class Result(unittest.TextTestResult):
    def startTest(self, test):
        super().startTest(test)
        self.all_ids = getattr(self, "all_ids", []) + [test.id()]


def main():
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(DepsSh)
    t0 = time.time()
    result = unittest.TextTestRunner(stream=sys.stdout, verbosity=1, resultclass=Result).run(suite)
    if len(sys.argv) > 1:
        write_junit(result, suite.countTestCases(), time.time() - t0, sys.argv[1])
    print("deps_sh: %s (%d tests)" % ("ok" if result.wasSuccessful() else "FAILED", suite.countTestCases()))
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
