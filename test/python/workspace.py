"""Binaries of the built workspace, for the tests that run them."""
from __future__ import annotations

import os
from pathlib import Path

import pytest


def built_binary(name: str) -> Path:
    """A binary of the sourced workspace; a test that needs it fails without it."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = Path(prefix) / "lib" / "adm" / name
        if prefix and candidate.exists():
            return candidate
    pytest.fail(f"{name} is not built here (source devel/setup.bash of a built workspace)")


def bench_binary() -> Path:
    return built_binary("adm_bench")
