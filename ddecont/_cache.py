"""The on-disk derivation cache: one checked JSON file per entry, in the user's own folder.

Location: ``$DDECONT_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/ddecont``, else
``~/.cache/ddecont``; ``DDECONT_NO_CACHE=1`` disables the cache.  Missing
folders are created with mode ``0700``.

Trust rules (as ssh treats its configuration):

* the folder and each entry must be owned by the user and not writable by the
  group or others, and an entry must be a regular file (not a link); otherwise
  the cache is not used (one warning line on stderr) -- nothing is loaded from
  it and nothing is written to it;
* an entry is ``{"format", "name", "source", "sha256", "payload"}`` where
  ``sha256`` is the SHA-256 of the canonical JSON of ``payload``; an entry that
  does not parse, is truncated, has another name or source key, or whose hash
  does not match is discarded with one warning line and re-derived by the
  caller (:func:`store` then rewrites it);
* the payload is data: expression strings go through the safe grammar parser
  and generated code through the AST whitelist of :mod:`ddecont._compiled`;
  a caller that finds the payload malformed calls :func:`discard`.

Entries are written with :func:`ddecont._io.atomic_write` (mode ``0600``).  A
read-only or refused cache is not an error: the derivation is redone.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import stat
import sys
from functools import lru_cache
from pathlib import Path

__all__ = ["cache_dir", "source_hash", "sympy_version", "entry_path", "load", "store", "discard", "warn",
           "FORMAT", "MAX_ENTRY_BYTES"]

#: Version of the entry layout (bumped when it changes).
FORMAT = 2
#: Largest entry read back.
MAX_ENTRY_BYTES = 64 * 1024**2

_WARNED: set = set()


def warn(path, problem: str) -> None:
    """One stderr line per ``(path, problem)`` and process."""
    key = (str(path), problem)
    if key in _WARNED:
        return
    _WARNED.add(key)
    print(f"ddecont: warning: derivation cache {path}: {problem}", file=sys.stderr)


def _base() -> Path | None:
    if os.environ.get("DDECONT_NO_CACHE"):
        return None
    env = os.environ.get("DDECONT_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):
        return Path(xdg) / "ddecont"
    return Path.home() / ".cache" / "ddecont"


def _trusted(st, path, what: str) -> bool:
    if hasattr(os, "getuid") and st.st_uid != os.getuid():
        warn(path, f"{what} is not owned by you; not used")
        return False
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        warn(path, f"{what} is writable by group or others; not used")
        return False
    return True


def _make_dirs(path: Path) -> None:
    missing = []
    p = path
    while not p.exists() and p != p.parent:
        missing.append(p)
        p = p.parent
    for d in reversed(missing):
        try:
            d.mkdir(mode=0o700)
        except FileExistsError:
            pass
        os.chmod(d, 0o700) if d == path else None


def cache_dir(create: bool = False) -> Path | None:
    """The cache folder if it may be used (created with mode 0700 if ``create``), else ``None``."""
    base = _base()
    if base is None:
        return None
    try:
        if create and not base.exists():
            _make_dirs(base)
        st = os.lstat(base)
    except OSError:
        return None
    if not stat.S_ISDIR(st.st_mode):
        warn(base, "is not a folder; not used")
        return None
    return base if _trusted(st, base, "folder") else None


def source_hash(paths, *extra: str) -> str:
    """SHA-256 (hex) of the bytes of ``paths`` (in the given order) and the strings ``extra``."""
    h = hashlib.sha256()
    for s in extra:
        h.update(s.encode())
        h.update(b"\0")
    for p in paths:
        h.update(Path(p).read_bytes())
        h.update(b"\0")
    return h.hexdigest()


@lru_cache(maxsize=None)
def sympy_version() -> str:
    """The installed sympy's version, read from ``sympy/release.py`` without importing sympy
    (``importlib.metadata`` costs about 0.07 s of start-up), for source keys."""
    import importlib.util

    spec = importlib.util.find_spec("sympy")
    if spec is not None and spec.origin:
        try:
            text = (Path(spec.origin).parent / "release.py").read_text(encoding="utf-8")
        except OSError:
            text = ""
        m = re.search(r"""^__version__\s*=\s*['"]([^'"]+)['"]""", text, re.M)
        if m:
            return m.group(1)
    from importlib.metadata import version

    return version("sympy")


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:80]


def entry_path(name: str, source: str, base: Path | None = None) -> Path | None:
    """File of entry ``name`` under source key ``source`` (``None`` if the cache is off)."""
    base = base if base is not None else cache_dir()
    if base is None:
        return None
    tag = hashlib.sha256(f"{name}\0{source}".encode()).hexdigest()[:20]
    return base / f"{_slug(name)}-{tag}.json"


def _digest(payload) -> str:
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode()).hexdigest()


def load(name: str, source: str):
    """The payload of entry ``name`` if present, trusted and intact; else ``None`` (warned)."""
    path = entry_path(name, source)
    if path is None:
        return None
    try:
        st = os.lstat(path)
    except OSError:
        return None
    if not stat.S_ISREG(st.st_mode):
        warn(path, "entry is not a regular file; not used")
        return None
    if not _trusted(st, path, "entry"):
        return None
    if st.st_size > MAX_ENTRY_BYTES:
        warn(path, "entry is too large; discarded, re-deriving")
        return None
    try:
        with open(path, "rb") as fh:
            rec = json.loads(fh.read(MAX_ENTRY_BYTES + 1).decode("utf-8"))
    except (OSError, ValueError, RecursionError) as exc:
        warn(path, f"entry is corrupted ({type(exc).__name__}); discarded, re-deriving")
        return None
    ok = (isinstance(rec, dict) and rec.get("format") == FORMAT and rec.get("name") == name
          and rec.get("source") == source and isinstance(rec.get("sha256"), str)
          and "payload" in rec)
    if not ok:
        warn(path, "entry is malformed; discarded, re-deriving")
        return None
    if _digest(rec["payload"]) != rec["sha256"]:
        warn(path, "entry content hash does not match; discarded, re-deriving")
        return None
    return rec["payload"]


def discard(name: str, source: str, problem: str, remove: bool = False) -> None:
    """Warn that entry ``name`` was rejected by its reader (``problem``); the caller re-derives
    (``remove``: the entry is also deleted, for a caller that does not rewrite it now)."""
    path = entry_path(name, source)
    warn(path or name, f"entry rejected ({problem}); discarded, re-deriving")
    if remove and path is not None:
        try:
            os.unlink(path)
        except OSError:
            pass


def store(name: str, source: str, payload) -> None:
    """Write entry ``name`` atomically (mode 0600); a failure to write is silently ignored."""
    from ._io import OutputError, atomic_write

    base = cache_dir(create=True)
    path = entry_path(name, source, base)
    if path is None:
        return
    rec = {"format": FORMAT, "name": name, "source": source, "sha256": _digest(payload),
           "payload": payload}
    try:
        atomic_write(path, json.dumps(rec, sort_keys=True), mode=0o600)
    except (OutputError, OSError, ValueError):
        pass
