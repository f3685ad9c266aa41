"""Load generated numpy code and pre-check cached expression strings, without eval of untrusted text.

The derivation cache (:mod:`ddecont._cache`) holds, besides the sympy
expressions as strings, numpy source generated from them
(:func:`ddecont.symbolic.codegen.numpy_source`).  That source comes from a
file that someone else may have written, so before it is compiled it is parsed
with :mod:`ast` and accepted only if every node is on a whitelist:

* the module holds only ``def NAME(arg, ...):`` of the expected names, each
  with the expected number of plain positional arguments (no defaults,
  decorators, annotations, ``*args`` or keywords);
* a body is assignments ``name = <expr>`` to plain local names, then one
  ``return <expr>``;
* an expression is a number (int, float, complex), a name (an argument, an
  earlier local, or one of :data:`CONSTANTS`), ``+ - * / **`` and unary ``+ -``
  (an exponent must be a numeric constant of modulus at most 1024; with
  ``argument_exponents`` it may also be an expression that depends on an
  argument, for callers whose arguments are always floats, complex numbers
  or arrays: then no exponent can make Python compute a huge integer),
  or a call ``f(<expr>, ...)`` of a function in :data:`FUNCTIONS` (bound here
  to numpy) with positional arguments only; with ``lists`` the returned value
  may be a (nested) list of such expressions.

No attribute access, subscript, string, comprehension, lambda or other
statement can appear, so ``__import__('os')`` or ``().__class__`` is refused
before anything runs.  Accepted code is executed with a globals dict holding
only the whitelisted numpy functions and ``__builtins__ = {}``.

:func:`check_expression_text` applies the same expression rules to the
cached sympy strings (names, numbers, arithmetic, whitelisted calls) as a
cheap eager check; the expressions themselves are built only by the safe
grammar parser :func:`ddecont.symbolic.grammar.parse_expression_safe`.
"""

from __future__ import annotations

import ast
import gc
import re
from contextlib import contextmanager
from typing import Callable, Mapping

import numpy as np

__all__ = ["GeneratedCodeError", "FUNCTIONS", "CONSTANTS", "load_numpy_functions",
           "load_mpmath_functions", "MP_FUNCTION_NAMES",
           "check_expression_text"]

#: Functions generated code may call, and the numpy function each name is bound to.
FUNCTIONS: dict[str, Callable] = {
    name: getattr(np, name) for name in (
        "exp", "log", "sqrt", "sin", "cos", "tan", "sinh", "cosh", "tanh", "arcsin", "arccos",
        "arctan", "arctan2", "arcsinh", "arccosh", "arctanh", "conjugate", "real", "imag",
        "absolute", "sign", "log2", "log10", "expm1", "log1p", "hypot")}
FUNCTIONS["abs"] = np.abs
#: Names of constants generated code may read.
CONSTANTS: dict[str, float] = {"pi": float(np.pi), "e": float(np.e)}

#: Function names allowed in cached *sympy* expression strings (what ``str(expr)`` prints).
SYMPY_FUNCTIONS = frozenset({"exp", "log", "sqrt", "sin", "cos", "tan", "sinh", "cosh", "tanh",
                             "asin", "acos", "atan", "atan2", "asinh", "acosh", "atanh", "Abs",
                             "re", "im", "conjugate", "sign"})
SYMPY_CONSTANTS = frozenset({"I", "pi", "E"})

_BINOPS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
_UNOPS = (ast.USub, ast.UAdd)
#: Longest generated module accepted (characters).
MAX_SOURCE = 4_000_000
#: Largest exponent modulus accepted (bounds the work of ``x**k``).
MAX_EXPONENT = 1024


class GeneratedCodeError(ValueError):
    """Cached generated code or an expression string is not of the accepted form."""


def _check_exponent(node, where: str) -> None:
    """An exponent is a numeric constant (``2``, ``-1``, ``3/2``) of modulus <= MAX_EXPONENT."""
    def value(n):
        if isinstance(n, ast.Constant) and type(n.value) in (int, float):
            return n.value
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, _UNOPS):
            v = value(n.operand)
            return -v if isinstance(n.op, ast.USub) else v
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == "mpf":
            _check_mpf(n, where)  # mpmath code: mpf(k) or mpf((sign, man, exp, bits))
            a = n.args[0]
            if _int_constant(a) is not None:
                return _int_constant(a)
            sign, man, exp, _ = (_int_constant(e) for e in a.elts)
            if man.bit_length() + exp > 12:
                raise GeneratedCodeError(f"{where}: exponent larger than {MAX_EXPONENT}")
            return (-1) ** sign * man * 2.0 ** exp if exp > -1100 else 0.0
        if isinstance(n, ast.BinOp) and isinstance(n.op, ast.Div):
            num, den = value(n.left), value(n.right)
            if den == 0:
                raise GeneratedCodeError(f"{where}: division by zero in an exponent")
            return num / den
        raise GeneratedCodeError(f"{where}: exponents must be numeric constants")
    if abs(value(node)) > MAX_EXPONENT:
        raise GeneratedCodeError(f"{where}: exponent larger than {MAX_EXPONENT}")


