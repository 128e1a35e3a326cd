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

    # right pedal held (key X): the rudder moves to its trailing-edge sense for nose right, and back on release
    ActionChains(browser).move_to_element_with_offset(view, 0, 0).key_down("x").perform()
    wait.until(lambda d: d.execute_script("return window.mdaoFly.input.yaw") > 0.9)
    t2 = flight_time(cockpit)
    wait.until(lambda d: flight_time(cockpit) > t2 + 0.5)
    rudder = cockpit.session.levers["yaw"]
    assert cockpit.session.flight.frames[-1]["controls"]["yaw"] == pytest.approx(rudder.value(1.0), abs=0.5)
    ActionChains(browser).key_up("x").perform()
    wait.until(lambda d: d.execute_script("return window.mdaoFly.input.yaw") < 0.05)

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


def test_throttle_keys_on_a_powered_vehicle(browser, tmp_path):
    """The F-16 (configs/sim/f16_fly.yaml, the compiled loop): the up-arrow key held opens the throttle
    from its trimmed setting, the power lever follows, and the F-16 accelerates."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import WebDriverWait

    cockpit = Cockpit(FlightSession(load_simulation(CONFIGS / "sim" / "f16_fly.yaml"), tmp_path / "flights"))
    server = serve(cockpit, port=0)
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    try:
        browser.get(f"http://127.0.0.1:{server.server_address[1]}/")
        wait = WebDriverWait(browser, WAIT, poll_frequency=0.05)
        wait.until(lambda d: d.execute_script("return window.mdaoFly && window.mdaoFly.requests > 5"))
        lever = cockpit.session.levers["throttle"]
        start = cockpit.session.flight.frames[-1]
        assert start["controls"]["throttle"] == pytest.approx(lever.neutral)
        view = browser.find_element("id", "view")
        ActionChains(browser).move_to_element_with_offset(view, 0, 0).key_down("\ue013").perform()  # arrow up
        wait.until(lambda d: d.execute_script("return window.mdaoFly.input.throttle") > 0.95)
        ActionChains(browser).key_up("\ue013").perform()
        t0 = cockpit.session.flight.time
        wait.until(lambda d: cockpit.session.flight.time > t0 + 2.0)
        end = cockpit.session.flight.frames[-1]
        assert end["controls"]["throttle"] >= lever.lower + 0.95 * (lever.upper - lever.lower)
        assert end["tas"] > start["tas"] + 1.0
        assert browser.execute_script("return window.mdaoFly.errors") == []
    finally:
        server.shutdown()
        server.server_close()
        cockpit.close()


def test_the_server_refuses_bad_requests(tmp_path):
    """The cockpit's HTTP routes, without a browser: a body that is not a JSON object (400), one too large
    (413), an unknown route or flight (404), non-finite inputs (centred, never flown as NaN), and a path
    that tries to leave the flights folder (404)."""
    import json
    import urllib.error
    import urllib.request

    cockpit = Cockpit(FlightSession(load_simulation(CONFIGS / "asw24" / "glide.yaml"), tmp_path / "flights"))
    server = serve(cockpit, port=0)
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}"

    def post(path, body: bytes):
        request = urllib.request.Request(url + path, data=body, headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=30) as response:
                return response.status, json.loads(response.read())
        except urllib.error.HTTPError as err:
            return err.code, json.loads(err.read())

    def get(path):
        try:
            with urllib.request.urlopen(url + path, timeout=30) as response:
                return response.status
        except urllib.error.HTTPError as err:
            return err.code

    try:
        assert post("/api/step", b"[1, 2]")[0] == 400
        assert post("/api/step", b"{not json")[0] == 400
        assert post("/api/step", b"{" + b" " * 5000 + b"}")[0] == 413
        assert post("/api/nowhere", b"{}")[0] == 404
        status, frame = post("/api/step", b'{"pitch": NaN, "roll": Infinity}')
        assert status == 200 and frame["controls"]["pitch"] == pytest.approx(cockpit.session.levers["pitch"].neutral)
        assert frame["controls"]["roll"] == 0.0
        assert get("/api/flights/flight-999") == 404 and get("/api/flights/..%2F..%2Fetc") == 404
        assert get("/nowhere") == 404 and get("/") == 200
    finally:
        server.shutdown()
        server.server_close()
        cockpit.close()
