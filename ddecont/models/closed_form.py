"""Closed-form equilibria of a model by :func:`sympy.solve`, bounded in time.

The equilibrium equations are ``F(x*, x*, ..., x*; p) = 0`` (every delayed
state set to the current one).  The rule:

* **skipped**: a system of more than :data:`SOLVE_MAX_NONPOLYNOMIAL` variables
  whose equations (numerators, after ``together``) are not polynomial in the
  states is not given to sympy at all.  Measured (this machine, load 4-5):
  on Shayer-Campbell (2 variables, ``tanh``) ``sympy.solve`` works for about
  114 s before it raises ``NotImplementedError``; on the two-neuron and Hes1
  models (``tanh``; a Hill power ``p**n``) it finds nothing either.  One
  variable (Mackey-Glass ``x**n``: 0.6 s, found) is still tried.
* otherwise ``sympy.solve`` runs in a **child process** (``fork`` where the
  platform has it, so sympy is not imported again; else ``spawn``) that is
  killed after ``timeout`` seconds (:data:`SOLVE_TIMEOUT`): nothing is left
  running when the call returns, neither a thread nor a process.  The child
  sends its solutions back as text (JSON of ``str`` of each value), which is
  read through :func:`ddecont.symbolic.grammar.parse_expression_safe` --
  never ``eval``, ``sympify`` or unpickling.

The outcome is a :class:`ClosedForm` whose ``status`` says what happened:
``"found"`` (real closed forms in the parameters), ``"none"`` (sympy finished
and found none), ``"skipped"`` (the rule above), ``"timeout"`` or
``"failed"`` (sympy raised, or the child died).  For a model file the outcome
is kept in the cache entry ``model/closed-form`` under the file's source key
(:mod:`ddecont.models.derivation_cache`), so that a warm run never solves; a
cached timeout is reused only for a timeout no longer than the one it had.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass

__all__ = ["ClosedForm", "SOLVE_TIMEOUT", "SOLVE_MAX_NONPOLYNOMIAL", "ENTRY", "closed_form",
           "solve_closed_form", "parse_solutions"]

#: Seconds sympy may spend looking for a closed-form equilibrium (its child is then killed).
SOLVE_TIMEOUT = 10.0
#: Largest system for which sympy looks for a closed-form equilibrium of equations that
#: are not polynomial in the states (measurements in the module docstring).
SOLVE_MAX_NONPOLYNOMIAL = 1
#: Cache entry of a model file's outcome.
ENTRY = "model/closed-form"
#: Most solutions / longest text / largest reply accepted from the child or the cache.
MAX_SOLUTIONS, MAX_TEXT, MAX_REPLY = 64, 20000, 4_000_000
STATUSES = ("found", "none", "skipped", "timeout", "failed")


@dataclass(frozen=True)
class ClosedForm:
    """What :func:`sympy.solve` gave for the equilibrium equations.

    Attributes
    ----------
    solutions : list of dict or None
        ``[{variable: sympy expression in the parameters}]``, real closed forms
        (no ``I``, no other symbols); ``None`` unless ``status == "found"``.
    status : {"found", "none", "skipped", "timeout", "failed"}
    message : str
        One sentence saying what happened.
    seconds : float
        Time spent (of the original solve, for an outcome read from the cache).
    timeout : float
        The timeout it ran under.
    """

    solutions: list | None
    status: str
    message: str
    seconds: float
    timeout: float


def _equations(model):
    cur, delayed, rhs = model.state_symbols()
    to_cur = {s: c for syms in delayed.values() for s, c in zip(syms, cur)}
    return [r.xreplace(to_cur) for r in rhs], cur


def _polynomial(eqs, cur) -> bool:
    import sympy as sp

    return all(sp.together(e).as_numer_denom()[0].is_polynomial(*cur) for e in eqs)


def _child(conn, eqs, cur) -> None:  # pragma: no cover -- runs in the child process
    """Solve and send ``{"solutions": [[str, ...]]}`` or ``{"error": str}`` as JSON text."""
    try:
        import sympy as sp

        sols = sp.solve(eqs, cur, dict=True)
        out = [[str(s[c]) for c in cur] for s in sols if len(s) == len(cur)
               and all(c in s for c in cur)]
        reply = {"solutions": out}
    except NotImplementedError as exc:
        reply = {"unsolvable": str(exc)[:200]}
    except BaseException as exc:  # noqa: BLE001 -- sympy raises many kinds; reported
        reply = {"error": f"{type(exc).__name__}: {str(exc)[:200]}"}
    try:
        conn.send_bytes(json.dumps(reply).encode())
    finally:
        conn.close()


def _context():
    import multiprocessing

    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _run_child(eqs, cur, timeout: float):
    """``("ok", [[str]])``, ``("error" or "unsolvable", text)`` or ``("timeout", None)``; the child is gone
    (joined, or killed and joined) when this returns."""
    ctx = _context()
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, eqs, cur), daemon=True,
                       name="ddecont-closed-form")
    try:
        proc.start()
    except (AssertionError, OSError, RuntimeError) as exc:  # e.g. a daemonic worker
        parent.close()
        child.close()
        return "error", f"cannot start a solver process ({type(exc).__name__}: {exc})"
    child.close()
    try:
        if not parent.poll(timeout):
            return "timeout", None
        try:
            reply = json.loads(parent.recv_bytes(MAX_REPLY).decode())
        except (EOFError, OSError, ValueError) as exc:
            return "error", f"no answer from the solver process ({type(exc).__name__})"
    finally:
        parent.close()
        if proc.is_alive():
            proc.kill()
        proc.join()
        proc.close()
    if not isinstance(reply, dict):
        return "error", "malformed answer from the solver process"
    if "error" in reply:
        return "error", str(reply["error"])
    if "unsolvable" in reply:
        return "unsolvable", str(reply["unsolvable"])
    return "ok", reply.get("solutions")


def parse_solutions(texts, variables, parameters) -> list:
    """``[{variable: expr}]`` from rows of text, each value read by the safe grammar; rows
    that are not real expressions in the parameters are left out.

    Raises
    ------
    ValueError
        If ``texts`` is not a list of rows of strings, one per variable.
    """
    import sympy as sp

    from ..symbolic.grammar import DEFAULT_FUNCTIONS, ExpressionError, parse_expression_safe

    if not (isinstance(texts, list) and len(texts) <= MAX_SOLUTIONS and all(
            isinstance(r, list) and len(r) == len(variables) and all(
                isinstance(s, str) and len(s) <= MAX_TEXT for s in r) for r in texts)):
        raise ValueError("malformed solutions")
    psyms = {p: sp.Symbol(p) for p in parameters}
    funcs = {**DEFAULT_FUNCTIONS, "LambertW": sp.LambertW}
    out = []
    for row in texts:
        try:
            vals = [parse_expression_safe(s, psyms, funcs, where="closed-form equilibrium")
                    for s in row]
        except ExpressionError:
            continue  # e.g. CRootOf(...): not in the grammar, not used
        if any(v.has(sp.I) or v.free_symbols - set(psyms.values()) for v in vals):
            continue
        out.append(dict(zip(variables, vals)))
    return out


def solve_closed_form(model, timeout: float = SOLVE_TIMEOUT) -> ClosedForm:
    """Real closed-form equilibria of ``model`` by sympy, under the rule of the module
    docstring (no cache)."""
    t0 = time.perf_counter()
    eqs, cur = _equations(model)
    n = len(cur)

    def result(sols, status, message):
        return ClosedForm(sols, status, message, time.perf_counter() - t0, float(timeout))

    if n > SOLVE_MAX_NONPOLYNOMIAL and not _polynomial(eqs, cur):
        return result(None, "skipped", f"not looked for: {n} equations not polynomial in the "
                      f"states (sympy is tried on such systems of at most "
                      f"{SOLVE_MAX_NONPOLYNOMIAL} variable)")
    kind, answer = _run_child(eqs, cur, timeout)
    if kind == "timeout":
        return result(None, "timeout", f"sympy.solve found no closed form within {timeout:g} s "
                      f"(stopped)")
    if kind == "unsolvable":
        return result(None, "none", "sympy.solve cannot solve these equations "
                      "(NotImplementedError)")
    if kind == "error":
        return result(None, "failed", f"sympy.solve failed: {answer}")
    try:
        sols = parse_solutions(answer, model.variables, model.parameters)
    except ValueError:
        return result(None, "failed", "malformed answer from the solver process")
    if not sols:
        return result(None, "none", "sympy.solve found no real closed-form equilibrium")
    return result(sols, "found", f"sympy.solve found {len(sols)} real closed-form "
                  f"equilibri{'um' if len(sols) == 1 else 'a'}")


def _payload(cf: ClosedForm) -> dict:
    return {"kind": "model-closed-form", "status": cf.status, "message": cf.message,
            "seconds": float(cf.seconds), "timeout": float(cf.timeout),
            "solutions": None if cf.solutions is None else
            [[str(s[v]) for v in s] for s in cf.solutions]}


def _from_payload(p, model) -> ClosedForm:
    """The outcome of a cache entry; raises ``ValueError`` if it is malformed."""
    ok = (isinstance(p, dict) and p.get("kind") == "model-closed-form"
          and p.get("status") in STATUSES and isinstance(p.get("message"), str)
          and len(p["message"]) <= MAX_TEXT and all(
              type(p.get(k)) is float and 0 <= p[k] < 1e7 for k in ("seconds", "timeout"))
          and (p.get("solutions") is None) == (p["status"] != "found"))
    if not ok:
        raise ValueError("malformed closed-form entry")
    sols = None
    if p["solutions"] is not None:
        sols = parse_solutions(p["solutions"], model.variables, model.parameters)
        if len(sols) != len(p["solutions"]):
            raise ValueError("closed-form entry holds an unreadable solution")
    return ClosedForm(sols, p["status"], p["message"], p["seconds"], p["timeout"])


def closed_form(model, timeout: float = SOLVE_TIMEOUT) -> ClosedForm:
    """:func:`solve_closed_form` through the cache entry :data:`ENTRY` of a model file
    (a model built otherwise is solved)."""
    from .. import _cache

    key = getattr(model, "_cache", (None, None))[0]
    if key is not None:
        p = _cache.load(ENTRY, key)
        if p is not None:
            try:
                cf = _from_payload(p, model)
            except ValueError as exc:
                _cache.discard(ENTRY, key, str(exc))
            else:
                if cf.status != "timeout" or cf.timeout >= timeout:
                    return cf
    cf = solve_closed_form(model, timeout)
    if key is not None:
        _cache.store(ENTRY, key, _payload(cf))
    return cf
