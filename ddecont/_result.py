"""The one serialisation protocol of ddecont's results (issue "One engine").

A result class defines ``to_dict()`` (a dict of JSON-able values) and, where it can be
rebuilt, a classmethod ``from_dict(d)``; :class:`JsonResult` then gives it
``to_json()`` (always a ``str``: strict JSON, non-finite floats as ``null``) and
``from_json(text)``.  A class whose JSON was indented before keeps it with the class
attribute ``json_indent`` (the default ``indent`` of its ``to_json``).  Where a float
field may be non-finite, ``from_dict`` reads the ``null`` back with :func:`float_or_nan`.
"""

from __future__ import annotations

import json

__all__ = ["JsonResult", "float_or_nan"]


class JsonResult:
    """Mixin: ``to_json()`` and ``from_json()`` from ``to_dict()`` / ``from_dict()``."""

    #: Default ``indent`` of :meth:`to_json` (``None``: one line).
    json_indent = None

    def to_dict(self) -> dict:  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def to_json(self, **kw) -> str:
        """``to_dict()`` as one strict-JSON string (``kw`` as :func:`json.dumps`; ``indent``
        defaults to :attr:`json_indent`)."""
        from ._json import to_jsonable

        kw.setdefault("indent", self.json_indent)
        return json.dumps(to_jsonable(self.to_dict()), allow_nan=False, **kw)

    @classmethod
    def from_json(cls, text: str):
        """Rebuild from :meth:`to_json`'s text (needs a ``from_dict`` classmethod)."""
        from_dict = getattr(cls, "from_dict", None)
        if from_dict is None:
            raise TypeError(f"{cls.__name__} cannot be rebuilt from JSON (no from_dict)")
        return from_dict(json.loads(text))


def float_or_nan(x) -> float:
    """``float(x)``, with JSON's ``null`` (a non-finite float written by :meth:`JsonResult.to_json`)
    read back as ``nan``."""
    return float("nan") if x is None else float(x)
