"""lgsst.pyi (installed next to the module) describes exactly the module's public names, and every
function, class, method and property has a docstring."""

import ast
import inspect
import pathlib

import lgsst


def stub_tree():
    path = pathlib.Path(lgsst.__file__).with_name("lgsst.pyi")
    assert path.exists(), "the stubs are next to the module"
    return ast.parse(path.read_text())


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_stubs_name_every_public_name():
    tree = stub_tree()
    top = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert top == public(dir(lgsst)) - {"annotations"}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name in ("Result", "Monitor"):
            members = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
            assert public(members) == public(dir(getattr(lgsst, node.name))) - public(dir(object)), node.name


def test_docstrings_everywhere():
    for name in public(dir(lgsst)):
        obj = getattr(lgsst, name)
        if name == "__version__" or isinstance(obj, str):
            continue
        assert inspect.getdoc(obj), name
        if inspect.isclass(obj) and obj.__module__ == "lgsst" and not issubclass(obj, Exception):
            for member in public(vars(obj)):
                assert inspect.getdoc(getattr(obj, member)), f"{name}.{member}"
