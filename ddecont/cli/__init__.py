"""The ``ddecont`` command.

Adding a subcommand
-------------------
Each subcommand lives in a module of its own in this package exporting
``register(subparsers)``; the module adds its parser and sets ``func`` to a
callable ``func(args) -> int``.  Adding one is a one-line change: append the
module's name to :data:`SUBCOMMANDS`.  ``register`` must import nothing heavy
(no numpy, scipy, sympy, numba, matplotlib): import the implementation inside
``func``, so that ``ddecont --help`` stays fast (``tests/test_cli_startup.py``
checks it).

The faces hold no numerics: they parse, call the Python API, and print text or
(with ``--json``) exactly one JSON object on stdout.  Diagnostics go to stderr.

Exit codes (the one error boundary is :func:`main`)
---------------------------------------------------
* ``0`` success (``diagram`` and others may return ``1`` for a partial result);
* ``2`` bad input: a one-line message on stderr naming the problem, the file or
  the parameter (:class:`~ddecont.errors.DdecontError`, ``ValueError``,
  ``OSError`` such as a missing folder or a full disk, ``MemoryError``,
  ``OverflowError``, unreadable or malformed files);
* ``1`` an unexpected exception, i.e. a bug: a one-line ``internal error``
  message; ``--debug`` prints the traceback;
* ``130`` interrupted (Ctrl-C); ``141`` the reader of stdout went away.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from .. import __version__

# Modules under ddecont.cli that register a subcommand, in the order shown by --help.
SUBCOMMANDS = [
    "derive",
    "simulate",
    "plot_sim",
    "stability",
    "model_commands",
    "curve",
    "diagram",
    "points",
    "transitions",
    "spectra",
    "figure",
]

_DEBUG_HELP = "on an internal error, print the Python traceback"


def _walk(parser):
    """``parser`` and every parser below it (subcommands, ``model`` actions)."""
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _walk(sub)


def build_parser() -> argparse.ArgumentParser:
    """Return the full argument parser (also used to generate the CLI reference)."""
    parser = argparse.ArgumentParser(
        prog="ddecont",
        description="Stability and bifurcation analysis of delay-differential equations.",
    )
    parser.add_argument("--version", action="version", version=f"ddecont {__version__}")
    parser.add_argument("--debug", action="store_true", help=_DEBUG_HELP)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    for p in _walk(parser):  # --debug also after the subcommand (not repeated in every help)
        if p is not parser:
            p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                           help=argparse.SUPPRESS)
    return parser


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _classify(exc: BaseException) -> tuple[int, str]:
    """Exit code and one-line message for an exception escaping a subcommand."""
    import zipfile

    from ..errors import DdecontError

    if isinstance(exc, (DdecontError, ValueError, EOFError, zipfile.BadZipFile)):
        msg = str(exc) or type(exc).__name__
        if isinstance(exc, (EOFError, zipfile.BadZipFile)):
            msg = f"unreadable or truncated file: {msg}"
        return 2, _one_line(msg)
    if isinstance(exc, OSError):
        if getattr(exc, "filename", None) is not None and exc.strerror:
            return 2, _one_line(f"{exc.filename}: {exc.strerror}")
        return 2, _one_line(str(exc) or type(exc).__name__)
    if isinstance(exc, MemoryError):
        return 2, "out of memory: the problem is too large for this machine (make it smaller)"
    if isinstance(exc, OverflowError):
        return 2, _one_line(f"a number is too large ({exc}); give smaller parameter values")
    return 1, _one_line(f"internal error: {type(exc).__name__}: {exc} "
                        "(run with --debug for the traceback)")


def _name(args) -> str:
    cmd = getattr(args, "command", None) or ""
    action = getattr(args, "model_command", None) if cmd == "model" else None
    return " ".join(x for x in ("ddecont", cmd, action) if x)


def _missing_action(parser, args) -> int:
    """``ddecont`` or ``ddecont model`` without an action: usage and one error line, exit 2."""
    target = parser
    if getattr(args, "command", None):
        target = next(p for p in _walk(parser) if p.prog.endswith(f" {args.command}"))
    target.print_usage(sys.stderr)
    what = "an action" if getattr(args, "command", None) else "a command"
    print(f"{target.prog}: error: {what} is required (see {target.prog} --help)",
          file=sys.stderr)
    return 2


#: Thread-count variables of the BLAS libraries numpy may load, set to 1 by :func:`main`.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def single_blas_thread() -> None:
    """One BLAS thread for this process, unless the user chose a number or numpy is loaded.

    ddecont's matrices are small (at most a few thousand rows, in the spectral
    discretisation), so extra BLAS threads only spin: they doubled the CPU time of a
    single-point command on a 2-core machine, and of ``import numpy`` itself, without
    making it faster.  Parallel work (``diagram``, sweeps) uses processes instead.  A value
    already in the environment is kept, so ``OPENBLAS_NUM_THREADS=4 ddecont ...`` works.
    """
    if "numpy" not in sys.modules:
        for var in BLAS_THREAD_VARIABLES:
            os.environ.setdefault(var, "1")


def _run(args) -> int:
    """``args.func(args)``; with ``--quiet``, also the progress lines that deep computations
    print on their own (:mod:`ddecont._progress`) are silenced, for this command only."""
    if getattr(args, "quiet", False):
        from .._progress import quiet

        with quiet():
            return int(args.func(args) or 0)
    return int(args.func(args) or 0)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    single_blas_thread()
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        return _missing_action(parser, args)
    try:
        return _run(args)
    except KeyboardInterrupt:
        print(f"{_name(args)}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `ddecont ... --json | head`: the reader went away
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except Exception as exc:  # the one error boundary: see the module docstring
        code, msg = _classify(exc)
        if getattr(args, "debug", False):
            import traceback

            traceback.print_exc()
        print(f"{_name(args)}: error: {msg}" if code == 2 else f"{_name(args)}: {msg}",
              file=sys.stderr)
        return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
