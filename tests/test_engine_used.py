"""Every public function and class of the engine is used by the package or documented.

The engine is ``roots/``, ``continuation/``, ``bifurcation/``, ``periodic/`` and
``verify.py``.  A public name (top-level ``def``/``class`` without a leading
underscore, in the module's ``__all__`` where it has one, in a module whose name has
none) is *used* when a module of ``ddecont``
other than its own refers to it: imports it (from its module, or from a package that
re-exports it) and names it, or names it as an attribute of its imported module.  A
package ``__init__`` that only re-exports it does not count.  Every name not used
must be documented API: listed in ``docs/api.rst`` (``:members:`` of an
``automodule`` of its module, or in the ``__all__`` of a module given there without
a ``:members:`` list).  Issue 10: "Delete the dead code and the engine functions
that nothing uses, or use them."
"""

import ast
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PKG = os.path.join(ROOT, "ddecont")
ENGINE = ("roots", "continuation", "bifurcation", "periodic", "verify.py")


def _modules():
    """``{dotted name: path}`` of every module of ddecont."""
    out = {}
    for d, _, files in os.walk(PKG):
        for f in files:
            if f.endswith(".py"):
                rel = os.path.relpath(os.path.join(d, f), ROOT)[:-3].replace(os.sep, ".")
                out[rel[:-len(".__init__")] if rel.endswith(".__init__") else rel] = \
                    os.path.join(d, f)
    return out


def _resolve(mod, path, node):
    """The dotted module of an ``ImportFrom`` in module ``mod``."""
    if node.level == 0:
        return node.module
    pkg = mod.split(".") if path.endswith("__init__.py") else mod.split(".")[:-1]
    base = pkg[:len(pkg) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _all(tree):
    """The module's ``__all__`` (None without one)."""
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__"
                                                for t in node.targets):
            return [ast.literal_eval(e) for e in node.value.elts]
    return None


def _public(tree):
    """Top-level functions and classes without a leading underscore, and in ``__all__``
    where the module has one (a name left out of ``__all__`` is the module's own)."""
    names = [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))
             and not n.name.startswith("_")]
    listed = _all(tree)
    return names if listed is None else [n for n in names if n in listed]


def engine_names():
    """``[(module, name)]`` of the engine's public functions and classes."""
    out = []
    for mod, path in sorted(_modules().items()):
        parts = mod.split(".")
        rel = "/".join(parts[1:]) + (".py" if mod.count(".") else "")
        if not (rel.startswith(ENGINE[:-1]) or rel == "verify.py") or \
                path.endswith("__init__.py") or parts[-1].startswith("_"):
            continue
        with open(path, encoding="utf-8") as fh:
            out += [(mod, n) for n in _public(ast.parse(fh.read()))]
    return out


def _uses(mods, trees, reexports):
    """``{(module, name)}`` referred to from another (non-``__init__``) module."""
    used = set()
    for mod, path in mods.items():
        if path.endswith("__init__.py"):
            continue
        tree = trees[mod]
        bound, modules = {}, {}  # local name -> (module, name); local name -> module
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                src = _resolve(mod, path, node)
                for a in node.names:
                    local = a.asname or a.name
                    if f"{src}.{a.name}" in mods:
                        modules[local] = f"{src}.{a.name}"
                    bound[local] = reexports.get((src, a.name), (src, a.name))
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.asname:
                        modules[a.asname] = a.name
        here = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and node.id in bound:
                here.add(bound[node.id])
            elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and \
                    node.value.id in modules:
                src = modules[node.value.id]
                here.add(reexports.get((src, node.attr), (src, node.attr)))
        used |= {u for u in here if u[0] != mod}
    return used


def _reexports(mods, trees):
    """``{(package or module, name): (defining module, name)}`` for names imported into a
    module (so that ``from ..roots import count_unstable`` resolves to its definition)."""
    out = {}
    for _ in range(3):  # chains: a package re-exporting a re-export
        for mod, path in mods.items():
            for node in ast.walk(trees[mod]):
                if isinstance(node, ast.ImportFrom):
                    src = _resolve(mod, path, node)
                    for a in node.names:
                        tgt = out.get((src, a.name), (src, a.name))
                        out[(mod, a.asname or a.name)] = tgt
    return out


def unused():
    """The engine's public names that nothing in ddecont outside their module uses."""
    mods = _modules()
    trees = {}
    for m, p in mods.items():
        with open(p, encoding="utf-8") as fh:
            trees[m] = ast.parse(fh.read())
    used = _uses(mods, trees, _reexports(mods, trees))
    return [(m, n) for m, n in engine_names() if (m, n) not in used]


def documented():
    """``{(module, name)}`` of docs/api.rst (see the module docstring)."""
    with open(os.path.join(ROOT, "docs", "api.rst"), encoding="utf-8") as fh:
        text = fh.read()
    mods = _modules()
    out = set()
    for m in re.finditer(r"^\.\. automodule:: (\S+)\n((?:   .*\n|\s*\n)*)", text, re.M):
        mod, opts = m.group(1), m.group(2)
        members = re.search(r":members:(.*(?:\n {10,}.*)*)", opts)
        if members and members.group(1).strip():
            names = re.split(r"[,\s]+", members.group(1).strip())
        elif mod in mods:
            with open(mods[mod], encoding="utf-8") as fh:
                tree = ast.parse(fh.read())
            names = _all(tree) or _public(tree)
        else:
            names = []
        out |= {(mod, n) for n in names if n}
    return out


def test_the_scan_sees_uses_and_the_lists_are_sane():
    names = engine_names()
    assert ("ddecont.bifurcation.start", "find_starts") in names
    assert not any(n.startswith("_") for _, n in names)
    left = unused()
    # called from models/curves.py, models/points.py and bifurcation/curve_search.py
    for used in (("ddecont.bifurcation.start", "find_starts"),
                 ("ddecont.roots.one_delay", "characteristic_hopf_points"),
                 ("ddecont.bifurcation.sides", "side_offsets"),
                 ("ddecont.bifurcation.detection", "zero_hopf"),
                 ("ddecont.roots.unstable", "count_unstable")):
        assert used in names and used not in left, used


def test_every_engine_name_is_used_or_documented():
    missing = sorted(set(unused()) - documented())
    assert not missing, ("engine names that nothing in ddecont uses outside their module and "
                         "docs/api.rst does not list (use them, delete them, or document "
                         "them): " + ", ".join(f"{m}.{n}" for m, n in missing))
