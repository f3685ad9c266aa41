"""Shared test configuration.

The swarm's symbolic derivation is cached on disk; tests use a private cache
directory so that a stale user cache can never hide a derivation change.
"""

import os
import tempfile

import pytest

os.environ.setdefault("DDECONT_CACHE_DIR", os.path.join(tempfile.gettempdir(), "ddecont-test-cache"))
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty derivation cache for one test (``DDECONT_CACHE_DIR``; no warning
    remembered from an earlier test)."""
    from ddecont import _cache

    d = tmp_path / "cache" / "ddecont"
    monkeypatch.setenv("DDECONT_CACHE_DIR", str(d))
    monkeypatch.delenv("DDECONT_NO_CACHE", raising=False)
    _cache._WARNED.clear()
    return d
