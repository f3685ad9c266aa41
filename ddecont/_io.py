"""One atomic file writer and one JSON-lines appender for every output of ddecont.

Rules (issue "Hardening"):

* A file is written to a temporary file in the target's own folder, flushed,
  ``fsync``'ed, then renamed over the target: a reader sees the old file or the
  new one, never a torn one, and a failure leaves no partial file behind.
* Only a regular file (or nothing) is ever replaced: a device node, a folder, a
  FIFO or a symbolic link at the target is refused, so ``--out /dev/full`` can
  never turn a device into a regular file.
* Failures of the file system (missing folder, no permission, disk full,
  read-only file system) become :class:`OutputError` (a ``DdecontError``), whose
  message names the path and the cause; the CLI turns it into exit code 2.
* JSON-lines files (resumable runs) are appended one flushed, ``fsync``'ed line
  at a time; :func:`read_jsonl` skips and repairs a torn last line.
"""

from __future__ import annotations

import errno
import json
import os
import stat
import tempfile
from pathlib import Path

from .errors import DdecontError

__all__ = ["OutputError", "atomic_write", "atomic_write_with", "save_figure", "atomic_write_text", "atomic_write_json",
           "check_output_path", "JsonlAppender", "read_jsonl", "MAX_READ_BYTES",
           "check_input_file", "read_jsonl_lenient", "warn_dropped", "check_figure_path", "FIGURE_FORMATS"]

#: Largest file ddecont reads back (resume files, point files, simulations): 2 GiB.
MAX_READ_BYTES = 2 * 1024**3

_CAUSES = {errno.ENOSPC: "no space left on the device", errno.EROFS: "read-only file system",
           errno.EACCES: "permission denied", errno.EPERM: "operation not permitted",
           errno.ENOENT: "no such folder", errno.ENOTDIR: "a part of the path is not a folder",
           errno.EISDIR: "is a folder", errno.EDQUOT: "disk quota exceeded",
           errno.ENAMETOOLONG: "file name too long"}


class OutputError(DdecontError, OSError):
    """A file could not be written or read; the message names the path and the cause."""


def _cause(exc: OSError) -> str:
    return _CAUSES.get(exc.errno, exc.strerror or type(exc).__name__)


def check_output_path(path) -> Path:
    """Check that ``path`` may be written: its folder exists and it is absent or a regular file.

    Raises
    ------
    OutputError
        Naming the path and why it cannot be written.
    """
    path = Path(path)
    if str(path) == "" or path.name in ("", ".", ".."):
        raise OutputError(f"{str(path)!r}: not a file name")
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"{path}: cannot write ({_cause(exc)})") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        what = ("a folder" if stat.S_ISDIR(st.st_mode) else
                "a symbolic link" if stat.S_ISLNK(st.st_mode) else
                "a device or special file")
        raise OutputError(f"{path}: refusing to replace {what}; give the path of a regular file")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise OutputError(f"{path}: the folder {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise OutputError(f"{path}: {str(parent)!r} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):  # (also true for root on a read-only mount)
        try:
            ro = bool(os.statvfs(parent).f_flag & os.ST_RDONLY)
        except (OSError, AttributeError):  # pragma: no cover
            ro = False
        why = "read-only file system" if ro else "permission denied"
        raise OutputError(f"{path}: cannot write in the folder {str(parent)!r} ({why})")
    return path


def atomic_write_with(path, write, *, mode: int = 0o644) -> Path:
    """Write ``path`` atomically by calling ``write(fh)`` on a temporary binary file.

    The temporary file lives in the target's folder; after ``write`` returns it
    is flushed, ``fsync``'ed and renamed over ``path``.  This is the one writer:
    :func:`atomic_write` (bytes), figures (:func:`save_figure`) and NPZ files
    (``np.savez_compressed(fh, ...)``) all go through it.

    Parameters
    ----------
    path : str or Path
    write : callable
        ``write(fh)`` writes the whole new content to the open binary file ``fh``.
    mode : int
        Permission bits of the new file.

    Returns
    -------
    Path
        The path written (exactly ``path``: no suffix is added).

    Raises
    ------
    OutputError
        The target is not a regular file, its folder is missing, or the file
        system refused (no space, read-only, permissions).  Whatever the failure
        (also an exception raised by ``write``), no temporary or partial file is
        left behind and an existing target is unchanged.
    """
    path = check_output_path(path)
    parent = path.parent if str(path.parent) else Path(".")
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent)
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        check_output_path(path)  # nothing non-regular appeared meanwhile
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        if isinstance(exc, OutputError):
            raise
        raise OutputError(f"{path}: cannot write ({_cause(exc)})") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return path


