"""Shared test configuration.

The symbolic derivations are cached on disk. Each run of the suite gets a new, empty
cache directory of its own (removed at exit), so that neither a stale user cache nor the
cache a previous run left behind can hide a derivation change or a cold-path message.
Subprocesses started by tests inherit it through ``DDECONT_CACHE_DIR``.
"""

import atexit
import os
import shutil
import tempfile

import pytest

_RUN_CACHE = tempfile.mkdtemp(prefix="ddecont-test-cache-")
atexit.register(shutil.rmtree, _RUN_CACHE, ignore_errors=True)
os.environ["DDECONT_CACHE_DIR"] = _RUN_CACHE
os.environ.setdefault("MPLBACKEND", "Agg")
# One BLAS thread, as the command asks for itself (``cli.single_blas_thread``): the CLI runs
# in-process here, after numpy has loaded, and OpenBLAS threads would compete for the cores.
for _var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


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
