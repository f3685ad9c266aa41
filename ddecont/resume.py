"""Resume files of long runs: one JSON-lines log per request, written as the run goes.

Layout (one JSON object per line, appended by :class:`ddecont._io.JsonlAppender`:
flushed and ``fsync``'ed, so an interruption tears at most the last line)::

    {"format": "ddecont.resume/1", "request": {...}}      # the header, first line
    {"record": "<what>", ...}                              # one line per finished piece

``request`` is what the result depends on (for a model file: the SHA-256 of the
file's bytes, the free parameters, the box, the fixed values, the options); a
rerun with the same request reuses the finished pieces and appends the rest.

Trust: the file is data from someone else, read with :func:`json.loads` only and
validated by the caller (``validate(record)`` raises ``ValueError``/``KeyError``/
``TypeError`` for a record it cannot use).  Outcomes:

* missing or empty file: a new run (the header is written first);
* a header for another request: refused (``ValueError`` naming the file), so a
  log of another run is never overwritten;
* no valid header (not a resume file, or one of another format): refused too;
* damaged lines or records that fail validation: dropped, one warning line on
  stderr, the file rewritten atomically without them, and their pieces recomputed;
* a folder, a device or an oversized file: refused (:func:`ddecont._io.check_input_file`).
"""

from __future__ import annotations

import hashlib
import os
import sys
from typing import Callable

from ._io import JsonlAppender, atomic_write, check_input_file, check_output_path, \
    read_jsonl_lenient

__all__ = ["ResumeLog", "FORMAT", "file_sha256"]

#: The header's ``format``.
FORMAT = "ddecont.resume/1"


def file_sha256(path) -> str:
    """Hex SHA-256 of a file's bytes (the identity of a model file in a request)."""
    h = hashlib.sha256()
    with open(os.fspath(path), "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _canonical(obj):
    """``obj`` as it reads back from JSON (tuples become lists, keys strings)."""
    import json

    from ._json import to_jsonable

    return json.loads(json.dumps(to_jsonable(obj), allow_nan=False))


def _ends_with_newline(path) -> bool:
    with open(path, "rb") as fh:
        fh.seek(0, os.SEEK_END)
        if fh.tell() == 0:
            return False
        fh.seek(-1, os.SEEK_END)
        return fh.read(1) == b"\n"


class ResumeLog:
    """The resume file ``path`` of ``request``; :attr:`records` are the finished pieces.

    Parameters
    ----------
    path : path
        The JSON-lines file (created if missing).
    request : dict
        JSON-able description of the run; compared with the file's header.
    validate : callable, optional
        ``validate(record)`` for every record after the header; raising
        ``ValueError``, ``KeyError``, ``TypeError``, ``IndexError``, ``AttributeError`` or
        ``OverflowError`` drops it.
    progress : callable, optional
        ``progress(message)``: told how many records were reused.
    """

    def __init__(self, path, request: dict, *, validate: Callable | None = None,
                 progress: Callable[[str], None] | None = None):
        self.path = os.fspath(path)
        self.request = _canonical(request)
        check_output_path(self.path)                 # no folder, device or link
        if os.path.lexists(self.path):
            check_input_file(self.path, what="resume file")
        records, dropped = read_jsonl_lenient(self.path, repair=False, what="resume file")
        self.records, bad = [], dropped
        if records:
            head = records[0]
            if not (isinstance(head, dict) and head.get("format") == FORMAT
                    and isinstance(head.get("request"), dict)):
                raise ValueError(f"{self.path}: not a ddecont resume file (no "
                                 f"{FORMAT!r} header on its first line); give another file")
            if head["request"] != self.request:
                diff = sorted(k for k in set(head["request"]) | set(self.request)
                              if head["request"].get(k) != self.request.get(k))
                raise ValueError(f"{self.path}: resume file of another request (differs in "
                                 f"{', '.join(diff)}); give another file or delete it")
            for rec in records[1:]:
                try:
                    if not isinstance(rec, dict) or not isinstance(rec.get("record"), str):
                        raise ValueError("not a record")
                    if validate is not None:
                        validate(rec)
                except (ValueError, KeyError, TypeError, IndexError, AttributeError,
                        OverflowError, RecursionError):
                    bad += 1
                    continue
                self.records.append(rec)
        if bad:
            print(f"ddecont: warning: {self.path}: {bad} damaged record(s) of the resume "
                  "file ignored; they are recomputed", file=sys.stderr, flush=True)
        self._rewrite_if_needed(records, bad)
        self._out = JsonlAppender(self.path)
        if progress and self.records:
            progress(f"resuming from {self.path}: {len(self.records)} finished record(s)")

    def _rewrite_if_needed(self, records, bad):
        """Start the file (header) or drop what was not kept, atomically."""
        import json

        from ._json import to_jsonable

        if records and not bad and _ends_with_newline(self.path):
            return
        lines = [{"format": FORMAT, "request": self.request}] + self.records
        atomic_write(self.path, "".join(json.dumps(to_jsonable(r), allow_nan=False) + "\n"
                                        for r in lines))

    def of(self, kind: str) -> list:
        """The kept records with ``"record": kind``, in file order."""
        return [r for r in self.records if r["record"] == kind]

    def append(self, kind: str, **fields) -> None:
        """Append the finished piece ``{"record": kind, **fields}`` (one flushed line)."""
        rec = {"record": kind, **fields}
        self._out.append(rec)
        self.records.append(_canonical(rec))
