"""Every package.xml declares what its code imports, includes and launches; every command the tests, launch files
and docs call comes from a Debian package that tools/apt-packages.txt installs."""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = sorted(p.parent for p in (ROOT / "src").glob("*/package.xml"))

# Python modules that are not ROS packages: their rosdep keys (rosdep/python.yaml, base.yaml).
ROSDEP_KEYS = {
    "numpy": "python3-numpy",
    "yaml": "python3-yaml",
    "torch": "python3-torch",
    "numba": "python3-numba",
    "matplotlib": "python3-matplotlib",
    "tqdm": "python3-tqdm",
    "cv2": "python3-opencv",
    "rosbags": "python3-rosbags-pip",
    "lz4": "python3-lz4",
    "rospkg": "python3-rospkg",
    "hypothesis": "python3-hypothesis",
    "pytest": "python3-pytest",
    "PIL": "python3-pil",
    "tensorboard": "python3-tensorboard-pip",
    "ray": "python3-ray-pip",
    "threadpoolctl": "python3-threadpoolctl",
    "scipy_openblas64": "python3-scipy-openblas64-pip",
}
# Part of a declared package rather than a package of its own.
PROVIDED_BY = {"roslib": "rospy", "genpy": "rospy", "catkin_pkg": "catkin", "llvmlite": "python3-numba"}
# Imported inside one function for a simulation-only choice: the package runs without it otherwise.
OPTIONAL_AT_RUN_TIME = {("tb_dql_agent", "tb_stage_sim"): "~goal_source: world (the simulated world's free space)"}
# The C++ headers' directories that name their ROS package.
NOT_ROS_HEADERS = {"gtest", "Eigen", "boost"}
# Header-only libraries: needed to build, not to run.
HEADER_ONLY = {"pybind11": "pybind11-dev"}


def manifest(pkg: Path) -> dict[str, set[str]]:
    root = ET.parse(pkg / "package.xml").getroot()
    kinds: dict[str, set[str]] = {"run": set(), "build": set(), "test": set()}
    for el in root:
        if el.tag in ("depend", "exec_depend", "run_depend"):
            kinds["run"].add(el.text.strip())
        if el.tag in ("depend", "build_depend", "buildtool_depend"):
            kinds["build"].add(el.text.strip())
        if el.tag == "test_depend":
            kinds["test"].add(el.text.strip())
    return kinds


def python_sources(pkg: Path, test: bool) -> list[Path]:
    if test:
        return sorted((pkg / "test").rglob("*.py")) if (pkg / "test").exists() else []
    files = sorted((pkg / "src").rglob("*.py")) + sorted((pkg / "nodes").glob("*") if (pkg / "nodes").exists() else [])
    return [f for f in files if f.is_file() and f.name != "setup.py"]


def imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def dependency_of(module: str, pkg: Path) -> str | None:
    """The package.xml key that provides `module`, or None for the standard library and the package's own files."""
    if module in sys.stdlib_module_names or module == "__future__":
        return None
    if (pkg / "src" / module).exists() or any((pkg / "test").rglob(f"{module}.py")):
        return None
    if module in PROVIDED_BY:
        return PROVIDED_BY[module]
    if module in ROSDEP_KEYS:
        return ROSDEP_KEYS[module]
    return module  # a ROS package: its module has its name (tb_msgs, geometry_msgs, tf2_ros, ...)


def launched_packages(pkg: Path, where: str) -> set[str]:
    found = set()
    for f in (
        sorted((pkg / where).glob("*.launch" if where == "launch" else "*.test")) if (pkg / where).exists() else []
    ):
        text = f.read_text()
        found |= set(re.findall(r"\$\(find (\w+)\)", text)) | set(re.findall(r'\bpkg="(\w+)"', text))
    return found - {pkg.name}


def cpp_packages(pkg: Path, test: bool) -> set[str]:
    files = (
        sorted((pkg / "test").rglob("*.cpp"))
        if test
        else [
            *sorted((pkg / "src").rglob("*.cpp")),
            *sorted((pkg / "include").rglob("*.hpp")),
        ]
    )
    found = set()
    for f in files:
        for header in re.findall(r"#include\s*<(\w+)/", f.read_text()):
            if header not in NOT_ROS_HEADERS and header != pkg.name:
                found.add("roscpp" if header == "ros" else header)
    return found