def _depends_on(node, tainted) -> bool:
    return any(isinstance(n, ast.Name) and n.id in tainted for n in ast.walk(node))


def _list_leaves(node) -> list:
    """The expressions of a (nested) list display ``[[a, b], [], c]``, or ``[node]``."""
    out, stack = [], [node]
    while stack:
        n = stack.pop()
        if isinstance(n, ast.List) and isinstance(n.ctx, ast.Load):
            stack.extend(n.elts)
        else:
            out.append(n)
    return out


def _check_expr(node, names: frozenset, funcs, where: str, tainted=frozenset()) -> None:
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, ast.Constant):
            if type(n.value) not in (int, float, complex):
                raise GeneratedCodeError(f"{where}: constant {n.value!r} is not a number")
        elif isinstance(n, ast.Name):
            if not isinstance(n.ctx, ast.Load) or n.id not in names:
                raise GeneratedCodeError(f"{where}: name {n.id!r} is not allowed")
        elif isinstance(n, ast.BinOp):
            if not isinstance(n.op, _BINOPS):
                raise GeneratedCodeError(f"{where}: operator {type(n.op).__name__} not allowed")
            if isinstance(n.op, ast.Pow):
                if tainted and _depends_on(n.right, tainted):
                    stack.extend((n.left, n.right))
                else:
                    _check_exponent(n.right, where)
                    stack.append(n.left)
            else:
                stack.extend((n.left, n.right))
        elif isinstance(n, ast.UnaryOp):
            if not isinstance(n.op, _UNOPS):
                raise GeneratedCodeError(f"{where}: operator {type(n.op).__name__} not allowed")
            stack.append(n.operand)
        elif isinstance(n, ast.Call) and "mpf" in funcs and isinstance(n.func, ast.Name) \
                and n.func.id == "mpf":
            _check_mpf(n, where)  # a number: nothing below it to check
        elif isinstance(n, ast.Call):
            if not isinstance(n.func, ast.Name) or n.func.id not in funcs or n.keywords:
                raise GeneratedCodeError(f"{where}: call {ast.dump(n.func)[:60]} not allowed")
            if any(isinstance(a, ast.Starred) for a in n.args):
                raise GeneratedCodeError(f"{where}: starred argument not allowed")
            stack.extend(n.args)
        else:
            raise GeneratedCodeError(f"{where}: {type(n).__name__} not allowed")


def _int_constant(n):
    """The int of ``5`` or ``-5`` (a constant), else ``None``."""
    if isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.USub):
        v = _int_constant(n.operand)
        return None if v is None else -v
    return n.value if isinstance(n, ast.Constant) and type(n.value) is int else None


def _check_mpf(n, where: str) -> None:
    """``mpf(k)`` (an int) or ``mpf((sign, mantissa, exponent, bits))`` as sympy's mpmath
    printer writes a number: a well-formed raw mpmath value of bounded size."""
    if n.keywords or len(n.args) != 1:
        raise GeneratedCodeError(f"{where}: malformed mpf(...)")
    a = n.args[0]
    if _int_constant(a) is not None:
        return
    if isinstance(a, ast.Tuple) and len(a.elts) == 4:
        sign, man, exp, bc = (_int_constant(e) for e in a.elts)
        if (sign in (0, 1) and man is not None and man > 0 and bc == man.bit_length()
                and bc <= 100_000 and exp is not None and abs(exp) <= 10**6):
            return
    raise GeneratedCodeError(f"{where}: malformed mpf(...)")


