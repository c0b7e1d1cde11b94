"""Binaries of the built workspace, for the tests that run them."""
from __future__ import annotations

import os
from pathlib import Path

import pytest


def bench_binary() -> Path:
    """adm_bench from the sourced workspace; a test that needs it fails without it."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = Path(prefix) / "lib" / "adm" / "adm_bench"
        if prefix and candidate.exists():
            return candidate
    pytest.fail("adm_bench is not built here (source devel/setup.bash of a built workspace)")
