"""Shared helper of the cache tests: edit a stored entry as an attacker or a torn write would."""

import json

from ddecont import _cache


def rewrite_entry(path, mutate, rehash=True):
    """Apply ``mutate`` to the entry's payload; with ``rehash`` recompute its sha256 (a
    tamperer who knows the format), without it leave the hash stale (corruption)."""
    rec = json.loads(path.read_text())
    mutate(rec["payload"])
    if rehash:
        rec["sha256"] = _cache._digest(rec["payload"])
    path.write_text(json.dumps(rec))


def tamper(path, case, marker):
    """Damage the entry at ``path`` as ``case`` says: ``None`` truncates it to 100
    characters (a torn write); ``(make_mutate, rehash)`` applies ``make_mutate(marker)``
    through :func:`rewrite_entry` (``marker``: the file a planted payload would create)."""
    if case is None:
        path.write_text(path.read_text()[:100])
    else:
        make_mutate, rehash = case
        rewrite_entry(path, make_mutate(marker), rehash)
