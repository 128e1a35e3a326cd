"""The web cockpit of `mdao fly`: one local page served by the standard library's HTTP server, the flight
computed here (mdao.fly.session) and drawn there.

The page asks for the next frame about 30 times a second, sending the stick, pedals and throttle; each
request flies the wall-clock time since the previous one (mdao.fly.session.MAX_CATCH_UP at most, so a
page that stalls slows the flight down instead of jumping it), and nothing flies while no page asks,
or while paused. Routes (JSON unless said):
- GET / : the page (mdao/fly/page.html);
- GET /api/info : the vehicle, its levers, the trim, the aircraft's outline in body axes (m);
- POST /api/step {pitch, roll, yaw, throttle, <a control with no axis>: its value, paused}: fly, return
  the instruments' frame;
- POST /api/reset : record the flight (in the background) and start a new one from the trim;
- POST /api/save : record the flight under way now;
- GET /api/flights : the recorded flights; GET /api/flights/NAME : one flight's frames, for replay.
Every flight is recorded on reset and when the server stops (mdao.fly.session.FlightSession.save).
"""
from __future__ import annotations

import json
import re
import threading
import time
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

from .session import RECORD_STEP, FlightSession, FlyError, recorded_flights

PAGE = Path(__file__).with_name("page.html")
MAX_BODY = 4096  # bytes: a step request is well under 200


def aircraft_outline(config: Path) -> list:
    """Each lifting surface's and body plate's outline, body axes (x forward, y right, z down) about the
    centre of mass, m: the page draws the aircraft from it."""
    from components.geometry.aircraft import aircraft_distributions, aircraft_meshes

    from ..config import load_aircraft

    ac = load_aircraft(config)
    meshes = aircraft_meshes(ac.surfaces, ac.si.bodies, ac.config.fidelity.aero.bodies,
                             distributions=aircraft_distributions(ac.surfaces))
    cg = np.asarray(ac.si.mass.cg, float)
    outlines = []
    for mesh in meshes:
        p = mesh.points
        ring = np.concatenate([p[0], p[1:, -1], p[-1, ::-1], p[::-1, 0]]) - cg  # geometry axes: x aft, z up
        outlines.append({"name": mesh.name, "body": mesh.role == "body",
                         "points": np.round(np.column_stack([-ring[:, 0], ring[:, 1], -ring[:, 2]]), 4).tolist()})
    return outlines


class Cockpit:
    """The session behind the page: one flight at a time, requests serialised by a lock."""

    def __init__(self, session: FlightSession, clock=time.monotonic):
        self.session = session
        self.clock = clock
        self.lock = threading.Lock()
        self.last_request: float | None = None
        self.saving: dict[str, threading.Thread] = {}
        self.saved: list[dict] = []
        self.errors: list[str] = []
        source = session.source
        vehicle = source.simulation.vehicle
        self.outline = aircraft_outline(source.file(vehicle.aircraft)) if vehicle.aircraft else []

    def info(self) -> dict:
        s = self.session
        trim = None
        if s.trim is not None:
            from ..studies.simulate import trim_summary

            trim = trim_summary(s.trim)
        return {"name": s.source.simulation.name, "file": str(s.source.path), "levers": {a: lv.as_dict() for a, lv in
                                                                                       s.levers.items()},
                "notes": s.notes, "trim": trim, "outline": self.outline, "record_step": RECORD_STEP,
                "frame": s.flight.frames[0], "results": str(s.folder)}

    def step(self, body: dict) -> dict:
        levers = self.session.levers
        inputs = {a: float(body[a]) for a in levers if isinstance(body.get(a), (int, float))}
        with self.lock:
            now = self.clock()
            elapsed = 0.0 if self.last_request is None else now - self.last_request
            self.last_request = now
            if body.get("paused"):
                elapsed = 0.0
            started = time.perf_counter()
            frame = self.session.fly(inputs, elapsed)
            f = self.session.flight
            return {**frame, "flight": f.number, "ended": f.ended, "asked": elapsed,
                    "compute": time.perf_counter() - started}

    def save(self, background: bool = False) -> dict:
        """Record the flight under way (in a thread with `background`: a reset does not wait for it)."""
        flight = self.session.flight
        if len(flight.states) < 2:
            return {"saved": None, "why": "the flight has not reached its first recorded time"}

        def work() -> dict:
            try:
                out = self.session.save(flight)
                self.saved.append(out)
                return out
            except Exception as exc:  # noqa: BLE001 - reported on the page and on stderr, never lost silently
                self.errors.append(f"flight {flight.number}: not recorded: {exc}")
                return {"saved": None, "why": self.errors[-1]}

        if not background:
            return work()
        thread = threading.Thread(target=work, name=f"record flight {flight.number}")
        self.saving[str(flight.number)] = thread
        thread.start()
        return {"saving": flight.number}

    def reset(self) -> dict:
        with self.lock:
            out = self.save(background=True)
            self.session.start()
            self.last_request = None
            return {**out, "frame": self.session.flight.frames[0], "flight": self.session.flight.number}

    def flights(self) -> dict:
        busy = [n for n, t in self.saving.items() if t.is_alive()]
        return {"flights": recorded_flights(self.session.folder), "saving": busy, "errors": self.errors}

    def flight_frames(self, name: str) -> dict | None:
        if not re.fullmatch(r"flight-\d{3,}", name):
            return None
        path = self.session.folder / name / "frames.json"
        return json.loads(path.read_text()) if path.is_file() else None

    def close(self):
        """Record the flight under way and wait for every recording to finish."""
        with self.lock:
            self.save(background=True)
        for thread in list(self.saving.values()):
            thread.join()


