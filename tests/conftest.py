import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
# Reference data lives beside the checkout (../shared/reference); override with MDAO_REFERENCE.
REFERENCE = Path(os.environ.get("MDAO_REFERENCE", ROOT.parent / "shared" / "reference"))


def reference(*parts: str) -> Path:
    """A path under the reference data; the calling test skips with the reason when the data is absent.
    Every test that reads ../shared/reference goes through this (or the fixture below)."""
    path = REFERENCE.joinpath(*parts)
    if not REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE} (set MDAO_REFERENCE)")
    if not path.exists():
        pytest.skip(f"reference file {path} is missing")
    return path


@pytest.fixture(scope="session")
def reference_dir():
    return reference()


MINIMAL_DRIVER = "driver: {type: optimize, optimizer: SLSQP, maxiter: 30, tol: 1.0e-8}"


def minimal_study(path: Path, driver: str | None = None, **replace) -> Path:
    """tests/data/minimal_study.yaml written to `path` with an absolute aircraft path, optionally another
    driver line and further text replacements."""
    data = ROOT / "tests" / "data"
    text = (data / "minimal_study.yaml").read_text().replace("aircraft: minimal_valid.yaml",
                                                            f"aircraft: {data / 'minimal_valid.yaml'}")
    if driver is not None:
        text = text.replace(MINIMAL_DRIVER, driver)
    for old, new in replace.items():
        text = text.replace(old, new)
    path.write_text(text)
    return path


def elliptic_wing(aspect_ratio: float = 8.0, sections: int = 60, chordwise: int = 1, spanwise: int = 40,
                  controls=()):
    """(SurfaceGeometry, span) of an elliptic wing of unit root chord with a straight quarter-chord line,
    sections clustered at the tip (the analytic checks' planform)."""
    import numpy as np

    from components.geometry.surface import SurfaceGeometry

    b = aspect_ratio * np.pi / 4
    theta = np.linspace(0.0, np.pi / 2, sections)
    y = b / 2 * np.sin(theta)
    y[-1] = b / 2 * 0.9995
    c = np.sqrt(1 - (2 * y / b) ** 2)
    wing = SurfaceGeometry("wing", "wing", True, np.column_stack([-0.25 * c, y, 0 * y]), c, np.zeros(sections), (),
                           chordwise, spanwise, "cosine", tuple(controls))
    return wing, b


CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """Debian's Chromium driven by its ChromeDriver (make browser installs both), with the flags this
    machine's closed network needs; skipped, saying why, where either is missing."""
    if not (CHROMIUM and CHROMEDRIVER):
        pytest.skip("Chromium or ChromeDriver is not installed (Debian packages chromium, chromium-driver: make browser)")
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed (the test extra)")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", f"--user-data-dir={tmp_path_factory.mktemp('chromium')}",
                 "--window-size=1280,1800"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(120)
    yield driver
    driver.quit()
