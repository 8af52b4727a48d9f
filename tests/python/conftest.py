"""Shared fixtures of the pytest suites of the Python module (registered by python/CMakeLists.txt).

Environment (set by ctest): PYTHONPATH = the module's build folder, LGSST_SOURCE_DIR, and LGSST_PLAN /
LGSST_STL_EVAL = the programs built in the same tree (tests comparing with them skip without them).
"""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("LGSST_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PROBLEMS = SOURCE_DIR / "examples" / "problems"


def program(var):
    path = os.environ.get(var, "")
    if not path or not os.access(path, os.X_OK):
        pytest.skip(f"{var} is not set to a built program (run from ctest)")
    return path


@pytest.fixture
def lgsst_plan():
    return program("LGSST_PLAN")


@pytest.fixture
def lgsst_stl_eval():
    return program("LGSST_STL_EVAL")


def run(cmd, **kw):
    """Runs a program; invalid UTF-8 in its output reads as the module's messages do (backslashreplace)."""
    return subprocess.run(cmd, capture_output=True, text=True, errors="backslashreplace", timeout=600, **kw)