def handler_for(cockpit: Cockpit):
    class Handler(BaseHTTPRequestHandler):
        server_version = "mdao-fly"

        def log_message(self, format, *args):  # noqa: A002 - the base class's name; requests are not logged
            return

        def _send(self, status: int, body: bytes, kind: str):
            self.send_response(status)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _json(self, value, status: int = HTTPStatus.OK):
            self._send(status, json.dumps(value, allow_nan=False).encode(), "application/json")

        def do_GET(self):  # noqa: N802 - the base class's name
            if self.path in ("/", "/index.html"):
                return self._send(HTTPStatus.OK, PAGE.read_bytes(), "text/html; charset=utf-8")
            if self.path == "/api/info":
                return self._json(cockpit.info())
            if self.path == "/api/flights":
                return self._json(cockpit.flights())
            if self.path.startswith("/api/flights/"):
                frames = cockpit.flight_frames(self.path.rsplit("/", 1)[1])
                return self._json(frames) if frames is not None else self._json({"error": "no such flight"}, 404)
            if self.path == "/favicon.ico":
                return self._send(HTTPStatus.NO_CONTENT, b"", "image/x-icon")
            return self._json({"error": f"no route {self.path}"}, HTTPStatus.NOT_FOUND)

        def do_POST(self):  # noqa: N802
            length = int(self.headers.get("Content-Length") or 0)
            if length > MAX_BODY:
                return self._json({"error": "request too large"}, HTTPStatus.REQUEST_ENTITY_TOO_LARGE)
            try:
                body = json.loads(self.rfile.read(length) or b"{}")
                if not isinstance(body, dict):
                    raise ValueError("not an object")
            except ValueError as exc:
                return self._json({"error": f"bad request body: {exc}"}, HTTPStatus.BAD_REQUEST)
            try:
                if self.path == "/api/step":
                    return self._json(cockpit.step(body))
                if self.path == "/api/reset":
                    return self._json(cockpit.reset())
                if self.path == "/api/save":
                    with cockpit.lock:
                        return self._json(cockpit.save())
            except FlyError as exc:
                return self._json({"error": str(exc)}, HTTPStatus.CONFLICT)
            return self._json({"error": f"no route {self.path}"}, HTTPStatus.NOT_FOUND)

    return Handler


def serve(cockpit: Cockpit, host: str = "127.0.0.1", port: int = 8765) -> ThreadingHTTPServer:
    """The server, bound (port 0: any free port; server.server_address says which), not yet serving."""
    server = ThreadingHTTPServer((host, port), handler_for(cockpit))
    server.daemon_threads = True
    return server
