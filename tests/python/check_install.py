"""Packaging check of the Python module (ctest python:install): `cmake --install --component python`
into a scratch prefix puts lgsst and its stubs in LGSST_PYTHON_INSTALL_DIR, and the interpreter imports
the installed module from there. Exit 77 (skipped) when the install folder is absolute (not relocatable)."""

import argparse
import os
import pathlib
import shutil
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--cmake", required=True)
parser.add_argument("--build-dir", required=True)
parser.add_argument("--prefix", required=True)
parser.add_argument("--dir", required=True, help="LGSST_PYTHON_INSTALL_DIR")
args = parser.parse_args()

if os.path.isabs(args.dir):
    print(f"LGSST_PYTHON_INSTALL_DIR {args.dir} is absolute: not installed into a scratch prefix")
    sys.exit(77)
prefix = pathlib.Path(args.prefix)
shutil.rmtree(prefix, ignore_errors=True)
subprocess.run([args.cmake, "--install", args.build_dir, "--prefix", str(prefix), "--component", "python"],
               check=True)
target = prefix / args.dir
installed = sorted(p.name for p in target.iterdir())
modules = [n for n in installed if n.startswith("lgsst.") and n.endswith(".so")]
assert len(modules) == 1 and "lgsst.pyi" in installed, installed

env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
env["PYTHONPATH"] = str(target)
probe = ("import lgsst, os; print(os.path.dirname(lgsst.__file__)); "
         "print(lgsst.parse('eventually[0:1] x >= 1', ['x']))")
out = subprocess.run([sys.executable, "-c", probe], env=env, cwd=str(prefix), check=True,
                     capture_output=True, text=True).stdout.splitlines()
assert pathlib.Path(out[0]).resolve() == target.resolve(), out
assert out[1] == "F[0,1](x >= 1)", out
print(f"installed {modules[0]} and lgsst.pyi into {target}; import from there works")
