"""The generated ROS 2 package ade_description: catkin_pkg validates package.xml (format 3), the launch
file compiles, and colcon builds the package in a temporary workspace and installs urdf/, launch/, rviz/."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from derive.emit.ros import PACKAGE, package_files, write_ros

SYSTEM_PY = "/usr/bin/python3"  # Debian's python3-catkin-pkg / python3-ament-package live there


@pytest.fixture(scope="module")
def package(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("ros")
    write_ros(root)
    return root / "ros" / PACKAGE


def _system_python_with(module: str) -> str:
    if not Path(SYSTEM_PY).exists():
        pytest.skip(f"{SYSTEM_PY} missing")
    if subprocess.run([SYSTEM_PY, "-c", f"import {module}"], capture_output=True).returncode != 0:
        pytest.skip(f"{module} not importable by {SYSTEM_PY} (Debian python3-catkin-pkg / ament-cmake)")
    return SYSTEM_PY


def test_package_xml_format3_by_catkin_pkg(package):
    py = _system_python_with("catkin_pkg")
    code = ("import sys; from catkin_pkg.package import parse_package; p = parse_package(sys.argv[1]); p.validate(); "
            "print(p.package_format, p.name, [e.name for e in p.buildtool_depends], sorted(e.name for e in p.exec_depends), "
            "[x.tagname for x in p.exports], [x.content for x in p.exports])")
    out = subprocess.run([py, "-c", code, str(package / "package.xml")], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(f"3 {PACKAGE} ['ament_cmake']")
    for dep in ("robot_state_publisher", "joint_state_publisher_gui", "rviz2"):
        assert dep in out.stdout
    assert "['build_type'] ['ament_cmake']" in out.stdout


def test_launch_file_compiles_and_offers_the_arm_argument(package):
    launch = package / "launch" / "display.launch.py"
    subprocess.run([sys.executable, "-m", "py_compile", str(launch)], check=True, timeout=60)
    text = launch.read_text()
    for word in ("robot_state_publisher", "joint_state_publisher_gui", "rviz2", '"arm"', '"left"', '"right"', '"both"'):
        assert word in text


def _colcon() -> str:
    for cand in (Path(sys.executable).parent / "colcon", shutil.which("colcon")):
        if cand and Path(cand).exists():
            return str(cand)
    pytest.skip("colcon not installed (pip install colcon-core colcon-common-extensions)")


def test_colcon_build_installs_share_tree(package, tmp_path):
    colcon = _colcon()
    _system_python_with("ament_package")
    if not Path("/usr/share/ament_cmake/cmake/ament_cmakeConfig.cmake").exists():
        pytest.skip("Debian ament-cmake not installed")
    src = tmp_path / "ws" / "src"
    shutil.copytree(package, src / PACKAGE)
    # ament_cmake runs Python helpers that need ament_package: Debian's, so CMake uses the system python.
    cmd = [colcon, "build", "--cmake-args", f"-DPYTHON_EXECUTABLE={SYSTEM_PY}", f"-DPython3_EXECUTABLE={SYSTEM_PY}"]
    out = subprocess.run(cmd, cwd=tmp_path / "ws", capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    share = tmp_path / "ws" / "install" / PACKAGE / "share" / PACKAGE
    expected = {rel for rel in package_files() if rel.split("/")[0] in ("urdf", "launch", "rviz")}
    assert expected == {"urdf/ade_left.urdf", "urdf/ade_right.urdf", "urdf/ade_arms.urdf", "launch/display.launch.py", "rviz/ade.rviz"}
    for rel in expected:
        assert (share / rel).read_text() == package_files()[rel]
    assert (share / "package.xml").exists()
