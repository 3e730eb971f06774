"""The package as pip installs it: `pip install --no-build-isolation --no-index .` into a fresh
virtual environment (with the system's site packages, where Debian's NumPy is) builds the
extension with CMake and installs it with its typing stubs; a fresh interpreter of that
environment imports it from there (not from the build tree), its version is the C++ library's,
and it evaluates a sample as the build tree's module does. `pip wheel` makes a wheel of it.
"""
import os
import re
import subprocess
import sys
import zipfile

import animcurve
from conftest import SOURCE_DIR

WALK = SOURCE_DIR / "samples" / "walk_cycle.json"


def library_version() -> str:
    text = (SOURCE_DIR / "CMakeLists.txt").read_text(encoding="utf-8")
    return re.search(r"project\(animcurve\s+VERSION\s+([0-9.]+)", text).group(1)


def clean_env(tmp_path) -> dict:
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)  # ctest points it at the build tree's package
    env.pop("PYTHONHOME", None)
    # The CMake and setuptools builds go to the test's own folder, apart from the checkout's.
    env["ANIMCURVE_PYTHON_BUILD_DIR"] = str(tmp_path / "cmake")
    env["ANIMCURVE_PYTHON_SETUPTOOLS_DIR"] = str(tmp_path / "setuptools")
    return env


def run(args, env, cwd=None):
    done = subprocess.run([str(a) for a in args], env=env, cwd=cwd, capture_output=True,
                          text=True, check=False)
    assert done.returncode == 0, (args, done.stdout[-3000:], done.stderr[-3000:])
    return done.stdout


def test_pip_installs_the_package_into_a_venv_and_builds_a_wheel(tmp_path):
    env = clean_env(tmp_path)
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--system-site-packages", venv], env)
    python = venv / "bin" / "python"
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps",
         "--quiet", SOURCE_DIR], env)

    probe = (
        "import json, animcurve\n"
        f"scene = animcurve.load({str(WALK)!r})\n"
        "knee = scene.channels['knee_l.rotate_x']\n"
        "print(json.dumps({'file': animcurve.__file__, 'version': animcurve.__version__,\n"
        "                  'value': knee.value(0.37)}))\n")
    import json
    got = json.loads(run([python, "-c", probe], env, cwd=tmp_path))
    site = venv / "lib"
    assert got["file"].startswith(str(site)), got["file"]
    assert got["version"] == library_version() == animcurve.__version__
    here = animcurve.load(str(WALK)).channels["knee_l.rotate_x"].value(0.37)
    assert got["value"] == here
    installed = os.path.dirname(got["file"])
    for stub in ("__init__.pyi", "py.typed"):
        assert os.path.isfile(os.path.join(installed, stub)), stub

    wheels = tmp_path / "wheels"
    run([python, "-m", "pip", "wheel", "--no-build-isolation", "--no-index", "--no-deps",
         "--quiet", "-w", wheels, SOURCE_DIR], env)
    [wheel] = list(wheels.glob("animcurve-*.whl"))
    assert wheel.name.startswith(f"animcurve-{library_version()}-")
    names = zipfile.ZipFile(wheel).namelist()
    assert "animcurve/__init__.pyi" in names and "animcurve/py.typed" in names
    assert any(re.fullmatch(r"animcurve/_animcurve\..*\.so", n) for n in names), names
