import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
# Reference data lives beside the checkout (../shared/reference); override with MDAO_REFERENCE.
REFERENCE = Path(os.environ.get("MDAO_REFERENCE", ROOT.parent / "shared" / "reference"))


@pytest.fixture(scope="session")
def reference_dir():
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE} (set MDAO_REFERENCE)")
    return REFERENCE
