"""The twin's physics tests run in $ADM_TWIN_VENV (PyBullet); adm_sim comes from the source."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT / "sim") not in sys.path:
    sys.path.insert(0, str(ROOT / "sim"))
