"""The stubs (`liesys/_liesys.pyi`) name exactly the public API, and every
public object has a docstring."""

import ast
import pathlib

import liesys
import liesys._liesys as ext

STUBS = pathlib.Path(liesys.__file__).with_name("_liesys.pyi")


def stub_api():
    tree = ast.parse(STUBS.read_text())
    api = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            api[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")
            }
        elif isinstance(node, ast.FunctionDef):
            api[node.name] = None
    return api


def test_stubs_match_the_module():
    api = stub_api()
    runtime = {n for n in dir(ext) if not n.startswith("_")}
    assert set(api) == runtime
    assert set(liesys.__all__) == runtime
    for name, members in api.items():
        obj = getattr(ext, name)
        if members is None or issubclass(obj, Exception):
            continue
        public = {n for n in dir(obj) if not n.startswith("_")}
        assert members == public, name


def test_everything_public_has_a_docstring():
    for name in liesys.__all__:
        obj = getattr(liesys, name)
        assert obj.__doc__, name
        if isinstance(obj, type) and not issubclass(obj, Exception):
            for m in dir(obj):
                if not m.startswith("_"):
                    assert getattr(obj, m).__doc__, f"{name}.{m}"
