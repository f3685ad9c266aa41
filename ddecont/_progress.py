"""Progress lines that no caller asked for, and the one switch that silences them.

Most long computations take a ``progress`` callback from their caller.  A few deep ones
(the symbolic derivation of a large model, :func:`ddecont.models.derivation.linearise`)
report on their own, because the wait can be minutes; they print through :func:`note`, which
``--quiet`` silences (the CLI runs the command inside :func:`quiet`), as does
``with quiet():`` in Python.
"""

from __future__ import annotations

import contextlib
import contextvars
import sys

__all__ = ["note", "quiet"]

_QUIET = contextvars.ContextVar("ddecont_quiet", default=False)


def note(message: str) -> None:
    """``message`` on stderr (flushed), unless progress is silenced."""
    if not _QUIET.get():
        print(message, file=sys.stderr, flush=True)


@contextlib.contextmanager
def quiet():
    """``with quiet(): ...`` runs its body with :func:`note` silenced."""
    token = _QUIET.set(True)
    try:
        yield
    finally:
        _QUIET.reset(token)
