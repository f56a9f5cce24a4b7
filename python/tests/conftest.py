"""Fixtures of the Python module's tests (run by ctest: python/CMakeLists.txt).

The environment names the build: FLEXDYN_BUILD_DIR (default build/ of the source tree),
FLEXDYN_SOURCE_DIR (default this checkout) and FLEXDYN_BINARY (default BUILD_DIR/flexdyn).
Tests write only into pytest's tmp_path.
"""

import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("FLEXDYN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)
BUILD_DIR = pathlib.Path(os.environ.get("FLEXDYN_BUILD_DIR", SOURCE_DIR / "build"))
BINARY = pathlib.Path(os.environ.get("FLEXDYN_BINARY", BUILD_DIR / "flexdyn"))
EXAMPLES = SOURCE_DIR / "examples"

# The built package first, as ctest's PYTHONPATH has it.
if str(BUILD_DIR / "python") not in sys.path:
    sys.path.insert(0, str(BUILD_DIR / "python"))


def cantilever(elements=4, analysis=None, **extra):
    """A small steel cantilever of 1 m as a model dictionary (dynamic under gravity by
    default, a few hundred explicit steps)."""
    model = {
        "title": "cantilever",
        "analysis": analysis or {"type": "dynamic", "t_end": 0.01},
        "gravity": [0, 0, -9.81],
        "sections": [
            {
                "id": "rod",
                "material": {"E": 2.1e11, "nu": 0.3, "rho": 7850},
                "shape": {"circle": {"radius": 0.01}},
            }
        ],
        "nodes": [
            {"id": "root", "position": [0, 0, 0]},
            {"id": "tip", "position": [1, 0, 0]},
        ],
        "members": [
            {"id": "rod", "section": "rod", "from": "root", "to": "tip", "elements": elements}
        ],
        "supports": [{"node": "root", "fix": "all"}],
        "output": {"vtk": False},
    }
    model.update(extra)
    return model


def run_cli(*args, check=True, cwd=None):
    """The command line `flexdyn ARGS...`: the finished process (stdout, stderr as text)."""
    process = subprocess.run(
        [str(BINARY), *map(str, args)], capture_output=True, text=True, cwd=cwd
    )
    if check and process.returncode != 0:
        raise AssertionError(
            f"flexdyn {' '.join(map(str, args))}: exit {process.returncode}\n{process.stderr}"
        )
    return process


def python_env(package_dir=None):
    """The environment of a child Python importing flexdyn from package_dir (default: the
    build's), writing no bytecode."""
    path = str(package_dir or BUILD_DIR / "python")
    return dict(os.environ, PYTHONPATH=path, PYTHONDONTWRITEBYTECODE="1")


def run_python(*args, package_dir=None, cwd=None):
    """`python3 ARGS...` in a child process: the finished process (stdout, stderr as text)."""
    return subprocess.run(
        [sys.executable, *map(str, args)],
        capture_output=True,
        text=True,
        env=python_env(package_dir),
        cwd=cwd,
    )


@pytest.fixture
def cli():
    if not BINARY.is_file():
        pytest.fail(f"no flexdyn program at {BINARY}: build it, or set FLEXDYN_BINARY")
    return run_cli
