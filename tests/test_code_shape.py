"""The shape the issue "One engine" asks of the code: small modules, short functions, and no
module reading another's private names (asserted from the source, like test_layering.py).

* A module has at most ``MAX_MODULE_LINES`` lines.
* A function has at most ``MAX_FUNCTION_LINES`` lines of code, its docstring not counted.
* ``from M import _name`` and ``M._name`` (``M`` an imported ddecont module) are refused
  across modules; importing a package-internal *module* whose name starts with ``_``
  (``ddecont._io``, ``ddecont._cache``) is allowed: those modules are the package's own.
* ``obj._attr`` (``obj`` not ``self``/``cls``) is refused where ``_attr`` is a private
  attribute that ddecont defines in another module only: one module does not reach into
  another's objects.  Private attributes of other libraries (argparse's ``_actions``) are
  not ddecont's to rename.
"""

import ast
import os

import pytest

from test_layering import ROOT, _modules

MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


def _tree(path):
    with open(path, encoding="utf-8") as fh:
        return ast.parse(fh.read())


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _is_module(dotted: str) -> bool:
    p = os.path.join(ROOT, *dotted.split("."))
    return os.path.isdir(p) or os.path.exists(p + ".py")


def _source(node, package):
    if node.level:
        base = package.split(".")[: len(package.split(".")) - node.level + 1]
        return ".".join(base + ([node.module] if node.module else []))
    return node.module or ""


def private_reads(tree, mod, package) -> list:
    """``from M import _x`` and ``M._x`` across modules, as ``"mod: M._x"`` strings."""
    bad, aliases = [], {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            src = _source(node, package)
            if not src.startswith("ddecont"):
                continue
            for a in node.names:
                if _is_module(f"{src}.{a.name}"):
                    aliases[a.asname or a.name] = f"{src}.{a.name}"
                elif _private(a.name) and src != mod:
                    bad.append(f"{mod}: {src}.{a.name}")
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("ddecont") and a.asname:
                    aliases[a.asname] = a.name
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and node.value.id in aliases and _private(node.attr)):
            bad.append(f"{mod}: {aliases[node.value.id]}.{node.attr}")
    return bad


def _code_lines(fn) -> int:
    n = fn.end_lineno - fn.lineno + 1
    body = fn.body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None),
                                                             ast.Constant) \
            and isinstance(body[0].value.value, str):
        n -= body[0].end_lineno - body[0].lineno + 1
    return n


def test_modules_are_small():
    big = []
    for mod, _, path in _modules():
        with open(path, encoding="utf-8") as fh:
            n = len(fh.read().splitlines())
        if n > MAX_MODULE_LINES:
            big.append(f"{mod}: {n} lines")
    assert big == []


def test_functions_are_short():
    long = []
    for mod, _, path in _modules():
        for node in ast.walk(_tree(path)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = _code_lines(node)
                if n > MAX_FUNCTION_LINES:
                    long.append(f"{mod}.{node.name}: {n} lines")
    assert long == []


def _private_definitions(tree) -> set:
    """Private names a module defines: functions, classes, ``self._x``/``obj._x``
    assignments and class-level attributes."""
    own = set()
    for n in ast.walk(tree):
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            own.add(n.name)
        elif isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store):
            own.add(n.attr)
        elif isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) \
                and n.value.id in ("self", "cls"):
            own.add(n.attr)
        elif isinstance(n, ast.Assign):
            own.update(t.id for t in n.targets if isinstance(t, ast.Name))
        elif isinstance(n, ast.Constant) and isinstance(n.value, str) and _private(n.value):
            own.add(n.value)  # d["_f"] = ... in __dict__ stores
    return {x for x in own if _private(x)}


def private_attribute_reads(trees: dict) -> list:
    """``obj._attr`` reads of private attributes that ddecont defines only elsewhere."""
    own = {mod: _private_definitions(t) for mod, t in trees.items()}
    everywhere = set().union(*own.values())
    bad = []
    for mod, tree in trees.items():
        for n in ast.walk(tree):
            if (isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Load)
                    and _private(n.attr) and n.attr in everywhere and n.attr not in own[mod]
                    and not (isinstance(n.value, ast.Name) and n.value.id in ("self", "cls"))):
                bad.append(f"{mod}: {ast.unparse(n)}")
    return bad


def test_no_module_reads_another_modules_private_attributes():
    trees = {mod: _tree(path) for mod, _, path in _modules()}
    assert private_attribute_reads(trees) == []


def test_the_private_attribute_checker():
    trees = {"a": ast.parse("class C:\n    def __init__(self):\n        self._x = 1\n"),
             "b": ast.parse("def f(c):\n    return c._x + c._y\n")}
    assert private_attribute_reads(trees) == ["b: c._x"]   # _y is no one's in ddecont


def test_no_module_reads_another_modules_private_names():
    bad = []
    for mod, package, path in _modules():
        bad += private_reads(_tree(path), mod, package)
    assert bad == []


@pytest.mark.parametrize("src, expect", [
    ("from .unstable import _count\n", ["ddecont.roots.locate: ddecont.roots.unstable._count"]),
    ("from . import unstable as u\nu._count(1)\n",
     ["ddecont.roots.locate: ddecont.roots.unstable._count"]),
    ("from .unstable import count_unstable\n", []),
    ("from .. import _io\n", []),
])
def test_the_private_name_checker(src, expect):
    """The checker itself, on small sources placed in ``ddecont.roots.locate``."""
    assert private_reads(ast.parse(src), "ddecont.roots.locate", "ddecont.roots") == expect


def test_the_function_length_excludes_the_docstring():
    fn = ast.parse('def f():\n    """one\n    two"""\n    return 1\n').body[0]
    assert _code_lines(fn) == 2
