"""Builds the animcurve Python extension (animcurve._animcurve) with the project's CMake build.

pyproject.toml holds the package's metadata; this file gives setuptools the one thing it cannot
declare: an extension built by CMake. The version is the C++ library's (CMakeLists.txt), so the
module's __version__ and the package's agree. The CMake build goes to build-python/ (or
$ANIMCURVE_PYTHON_BUILD_DIR), apart from the project's own build/.
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def library_version() -> str:
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(animcurve\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt names no project(animcurve VERSION x.y.z)")
    return match.group(1)


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Configures the project with only the Python module on and builds its target."""

    def build_extension(self, ext: Extension) -> None:
        build_dir = Path(os.environ.get("ANIMCURVE_PYTHON_BUILD_DIR", ROOT / "build-python"))
        build_dir.mkdir(parents=True, exist_ok=True)
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython3_EXECUTABLE={sys.executable}", "-DANIMCURVE_PYTHON=ON",
            "-DANIMCURVE_BUILD_TESTS=OFF", "-DANIMCURVE_BUILD_BENCH=OFF",
            "-DANIMCURVE_BUILD_SAMPLES=OFF",
        ]
        if shutil.which("ninja") and not (build_dir / "CMakeCache.txt").exists():
            configure += ["-G", "Ninja"]
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "animcurve_python",
                        "--parallel", str(os.cpu_count() or 1)], check=True)
        built = sorted((build_dir / "python" / "animcurve").glob("_animcurve*.so"))
        if not built:
            raise RuntimeError(f"the CMake build made no _animcurve*.so in {build_dir}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)


setup(
    version=library_version(),
    ext_modules=[CMakeExtension("animcurve._animcurve")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.environ.get("ANIMCURVE_PYTHON_SETUPTOOLS_DIR",
                                                    str(ROOT / "build-python" / "setuptools"))},
             "egg_info": {"egg_base": os.environ.get("ANIMCURVE_PYTHON_SETUPTOOLS_DIR",
                                                     str(ROOT / "build-python" / "setuptools"))}},
)
