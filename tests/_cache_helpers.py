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
