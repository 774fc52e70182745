"""The stub (hvrs/_hvrs.pyi) describes the module as it is."""

import ast
import inspect
from pathlib import Path

import hvrs
from hvrs import _hvrs

STUB = ast.parse((Path(hvrs.__file__).parent / "_hvrs.pyi").read_text())


def params(node):
    a = node.args
    return [p.arg for p in a.posonlyargs + a.args] + ["*"] * bool(a.kwonlyargs) + [p.arg for p in a.kwonlyargs]


def runtime_params(f):
    out, star = [], False
    for p in inspect.signature(f).parameters.values():
        if p.kind is p.KEYWORD_ONLY and not star:
            out.append("*")
            star = True
        out.append(p.name)
    return out


def test_every_function_has_its_runtime_signature_and_a_docstring():
    functions = [n for n in STUB.body if isinstance(n, ast.FunctionDef)]
    assert {f.name for f in functions} == {"evaluate", "run", "schema"}
    for f in functions:
        assert params(f) == runtime_params(getattr(_hvrs, f.name)), f.name
        assert ast.get_docstring(f), f.name
        assert getattr(_hvrs, f.name).__doc__, f.name


def test_every_default_is_the_runtime_s():
    for f in (n for n in STUB.body if isinstance(n, ast.FunctionDef)):
        a = f.args
        stubbed = dict(zip([p.arg for p in a.kwonlyargs], [ast.literal_eval(d) for d in a.kw_defaults]))
        plain = a.posonlyargs + a.args
        stubbed.update(zip([p.arg for p in plain[len(plain) - len(a.defaults):]], [ast.literal_eval(d) for d in a.defaults]))
        runtime = {
            p.name: p.default
            for p in inspect.signature(getattr(_hvrs, f.name)).parameters.values()
            if p.default is not p.empty
        }
        assert stubbed == runtime, f.name


def test_the_class_s_members_exist_and_are_documented():
    (cls,) = [n for n in STUB.body if isinstance(n, ast.ClassDef) and n.name == "SearchProblem"]
    for m in cls.body:
        if isinstance(m, ast.FunctionDef) and not m.name.startswith("__"):
            assert hasattr(_hvrs.SearchProblem, m.name), m.name
            assert ast.get_docstring(m), m.name
    stubbed = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)}
    public = {n for n in dir(_hvrs.SearchProblem) if not n.startswith("_")}
    assert public <= stubbed, public - stubbed
    assert issubclass(hvrs.StudyError, ValueError)
    assert set(hvrs.__all__) == {"VARIABLES", "SearchProblem", "StudyError", "__version__", "evaluate", "run", "schema"}