@pytest.mark.parametrize("pkg", PACKAGES, ids=lambda p: p.name)
def test_package_xml_declares_what_the_code_imports_and_launches(pkg):
    declared = manifest(pkg)
    missing = []
    for f in python_sources(pkg, test=False):
        for dep in filter(None, (dependency_of(m, pkg) for m in imported_modules(f))):
            if dep != pkg.name and dep not in declared["run"] and (pkg.name, dep) not in OPTIONAL_AT_RUN_TIME:
                missing.append(f"{f.relative_to(ROOT)} imports {dep} (exec_depend)")
    for dep in cpp_packages(pkg, test=False):
        if dep in HEADER_ONLY:
            if HEADER_ONLY[dep] not in declared["build"]:
                missing.append(f"{pkg.name}'s C++ includes {dep} (build_depend {HEADER_ONLY[dep]})")
        elif dep not in declared["build"] or dep not in declared["run"]:
            missing.append(f"{pkg.name}'s C++ includes {dep} (depend)")
    for dep in launched_packages(pkg, "launch"):
        if dep not in declared["run"]:
            missing.append(f"{pkg.name}/launch uses {dep} (exec_depend)")
    available = declared["run"] | declared["test"] | declared["build"]
    for f in python_sources(pkg, test=True):
        for dep in filter(None, (dependency_of(m, pkg) for m in imported_modules(f))):
            if dep != pkg.name and dep not in available:
                missing.append(f"{f.relative_to(ROOT)} imports {dep} (test_depend)")
    for dep in launched_packages(pkg, "test") | cpp_packages(pkg, test=True):
        if dep not in available:
            missing.append(f"{pkg.name}/test uses {dep} (test_depend)")
    assert not missing, f"{pkg.name}/package.xml misses:\n" + "\n".join(sorted(set(missing)))


def test_the_robot_side_packages_need_no_simulator():
    """SLAM, the agent and the arbiter run on a robot: none of them may depend on tb_stage_sim at run time."""
    for name in ("tb_common", "tb_slam", "tb_dql_agent", "tb_dwa_assist", "tb_msgs"):
        assert "tb_stage_sim" not in manifest(ROOT / "src" / name)["run"], name


# Commands the tests, launch files, tools and docs run, and how to find a call to each.
COMMANDS = [
    "rosrun",
    "roslaunch",
    "rostopic",
    "rosservice",
    "rosnode",
    "rosbag",
    "rostest",
    "rosparam",
    "roscore",
    "tf_echo",
    "catkin_make",
    "catkin_test_results",
    "prlimit",
    "clang-format",
]


def command_calls() -> dict[str, list[str]]:
    """Where each command is called: shell and Python code, launch files and docs."""
    files = [
        *ROOT.glob("src/*/test/**/*.py"),
        *ROOT.glob("src/*/test/*.test"),
        *ROOT.glob("src/*/launch/*.launch"),
        *ROOT.glob("src/*/nodes/*"),
        *ROOT.glob("src/*/src/**/*.py"),
        *ROOT.glob("tests/*.py"),
        *ROOT.glob("tools/*.sh"),
        *ROOT.glob("docs/*.md"),
        ROOT / "README.md",
        ROOT / "Makefile",
    ]
    calls: dict[str, list[str]] = {}
    for f in files:
        if f.name == Path(__file__).name or not f.is_file():
            continue
        text = f.read_text()
        for cmd in COMMANDS:
            if re.search(rf"(?<![\w/.-]){re.escape(cmd)}(?![\w.-])", text):
                calls.setdefault(cmd, []).append(str(f.relative_to(ROOT)))
    return calls


def test_every_command_called_comes_from_a_listed_debian_package():
    listed = {line.strip() for line in (ROOT / "tools/apt-packages.txt").read_text().splitlines()}
    listed = {p for p in listed if p and not p.startswith("#")}
    problems = []
    for cmd, where in sorted(command_calls().items()):
        package = debian_package_of(cmd)
        if package is None:
            problems.append(f"{cmd} (called in {where[0]}) is not installed: add its Debian package")
        elif package not in listed and not _required(package):
            problems.append(f"{cmd} comes from Debian's {package}, which tools/apt-packages.txt does not list")
    assert not problems, "\n".join(problems)


def debian_package_of(cmd: str) -> str | None:
    """The Debian package that installs `cmd`: on PATH, or a ROS tool run through rosrun (/usr/lib/<pkg>/<cmd>)."""
    exe = shutil.which(cmd, path="/usr/bin:/bin:/usr/sbin:/sbin")
    pattern = exe or f"/usr/lib/*/{cmd}"
    owner = subprocess.run(["dpkg", "-S", pattern], capture_output=True, text=True)
    if owner.returncode != 0:
        return None
    return owner.stdout.splitlines()[0].split(":")[0].strip()


def _required(package: str) -> bool:
    """Packages every Debian system has (Priority: required), e.g. util-linux for prlimit."""
    out = subprocess.run(["dpkg-query", "-W", "-f=${Priority}", package], capture_output=True, text=True).stdout
    return out.strip() == "required"


def test_the_package_graph_in_architecture_md_is_the_manifests_graph():
    text = (ROOT / "docs/architecture.md").read_text()
    block = text.split("<!-- package graph -->", 1)[1].split("```text", 1)[1].split("```", 1)[0]
    documented = {}
    for line in block.strip().splitlines():
        name, _, deps = line.partition("→")
        documented[name.strip()] = {d.strip() for d in deps.split(",") if d.strip()}
    ours = {pkg.name for pkg in PACKAGES}
    actual = {pkg.name: manifest(pkg)["run"] & ours for pkg in PACKAGES}
    assert documented == actual
