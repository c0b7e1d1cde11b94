"""Make the repository's Python modules importable without a sourced workspace."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
for path in (ROOT / "adm_planner", ROOT / "adm_drone_bridge", ROOT / "adm_msgs", ROOT / "scripts"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))
