"""Shared test configuration.

The swarm's symbolic derivation is cached on disk; tests use a private cache
directory so that a stale user cache can never hide a derivation change.
"""

import os
import tempfile

os.environ.setdefault("DDECONT_CACHE_DIR", os.path.join(tempfile.gettempdir(), "ddecont-test-cache"))
os.environ.setdefault("MPLBACKEND", "Agg")