def _check_function(fn, nargs: int, argument_exponents: bool = False,
                    lists: bool = False, funcs=None, consts=None) -> None:
    where = f"function {fn.name!r}"
    funcs = FUNCTIONS if funcs is None else funcs
    consts = CONSTANTS if consts is None else consts
    a = fn.args
    if (fn.decorator_list or fn.returns is not None or a.vararg or a.kwarg or a.kwonlyargs
            or a.defaults or a.kw_defaults or getattr(a, "posonlyargs", []) or
            getattr(fn, "type_params", [])):
        raise GeneratedCodeError(f"{where}: only plain positional arguments are allowed")
    args = [x.arg for x in a.args]
    if len(args) != nargs or any(x.annotation is not None for x in a.args):
        raise GeneratedCodeError(f"{where}: expected {nargs} plain arguments, got {args}")
    if len(set(args)) != len(args) or set(args) & (set(funcs) | set(consts)):
        raise GeneratedCodeError(f"{where}: bad argument names {args}")
    names = set(args) | set(consts)
    tainted = set(args) if argument_exponents else set()  # values derived from an argument
    body = fn.body
    if not body or not isinstance(body[-1], ast.Return) or body[-1].value is None:
        raise GeneratedCodeError(f"{where}: must end with 'return <expression>'")
    for st in body[:-1]:
        if not (isinstance(st, ast.Assign) and len(st.targets) == 1
                and isinstance(st.targets[0], ast.Name)):
            raise GeneratedCodeError(f"{where}: only 'name = <expression>' statements allowed")
        tgt = st.targets[0].id
        if tgt in funcs or tgt in consts or tgt.startswith("__"):
            raise GeneratedCodeError(f"{where}: assignment to {tgt!r} not allowed")
        _check_expr(st.value, frozenset(names), funcs, where, frozenset(tainted))
        names.add(tgt)
        if tainted and _depends_on(st.value, tainted):
            tainted.add(tgt)
        else:
            tainted.discard(tgt)
    value = body[-1].value
    for leaf in (_list_leaves(value) if lists else [value]):
        _check_expr(leaf, frozenset(names), funcs, where, frozenset(tainted))


class LazyFunction:
    """One generated function whose validation and compilation wait for :meth:`load`.

    ``load()`` returns the function, or raises :class:`GeneratedCodeError` (nothing
    of a refused text is executed)."""

    def __init__(self, source: str, name: str, nargs: int, argument_exponents: bool):
        self._source, self.name, self._nargs = source, name, nargs
        self._argument_exponents, self._fn = argument_exponents, None

    def load(self) -> Callable:
        if self._fn is None:
            self._fn = load_numpy_functions(self._source, {self.name: self._nargs},
                                            argument_exponents=self._argument_exponents
                                            )[self.name]
        return self._fn


_DEF = re.compile(r"(?m)^(?=def )")
_DEF_NAME = re.compile(r"def ([A-Za-z_][A-Za-z0-9_]*)\(")


def load_numpy_functions(source: str, expected: Mapping[str, int], *,
                         argument_exponents: bool = False, lazy=(),
                         lists: bool = False, _dialect=None) -> dict[str, Callable]:
    """Validate generated numpy ``source`` and return its functions.

    Parameters
    ----------
    source : str
        A module of ``def`` statements (see the module docstring for the form).
    expected : mapping
        ``{function name: number of arguments}``; the module must define
        exactly these.
    argument_exponents : bool
        Accept exponents that depend on an argument (``x**n``); only for
        callers that pass floats, complex numbers or arrays.
    lazy : collection of str
        Names returned as :class:`LazyFunction` (validated and compiled on
        first :meth:`~LazyFunction.load`): the module is cut at its top-level
        ``def`` lines, and each piece is checked on its own when loaded.
    lists : bool
        Accept a returned value that is a (nested) list of expressions
        (``return [[a, b], [], [c]]``, as :func:`sympy.lambdify` prints a list);
        not with ``lazy``.

    Raises
    ------
    GeneratedCodeError
        If the source is not of the accepted form (nothing is executed then).
    """
    lazy = set(lazy) & set(expected)
    if lazy and lists:
        raise ValueError("lists and lazy do not combine")
    if lazy:
        if not isinstance(source, str) or len(source) > MAX_SOURCE:
            raise GeneratedCodeError("generated code is not a string of acceptable size")
        pieces, late = [], {}
        for piece in _DEF.split(source):
            m = _DEF_NAME.match(piece)
            if m and m.group(1) in lazy and m.group(1) not in late:
                late[m.group(1)] = LazyFunction(piece, m.group(1), expected[m.group(1)],
                                                argument_exponents)
            else:
                pieces.append(piece)  # checked below with the eager functions
        if set(late) != lazy:
            raise GeneratedCodeError(f"generated code lacks functions {sorted(lazy - set(late))}")
        out = load_numpy_functions("".join(pieces), {k: v for k, v in expected.items()
                                                      if k not in lazy},
                                   argument_exponents=argument_exponents)
        return {**out, **late}
    with _no_gc():  # building many AST nodes: the cyclic collector would only slow it down
        tree = _parse(source, "exec", MAX_SOURCE, "generated code")
        seen = {}
        for node in tree.body:
            if not isinstance(node, ast.FunctionDef):
                raise GeneratedCodeError(f"top-level {type(node).__name__} not allowed")
            if node.name not in expected or node.name in seen:
                raise GeneratedCodeError(f"unexpected or repeated function {node.name!r}")
            _check_function(node, expected[node.name], argument_exponents, lists,
                            *(_dialect or (None, None)))
            seen[node.name] = node
        missing = set(expected) - set(seen)
        if missing:
            raise GeneratedCodeError(f"generated code lacks functions {sorted(missing)}")
        del tree, seen
        # the validated text itself is compiled (parsing is deterministic: the same tree),
        # which is faster than compiling the Python-level tree back
        code = compile(source, "<ddecont generated>", "exec", dont_inherit=True)
    funcs, consts = _dialect or (FUNCTIONS, CONSTANTS)
    namespace = {"__builtins__": {}, **funcs, **consts}
    exec(code, namespace)  # validated above
    return {name: namespace[name] for name in expected}


