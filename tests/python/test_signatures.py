"""The type stubs and docstrings cannot drift from the functions: every function of the
native module has the parameters of its stub (names, order, defaults), and every
public function's docstring names every keyword it takes."""

import ast
import inspect

import pytest

import cablestab
from cablestab import _core, sweep
from conftest import ROOT

STUBS = ROOT / "python/cablestab/_core.pyi"


def stub_functions():
    """`name -> ast.FunctionDef` of the stub's module-level functions and Robot's methods."""
    tree = ast.parse(STUBS.read_text())
    found = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            found[node.name] = node
        if isinstance(node, ast.ClassDef) and node.name == "Robot":
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
                    found[f"Robot.{item.name}"] = item
    return found


def stub_parameters(node):
    """(name, default or inspect.Parameter.empty) of a stub's parameters, `self` left out."""
    args = node.args
    positional = args.posonlyargs + args.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(args.defaults)) + [
        ast.literal_eval(d) for d in args.defaults
    ]
    out = [(a.arg, d) for a, d in zip(positional, defaults) if a.arg != "self"]
    for a, d in zip(args.kwonlyargs, args.kw_defaults):
        out.append((a.arg, inspect.Parameter.empty if d is None else ast.literal_eval(d)))
    return out


def real_parameters(function):
    parameters = inspect.signature(function).parameters.values()
    return [(p.name, p.default) for p in parameters if p.name != "self"]


def test_every_native_function_has_a_stub_and_the_stub_its_signature():
    stubs = stub_functions()
    natives = [n for n in dir(_core) if inspect.isbuiltin(getattr(_core, n))]
    assert sorted(n for n in stubs if "." not in n) == sorted(natives)
    for name, node in stubs.items():
        owner, _, attribute = name.rpartition(".")
        function = getattr(getattr(_core, owner) if owner else _core, attribute)
        assert stub_parameters(node) == real_parameters(function), name


def test_the_robot_constructor_matches_its_stub():
    tree = ast.parse(STUBS.read_text())
    robot = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Robot")
    init = next(n for n in robot.body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    assert [a.arg for a in init.args.args[1:]] == ["spec"] and init.args.kwarg.arg == "fields"
    signature = inspect.signature(cablestab.Robot)
    assert list(signature.parameters) == ["spec", "fields"]
    assert signature.parameters["fields"].kind == inspect.Parameter.VAR_KEYWORD


PUBLIC = [getattr(cablestab, n) for n in cablestab.__all__ if inspect.isfunction(getattr(cablestab, n))]
PUBLIC += [sweep.load_spec, sweep.run_serial, sweep.run_on, sweep.run_distributed, sweep.summarise]


@pytest.mark.parametrize("function", PUBLIC, ids=lambda f: f.__name__)
def test_docstrings_name_every_keyword(function):
    doc = inspect.getdoc(function)
    assert doc, function.__name__
    for name in inspect.signature(function).parameters:
        assert name in doc, f"{function.__name__}: {name}"
