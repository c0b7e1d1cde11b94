"""Every number in config/ must load as a number. PyYAML reads `1.0e9` (an exponent without a
sign) as a string, and roscpp's param() then silently keeps its default: a memory mode once
ran with the decay it meant to switch off."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Iterator, Tuple

import yaml

CONFIG = Path(__file__).resolve().parents[2] / "config"
LOOKS_NUMERIC = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def scalars(node, where: str) -> Iterator[Tuple[str, object]]:
    if isinstance(node, dict):
        for key, value in node.items():
            yield from scalars(value, f"{where}/{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from scalars(value, f"{where}[{i}]")
    else:
        yield where, node


def test_no_number_in_config_loads_as_a_string():
    files = sorted(CONFIG.rglob("*.yaml"))
    assert files
    strings = [f"{path.relative_to(CONFIG)}{where} = {value!r}"
               for path in files
               for where, value in scalars(yaml.safe_load(path.read_text(encoding="utf-8")), "")
               if isinstance(value, str) and LOOKS_NUMERIC.match(value.strip())]
    assert not strings, strings


def test_the_pattern_catches_the_unsigned_exponent():
    assert isinstance(yaml.safe_load("a: 1.0e9")["a"], str)
    assert LOOKS_NUMERIC.match("1.0e9") and not LOOKS_NUMERIC.match("bin_red")
