"""Every dependency key in package.xml resolves where the robot runs: Ubuntu 20.04 (focal)
with ROS Noetic. Checked offline against a snapshot of the rosdistro repository
(../shared/rosdistro, or ADM_ROSDISTRO): rosdep's rules in base.yaml and python.yaml, and
the packages released for Noetic. `rosdep install -r` skips a key it cannot resolve, and
the build then fails on the Jetson, so an unresolvable key must fail here."""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Dict, List, Optional, Set

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
ROSDISTRO = Path(os.environ.get("ADM_ROSDISTRO", ROOT.parent / "shared" / "rosdistro"))
DEPENDENCY_TAGS = ("depend", "build_depend", "build_export_depend", "exec_depend",
                   "test_depend", "buildtool_depend", "doc_depend")


def package_keys(package_xml: Path) -> List[str]:
    root = ET.parse(package_xml).getroot()
    return sorted({e.text.strip() for tag in DEPENDENCY_TAGS for e in root.iter(tag) if e.text})


def noetic_packages(distribution: dict) -> Set[str]:
    names = set()
    for name, repository in distribution["repositories"].items():
        release = repository.get("release")
        if release:
            names.update(release.get("packages", [name]))
    return names


def focal_packages(rule: dict) -> Optional[List[str]]:
    """The Ubuntu focal packages a rosdep rule installs, or None when it has none."""
    ubuntu = rule.get("ubuntu") if isinstance(rule, dict) else None
    if isinstance(ubuntu, list):
        return ubuntu
    if not isinstance(ubuntu, dict):
        return None
    if any(installer in ubuntu for installer in ("apt", "pip", "source")):
        return [str(ubuntu)]
    chosen = ubuntu["focal"] if "focal" in ubuntu else ubuntu.get("*")
    if isinstance(chosen, dict):  # {apt: {packages: [...]}} or {pip: ...}
        return [str(chosen)] if chosen else None
    return chosen or None


def resolve(key: str, rules: Dict[str, dict], noetic: Set[str]) -> Optional[str]:
    if key in noetic:
        return f"ros-noetic-{key.replace('_', '-')}"
    packages = focal_packages(rules.get(key, {}))
    return " ".join(packages) if packages else None


@pytest.fixture(scope="module")
def database():
    if not (ROSDISTRO / "base.yaml").exists():
        pytest.skip(f"no rosdistro snapshot at {ROSDISTRO} (set ADM_ROSDISTRO)")
    rules: Dict[str, dict] = {}
    for name in ("base.yaml", "python.yaml"):
        rules.update(yaml.safe_load((ROSDISTRO / name).read_text(encoding="utf-8")))
    noetic = noetic_packages(yaml.safe_load(
        (ROSDISTRO / "noetic-distribution.yaml").read_text(encoding="utf-8")))
    return rules, noetic


def test_every_package_xml_key_resolves_for_ubuntu_focal(database, capsys) -> None:
    rules, noetic = database
    keys = package_keys(ROOT / "package.xml")
    assert keys
    with capsys.disabled():
        for key in keys:
            resolved = resolve(key, rules, noetic)
            print(f"rosdep focal: {key} -> {resolved}")
            assert resolved, f"rosdep key `{key}` does not resolve for ubuntu focal / Noetic"


def test_an_unknown_or_focal_less_key_fails(database) -> None:
    rules, noetic = database
    assert resolve("nlohmann-json3-dev", rules, noetic) is None  # a Debian name, not a key
    assert resolve("nlohmann-json-dev", rules, noetic) == "nlohmann-json3-dev"
    assert resolve("roscpp", rules, noetic) == "ros-noetic-roscpp"
    assert focal_packages({"ubuntu": {"focal": None, "*": ["x"]}}) is None
