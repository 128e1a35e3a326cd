"""The report page of a results folder (`mdao report`, written by `mdao run` and `mdao compare`), loaded
in headless Chromium as a reader would load it: no console error, every image drawn, every link to a
file that is there, and a screenshot that shows the page."""
import re
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from mdao.cli import main
from mdao.report.page import MAX_ROWS, write_page
from tests.conftest import CONFIGS, minimal_study

class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.targets = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "a" and not attrs.get("href", "#").startswith("#"):
            self.targets.append(attrs["href"])
        if tag == "img":
            self.targets.append(attrs["src"])


def links_of(page: Path) -> list[str]:
    parser = _Links()
    parser.feed(page.read_text())
    return parser.targets


@pytest.fixture(scope="module")
def study_folder(tmp_path_factory):
    """A finished optimisation of the minimal study: case database, summary, history plot, DSM, N2."""
    folder = tmp_path_factory.mktemp("study")
    study = minimal_study(folder / "study.yaml")
    assert main(["run", str(study), "--out", str(folder / "out")]) == 0
    return folder / "out"


@pytest.fixture(scope="module")
def compare_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("compare")
    assert main(["compare", str(CONFIGS / "p92j"), str(CONFIGS / "asw24"), "--alpha", "2", "--out", str(folder)]) == 0
    return folder


def check_in_browser(driver, page: Path, shot: Path) -> dict:
    """Load the page and wait for it to finish (document.readyState, the condition, not a sleep); return
    what the reader sees: the console's messages, each image's state, the section headings."""
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get(page.resolve().as_uri())
    WebDriverWait(driver, 120).until(lambda d: d.execute_script("return document.readyState") == "complete")
    WebDriverWait(driver, 120).until(lambda d: d.execute_script(
        "return Array.from(document.images).every(i => i.complete)"))
    seen = {"console": driver.get_log("browser"),
            "images": driver.execute_script(
                "return Array.from(document.images).map(i => [i.getAttribute('src'), i.naturalWidth, i.naturalHeight])"),
            "headings": driver.execute_script("return Array.from(document.querySelectorAll('h2')).map(h => h.textContent)")}
    driver.save_screenshot(str(shot))
    return seen


def assert_page_reads(seen: dict, folder: Path, shot: Path):
    errors = [m for m in seen["console"] if m["level"] in ("SEVERE", "ERROR")]
    assert errors == []
    assert seen["images"] and all(w > 100 and h > 100 for _, w, h in seen["images"]), seen["images"]
    drawn = {src for src, _, _ in seen["images"]}
    assert drawn >= {p.name for p in folder.glob("*.png")}  # every figure of the folder is on the page
    image = matplotlib.image.imread(shot)
    assert image.shape[1] == 1280 and image.shape[0] > 600
    assert float(np.std(image[..., :3])) > 0.05  # not a blank page


def test_study_page_in_chromium(browser, study_folder, tmp_path):
    """`mdao run`'s folder: its page has the study's table, the history plot, the design structure
    matrix with a link to the N2 page drawn from the study's model, and links to the case database."""
    page = study_folder / "index.html"
    assert page.is_file()
    seen = check_in_browser(browser, page, tmp_path / "study.png")
    assert_page_reads(seen, study_folder, tmp_path / "study.png")
    assert {"Study results", "Figures", "Design structure matrix", "Files"} <= set(seen["headings"])
    targets = links_of(page)
    assert "cases.sql" in targets and "n2.html" in targets and "history.png" in targets
    assert all((study_folder / t).exists() for t in targets)


def test_compare_page_in_chromium(browser, compare_folder, tmp_path):
    """`mdao compare`'s folder: the comparison document rendered (its tables as HTML tables), the
    spanwise plots, each configuration's DSM and N2 page, the CSV tables."""
    page = compare_folder / "index.html"
    seen = check_in_browser(browser, page, tmp_path / "compare.png")
    assert_page_reads(seen, compare_folder, tmp_path / "compare.png")
    assert "Configuration comparison: p92j, asw24" in seen["headings"]
    text = page.read_text()
    assert "<table>" in text and "Design structure matrix: p92j" in text and "Design structure matrix: asw24" in text
    targets = links_of(page)
    assert {"n2_p92j.html", "n2_asw24.html", "coefficients.csv"} <= set(targets)
    assert all((compare_folder / t).exists() for t in targets)


def test_report_verb_rebuilds_a_page_from_any_folder(tmp_path, capsys):
    """`mdao report DIR` on a folder of plain files: a long CSV is cut at MAX_ROWS rows with a link to
    the whole file, names are escaped, a subfolder is linked; a missing folder is a one-line exit 2."""
    rows = "\n".join(f"{i},{i * i}" for i in range(MAX_ROWS + 5))
    (tmp_path / "squares.csv").write_text("n,n2\n" + rows + "\n")
    (tmp_path / "a<b>.txt").write_text("x")
    (tmp_path / "sub").mkdir()
    assert main(["report", str(tmp_path), "--title", "Plain <folder>"]) == 0
    text = (tmp_path / "index.html").read_text()
    assert f"(first {MAX_ROWS} of {MAX_ROWS + 5} rows)" in text
    assert len(re.findall(r"<tr><td>", text)) >= MAX_ROWS
    assert "Plain &lt;folder&gt;" in text and "a&lt;b&gt;.txt" in text and "<b>" not in text
    assert 'href="sub"' in text
    capsys.readouterr()
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert "no such folder" in capsys.readouterr().err
    assert write_page(tmp_path) == tmp_path / "index.html"