def atomic_write(path, data: bytes | str, *, mode: int = 0o644, encoding: str = "utf-8") -> Path:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, rename).

    Parameters
    ----------
    path : str or Path
    data : bytes or str
        The whole new content (``str`` is encoded with ``encoding``).
    mode : int
        Permission bits of the new file (before the umask is *not* applied).

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    OutputError
        The target is not a regular file, its folder is missing, or the file
        system refused (no space, read-only, permissions); nothing is left behind.
    """
    if isinstance(data, str):
        data = data.encode(encoding)
    return atomic_write_with(path, lambda fh: fh.write(data), mode=mode)


FIGURE_FORMATS = ("png", "svg", "pdf")


def check_figure_path(path) -> Path:
    """Check, before any work, that ``path`` names a figure ddecont can write: a ``.png``,
    ``.svg`` or ``.pdf`` name in an existing folder, absent or a regular file.

    Raises
    ------
    OutputError
        Naming the path and the problem.
    """
    fmt = Path(path).suffix.lower().lstrip(".")
    if fmt not in FIGURE_FORMATS:
        raise OutputError(f"{path}: unknown figure format {fmt!r}; use a name ending in "
                          f"{', '.join('.' + f for f in FIGURE_FORMATS)}")
    return check_output_path(path)


def save_figure(fig, path, **savefig_kw) -> Path:
    """Save a matplotlib figure to ``path`` through :func:`atomic_write_with`.

    The format comes from ``savefig_kw["format"]`` or else the path's suffix
    (``.png``, ``.svg``, ``.pdf``); a path without a known suffix is refused.
    """
    fmt = savefig_kw.pop("format", None) or Path(path).suffix.lower().lstrip(".")
    if fmt not in ("png", "svg", "pdf", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp"):
        raise OutputError(f"{path}: cannot tell the figure format from the file name; "
                          "end it in .png, .svg or .pdf")
    return atomic_write_with(path, lambda fh: fig.savefig(fh, format=fmt, **savefig_kw))


def atomic_write_text(path, text: str, **kw) -> Path:
    """:func:`atomic_write` for text."""
    return atomic_write(path, str(text), **kw)


def atomic_write_json(path, obj, *, indent: int | None = 2, **kw) -> Path:
    """Write ``obj`` as one JSON document (strict: no NaN/Infinity literals) atomically."""
    from ._json import to_jsonable

    text = json.dumps(to_jsonable(obj), indent=indent, allow_nan=False) + "\n"
    return atomic_write(path, text, **kw)


def check_input_file(path, *, max_bytes: int = MAX_READ_BYTES, what: str = "file") -> Path:
    """Check that ``path`` is a readable regular file of at most ``max_bytes``.

    Raises
    ------
    OutputError
        Missing, a folder or device, unreadable, or too large (named in the message).
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise OutputError(f"{path}: no such {what}") from None
    except OSError as exc:
        raise OutputError(f"{path}: cannot read the {what} ({_cause(exc)})") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "a device or special file"
        raise OutputError(f"{path}: the {what} is {kind}, not a regular file")
    if st.st_size > max_bytes:
        raise OutputError(f"{path}: the {what} is {st.st_size} bytes, over the limit of "
                          f"{max_bytes} bytes")
    if not os.access(path, os.R_OK):
        raise OutputError(f"{path}: cannot read the {what} (permission denied)")
    return path