#: Function names of sympy's mpmath printer that generated mpmath code may call, and the
#: mpmath name each is bound to (as :func:`sympy.lambdify` binds them; ``abs`` is Python's).
MP_FUNCTION_NAMES = {**{n: n for n in (
    "exp", "log", "sqrt", "sin", "cos", "tan", "sinh", "cosh", "tanh", "asin", "acos", "atan",
    "atan2", "asinh", "acosh", "atanh", "re", "im", "sign", "log10", "expm1", "log1p",
    "hypot", "fabs", "mpf")}, "conjugate": "conj"}


def load_mpmath_functions(source: str, expected: Mapping[str, int], *,
                          lists: bool = False) -> dict[str, Callable]:
    """:func:`load_numpy_functions` for source printed by sympy's mpmath printer
    (``lambdify(..., "mpmath")``): the names of :data:`MP_FUNCTION_NAMES` are bound to
    mpmath, ``pi`` and ``e`` to mpmath's constants, and a number may be written
    ``mpf(k)`` or ``mpf((sign, mantissa, exponent, bits))`` (checked: a bounded, well-formed
    value).  Every argument must be an mpmath number (exponents may depend on them).
    """
    import builtins

    import mpmath

    funcs = {n: getattr(mpmath, m) for n, m in MP_FUNCTION_NAMES.items()}
    funcs["abs"] = builtins.abs
    consts = {"pi": mpmath.pi, "e": mpmath.e}
    return load_numpy_functions(source, expected, argument_exponents=True, lists=lists,
                                _dialect=(funcs, consts))


@contextmanager
def _no_gc():
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _parse(text, mode: str, max_length: int, what: str):
    """``ast.parse(text, mode)`` of a bounded string (parsing executes nothing)."""
    if not isinstance(text, str) or len(text) > max_length:
        raise GeneratedCodeError(f"{what} is not a string of acceptable size")
    try:
        return ast.parse(text, mode=mode)
    except (SyntaxError, ValueError, MemoryError, RecursionError) as exc:
        raise GeneratedCodeError(f"{what} does not parse: {exc}") from None


def check_expression_text(text: str, symbols, *, max_length: int = 2_000_000,
                          symbolic_exponents: bool = False) -> None:
    """Eager structural check of a cached sympy expression string (nothing is evaluated).

    Accepts numbers, the names in ``symbols`` and :data:`SYMPY_CONSTANTS`,
    arithmetic and calls of :data:`SYMPY_FUNCTIONS`.  Building the sympy
    object is left to the safe grammar parser.  With ``symbolic_exponents``
    an exponent may contain the names in ``symbols`` (``(x/p0)**n``: the grammar
    accepts it, and bounds every numeric exponent inside it); a purely numeric
    exponent is always a constant of modulus at most :data:`MAX_EXPONENT`.

    Raises
    ------
    GeneratedCodeError
    """
    with _no_gc():
        tree = _parse(text, "eval", max_length, "expression")
        _check_expr(tree.body, frozenset(symbols) | SYMPY_CONSTANTS, SYMPY_FUNCTIONS,
                    f"expression {text[:40]!r}",
                    frozenset(symbols) if symbolic_exponents else frozenset())
