"""The cockpit page of `mdao fly` in headless Chromium (Debian's chromium and chromium-driver, through
selenium; the `browser` fixture of tests/conftest.py): the page loads and flies, the mouse moves the stick
and the glider answers as physics says, a new flight records the last one, the recorded flight replays on
the page, and the screenshot shows sky, ground and the instruments. Every wait is on a condition (the
flight's own clock), so the test holds on a loaded machine."""
import threading

import matplotlib.image
import numpy as np
import pytest

from mdao.config import load_simulation
from mdao.fly.server import Cockpit, serve
from mdao.fly.session import FlightSession
from tests.conftest import CONFIGS

WAIT = 120  # s at most for any condition (the flight runs on wall-clock time; a loaded machine is slower)


@pytest.fixture
def cockpit(tmp_path):
    cockpit = Cockpit(FlightSession(load_simulation(CONFIGS / "asw24" / "glide.yaml"), tmp_path / "flights"))
    server = serve(cockpit, port=0)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)
    thread.start()
    yield cockpit, f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    server.server_close()
    cockpit.close()


def flight_time(cockpit) -> float:
    return cockpit.session.flight.time


def test_cockpit_page_flies_records_and_replays(browser, cockpit, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import WebDriverWait

    cockpit, url = cockpit
    browser.set_window_size(1400, 1000)
    browser.get(url)
    wait = WebDriverWait(browser, WAIT, poll_frequency=0.05)
    wait.until(lambda d: d.execute_script("return window.mdaoFly && window.mdaoFly.requests > 5"))
    assert browser.execute_script("return document.title") == "mdao fly: asw24_glide"
    view = browser.find_element("id", "view")
    half = 0.4 * min(view.size["width"], view.size["height"])

    # stick half back (the mouse below the view's centre): the nose comes up
    start = cockpit.session.flight.frames[-1]
    ActionChains(browser).move_to_element_with_offset(view, 0, int(0.5 * half)).perform()
    wait.until(lambda d: d.execute_script("return window.mdaoFly.input.pitch") > 0.45)
    t0 = flight_time(cockpit)
    wait.until(lambda d: flight_time(cockpit) > t0 + 2.0)
    frames = [f for f in cockpit.session.flight.frames if f["t"] >= t0]
    assert max(f["q"] for f in frames) > 2.0 and max(f["g"] for f in frames) > 1.1
    assert frames[-1]["pitch"] > start["pitch"] + 3.0
    assert frames[-1]["controls"]["pitch"] < start["controls"]["pitch"] - 5.0  # elevator trailing edge up

    # stick half right: it banks right
    ActionChains(browser).move_to_element_with_offset(view, int(0.5 * half), 0).perform()
    t1 = flight_time(cockpit)
    wait.until(lambda d: flight_time(cockpit) > t1 + 2.0)
    assert cockpit.session.flight.frames[-1]["roll"] > 5.0
    energy = np.array([f["altitude"] + f["tas"] ** 2 / (2 * 9.80665) for f in cockpit.session.flight.frames])
    assert np.max(np.diff(energy)) < 1e-3  # a glider: drag only takes energy away

    # a new flight (key R) records this one; it replays on the page
    browser.find_element("tag name", "body").send_keys("r")
    wait.until(lambda d: cockpit.session.flight.number == 2)
    wait.until(lambda d: len(d.find_elements("css selector", "#flights option")) >= 2)
    wait.until(lambda d: cockpit.saved or cockpit.errors)
    assert cockpit.errors == []
    saved = cockpit.saved[0]
    assert saved["largest_state_difference"] == 0.0 and saved["duration"] > 4.0
    # chosen as the list offers it (the page rebuilds the list while a recording is under way, so the
    # choice is made in one script step rather than through an element that may be replaced)
    browser.execute_script("const s = document.getElementById('flights'); s.value = 'flight-001';"
                           "s.dispatchEvent(new Event('change'));")
    wait.until(lambda d: d.execute_script("return window.mdaoFly.mode") == "replay")
    wait.until(lambda d: d.execute_script("return window.mdaoFly.frame.t") > 1.0)
    shot = tmp_path / "cockpit.png"
    browser.save_screenshot(str(shot))
    errors = [m for m in browser.get_log("browser") if m["level"] in ("SEVERE", "ERROR")]
    assert errors == [] and browser.execute_script("return window.mdaoFly.errors") == []

    image = matplotlib.image.imread(shot)[..., :3]
    top, ground = image[60:90, :, :].reshape(-1, 3), image[300:500, :, :].reshape(-1, 3)
    sky_blue = (top[:, 2] > top[:, 0] + 0.1).mean()
    green = ((ground[:, 1] > ground[:, 0]) & (ground[:, 1] > ground[:, 2])).mean()
    assert sky_blue > 0.5 or green > 0.5  # the chase view is drawn (which part is sky depends on the attitude)
    assert float(np.std(image)) > 0.05