def read_json_object(path, build, *, what: str = "file", check=None):
    """``build(d)`` of the JSON object in the checked input file ``path``.

    ``check(d)`` may raise ``ValueError`` for a wrong layout.  A file that is not a JSON
    object, or that ``check`` or ``build`` refuses (``ValueError``, ``KeyError``,
    ``TypeError``, ``IndexError``, ``RecursionError``), raises one ``ValueError`` naming
    the file and the ``what`` it should have been.
    """
    check_input_file(path, what=what)
    try:
        with open(os.fspath(path), encoding="utf-8") as fh:
            d = json.load(fh)
        if not isinstance(d, dict):
            raise ValueError("not a JSON object")
        if check is not None:
            check(d)
        return build(d)
    except (ValueError, KeyError, TypeError, IndexError, RecursionError) as exc:
        raise ValueError(f"{os.fspath(path)}: not a valid {what} "
                         f"({type(exc).__name__}: {exc})") from None


def read_jsonl(path, *, repair: bool = True) -> list:
    """Records of a JSON-lines file; a torn (unterminated or unparsable) last line is dropped.

    With ``repair`` the file is rewritten atomically without the torn line, so
    that later appends start on a fresh line.  A damaged line that is *not*
    the last raises :class:`OutputError` naming the line.  A missing file
    gives ``[]``.
    """
    path = Path(path)
    if not path.exists():
        return []
    check_input_file(path, what="JSON-lines file")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise OutputError(f"{path}: cannot read ({_cause(exc)})") from None
    lines = raw.split(b"\n")
    records, good, torn = [], [], False
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        last = all(not rest.strip() for rest in lines[i + 1:])
        try:
            records.append(json.loads(line.decode("utf-8")))
            good.append(line)
        except (ValueError, UnicodeDecodeError):
            if last:
                torn = True
                continue
            raise OutputError(f"{path}: line {i + 1} is not valid JSON") from None
    if (torn or (raw and not raw.endswith(b"\n"))) and repair:
        atomic_write(path, b"".join(g + b"\n" for g in good))
    return records


def read_jsonl_lenient(path, *, repair: bool = True, what: str = "JSON-lines file"):
    """Records of a JSON-lines *resume* file, skipping every damaged line; ``(records, dropped)``.

    Unlike :func:`read_jsonl`, a damaged line anywhere is dropped; it is counted
    in ``dropped`` unless it is the unterminated last line (a torn write), so that the runs it held are recomputed; with
    ``repair`` the file is rewritten atomically without the dropped lines (only
    when there are any).  A missing file gives ``([], 0)``; a folder, a device or
    a file over :data:`MAX_READ_BYTES` is refused (:func:`check_input_file`).
    The caller validates each record's fields and tells the user about
    ``dropped`` (see ``warn_dropped``).
    """
    path = Path(path)
    if not os.path.lexists(path):
        return [], 0
    check_input_file(path, what=what)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise OutputError(f"{path}: cannot read ({_cause(exc)})") from None
    records, good, dropped = [], [], 0
    lines = raw.split(b"\n")
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line.decode("utf-8")))
            good.append(line)
        except (ValueError, UnicodeDecodeError, RecursionError):
            if i < len(lines) - 1:  # an unterminated last line is an interruption, not damage
                dropped += 1
    if repair and (dropped or (raw and not raw.endswith(b"\n"))):
        atomic_write(path, b"".join(g + b"\n" for g in good))
    return records, dropped


def warn_dropped(path, dropped: int, what: str = "record") -> None:
    """Tell the user on stderr that ``dropped`` damaged entries of ``path`` are recomputed."""
    if dropped:
        import sys

        print(f"ddecont: warning: {path}: {dropped} damaged {what}(s) ignored; "
              "they are recomputed", file=sys.stderr, flush=True)


class JsonlAppender:
    """Append JSON records to a JSON-lines file, one flushed and fsync'ed line each.

    The target must be absent or a regular file (checked once, on open).
    """

    def __init__(self, path):
        self.path = check_output_path(path)

    def append(self, record) -> None:
        """Append one record (strict JSON) as one line."""
        from ._json import to_jsonable

        line = json.dumps(to_jsonable(record), allow_nan=False) + "\n"
        try:
            with open(self.path, "a", encoding="utf-8") as fh:
                fh.write(line)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise OutputError(f"{self.path}: cannot write ({_cause(exc)})") from None
