"""Pieces of the replay page's browser tests (docs/VIEWER.md): Debian's Chromium driven by
Playwright, opening a page from a file and counting its console errors and requests; the
conventions of docs/INTERFACE.md written out here independently of the page's script; the data a
page embeds; screenshots compared pixel by pixel (Pillow).

Chromium comes from Debian (`apt-get install chromium`, which `bash .ci/setup` runs as root), never
from Playwright's own download; $CHROMIUM overrides /usr/bin/chromium.
"""

import base64
import io
import json
import os
import pathlib
import re
import tempfile

import numpy as np
import pytest
from PIL import Image

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
VIEWPORT = {"width": 1280, "height": 900}


def chromium_path() -> str:
    path = os.environ.get("CHROMIUM") or "/usr/bin/chromium"
    if not pathlib.Path(path).is_file():
        pytest.fail(
            f"no Chromium at {path}: run `bash .ci/setup` as root (it installs Debian's chromium), "
            "or `apt-get install chromium`, or set CHROMIUM"
        )
    return path


# Playwright's sync API runs one driver per thread: the browsers open at the same time share it.
_driver = {"playwright": None, "users": 0}


def _playwright():
    if _driver["playwright"] is None:
        from playwright.sync_api import sync_playwright

        _driver["playwright"] = sync_playwright().start()
    _driver["users"] += 1
    return _driver["playwright"]


def _release():
    _driver["users"] -= 1
    if _driver["users"] == 0:
        _driver["playwright"].stop()
        _driver["playwright"] = None


class Browser:
    """One headless Chromium with an empty profile; pages opened from files."""

    def __init__(self, extra_args=()):
        self._pw = _playwright()
        self._profile = tempfile.TemporaryDirectory(prefix="ballbot-view-chromium-")
        self.context = self._pw.chromium.launch_persistent_context(
            self._profile.name,
            executable_path=chromium_path(),
            headless=True,
            args=CHROMIUM_ARGS + list(extra_args),
            viewport=VIEWPORT,
        )

    def open(self, html: pathlib.Path):
        """The page of `html`, loaded until its hook is ready, with `page.errors` (console errors
        and uncaught exceptions) and `page.requests` (every request but the file itself, data:
        and blob:, all of them refused) collected from before the load."""
        page = self.context.new_page()
        url = html.resolve().as_uri()
        page.errors = []
        page.requests = []

        def on_console(m):
            if m.type == "error":
                page.errors.append(m.text)

        def route(r):
            if r.request.url == url:
                r.continue_()
            else:
                r.abort()

        page.on("console", on_console)
        page.on("pageerror", lambda e: page.errors.append(str(e)))
        page.on(
            "request",
            lambda r: None if r.url == url or r.url.startswith(("data:", "blob:")) else page.requests.append(r.url),
        )
        page.route("**/*", route)
        page.goto(url)
        page.wait_for_function("window.ballbotView && window.ballbotView.ready", timeout=30_000)
        return page

    def close(self):
        self.context.close()
        _release()
        self._profile.cleanup()


# --- The conventions, from docs/INTERFACE.md and docs/VIEWER.md, not from the page's script. ---


def body_rotation(theta_x, theta_y, theta_z):
    """Body-to-world rotation: the heading theta_z about the body axis, then the tilt that puts the
    body axis at (sin theta_y, sin theta_x, .) (centre of mass at x_k + l sin theta_y,
    y_k + l sin theta_x), by Rodrigues' formula."""
    u = np.array([np.sin(theta_y), np.sin(theta_x), 0.0])
    h = u[0] ** 2 + u[1] ** 2
    if h > 1:
        u[:2] /= np.sqrt(h)
    else:
        u[2] = np.sqrt(1 - h)
    axis = np.cross([0.0, 0.0, 1.0], u)
    s, c = np.linalg.norm(axis), u[2]
    tilt = np.eye(3)
    if s > 1e-15:
        k = axis / s
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        tilt = np.eye(3) + s * K + (1 - c) * K @ K
    cz, sz = np.cos(theta_z), np.sin(theta_z)
    heading = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return tilt @ heading


def wheel_frame(i, g):
    """Omni-wheel i (1-based) in the body frame: azimuth -(i-1) beta (clockwise from above),
    zenith angle alpha; its centre r_w beyond the contact point and its axis."""
    phi = -(i - 1) * g["beta"]
    sa, ca = np.sin(g["alpha"]), np.cos(g["alpha"])
    n = np.array([sa * np.cos(phi), sa * np.sin(phi), ca])
    return (g["r_k"] + g["r_w"]) * n, np.array([ca * np.cos(phi), ca * np.sin(phi), -sa])


def rotation_about(axis, angle):
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def rolled_ball(x, y, r_k):
    """The ball's rotation after each row, rolling without slip or spin: a step d turns it by
    |d| / r_k about z x d."""
    R = np.eye(3)
    out = [R]
    for k in range(1, len(x)):
        d = np.array([x[k] - x[k - 1], y[k] - y[k - 1], 0.0])
        dist = np.linalg.norm(d)
        if dist > 0:
            R = rotation_about(np.cross([0, 0, 1.0], d), dist / r_k) @ R
        out.append(R)
    return out


def quaternion_matrix(q):
    """three.js's [x, y, z, w] as a rotation matrix."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_angle(A, B):
    """The angle of the rotation between A and B [rad]."""
    c = (np.trace(A.T @ B) - 1) / 2
    return float(np.arccos(np.clip(c, -1, 1)))


# --- The data a page embeds. ---

DATA = re.compile(r'(<script type="application/json" id="ballbot-data">)(.*?)(</script>)', re.S)


def page_data(html: pathlib.Path) -> dict:
    """The page's data with its columns decoded (float32, time float64)."""
    d = json.loads(DATA.search(html.read_text()).group(2))
    d["time"] = np.frombuffer(base64.b64decode(d["time"]), "<f8")
    d["columns"] = {k: np.frombuffer(base64.b64decode(v), "<f4").astype(float) for k, v in d["columns"].items()}
    return d


def with_columns(html: pathlib.Path, out: pathlib.Path, change) -> pathlib.Path:
    """A copy of the page whose data columns are `change(columns)` (name -> array)."""
    text = html.read_text()
    m = DATA.search(text)
    d = json.loads(m.group(2))
    cols = {k: np.frombuffer(base64.b64decode(v), "<f4").copy() for k, v in d["columns"].items()}
    cols = change(cols)
    d["columns"] = {k: base64.b64encode(np.asarray(v, "<f4").tobytes()).decode() for k, v in cols.items()}
    out.write_text(text[: m.start(2)] + json.dumps(d) + text[m.end(2) :])
    return out


# --- Screenshots. ---


def changed_fraction(png_a: bytes, png_b: bytes, level=24) -> float:
    """The fraction of pixels whose colour differs by more than `level` in some channel."""
    a, b = (np.asarray(Image.open(io.BytesIO(p)).convert("RGB"), np.int32) for p in (png_a, png_b))
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.mean(np.max(np.abs(a - b), axis=2) > level))
