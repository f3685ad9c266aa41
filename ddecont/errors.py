"""Named errors raised by ddecont.

All derive from :class:`DdecontError`; the CLI reports them (and ``ValueError``
from parameter checks) as ``ddecont: error: ...`` with exit code 2.
"""

__all__ = ["DdecontError", "StateDoesNotExist", "RootCountError", "ContinuationError"]


class DdecontError(Exception):
    """Base class of every error ddecont raises on purpose."""


class StateDoesNotExist(DdecontError, ValueError):
    """The requested equilibrium / relative equilibrium does not exist at these parameters."""


class RootCountError(DdecontError, ArithmeticError):
    """An argument-principle count could not be certified (root on or near the contour, ...)."""


class ContinuationError(DdecontError):
    """A continuation could not be started at all (no starting point, singular system)."""
