"""The type stubs: installed beside the module with py.typed, importable, and the module's API exactly."""

import ast
import inspect
from pathlib import Path

import modalkin
from modalkin import _modalkin

STUB = Path(_modalkin.__file__).with_name("_modalkin.pyi")


def public(names):
    return {n for n in names if not n.startswith("_")}


def stub_tree():
    return ast.parse(STUB.read_text(), filename=str(STUB))


def runtime_signatures(obj):
    """Parameter names of each overload, from the signature lines nanobind writes into __doc__."""
    doc = getattr(obj, "__doc__", None) or ""
    name = getattr(obj, "__name__", "")
    out = []
    for line in doc.splitlines():
        if line.startswith(name + "(") and ") -> " in line:
            tree = ast.parse("def " + line + ": ...")
            out.append(parameter_names(tree.body[0]))
    return out


def parameter_names(fn):
    a = fn.args
    return [p.arg for p in a.posonlyargs + a.args] + ["*"] + [p.arg for p in a.kwonlyargs]


def test_stub_and_marker_are_installed():
    assert STUB.is_file()
    assert STUB.with_name("py.typed").is_file()


def test_stub_imports():
    # A stub names classes before they are defined, as type checkers allow: annotations are not
    # evaluated (PEP 563), everything else runs, its own imports included.
    namespace = {}
    exec(compile("from __future__ import annotations\n" + STUB.read_text(), str(STUB), "exec"), namespace)
    assert isinstance(namespace["Arm"], type) and callable(namespace["solve_position"])


def test_stub_names_are_the_modules():
    tree = stub_tree()
    stub_names = {node.name for node in tree.body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    assert stub_names == public(dir(_modalkin))
    # The package re-exports all of it.
    assert set(modalkin.__all__) == stub_names


def test_stub_classes_have_the_modules_members():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef):
            continue
        runtime = getattr(_modalkin, node.name)
        members = set()
        for item in node.body:
            if isinstance(item, ast.FunctionDef):
                members.add(item.name)
            elif isinstance(item, ast.Assign):
                members.update(t.id for t in item.targets if isinstance(t, ast.Name))
            elif isinstance(item, ast.AnnAssign):
                members.add(item.target.id)
        expected = {n for n in vars(runtime) if not n.startswith("_")}
        assert public(members) == expected, node.name


def test_stub_signatures_are_the_modules():
    checked = 0
    for node in stub_tree().body:
        scopes = [(node, _modalkin)] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef):
            runtime_class = getattr(_modalkin, node.name)
            scopes = [(item, runtime_class) for item in node.body if isinstance(item, ast.FunctionDef)]
        for fn, owner in scopes:
            runtime = inspect.getattr_static(owner, fn.name)
            if isinstance(runtime, property) or fn.name.startswith("__") and fn.name != "__init__":
                continue
            signatures = runtime_signatures(getattr(owner, fn.name))
            assert parameter_names(fn) in signatures, (fn.name, parameter_names(fn), signatures)
            checked += 1
    assert checked > 30
