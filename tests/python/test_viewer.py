"""The 3-D replay page (`out/<scenario>.html`, `ballbot view`) in a real browser: Debian's
Chromium, headless, driven by Playwright (docs/VIEWER.md).

- it loads from a file with no console error and no request;
- after seek(t) the body, centre of mass, ball, wheels and heading drawn by three.js are where the
  recorded angles at t put them, by the conventions of docs/INTERFACE.md computed here
  (viewer_helpers.py), not by the page's own code; pages with a flipped sign or swapped axes fail
  the same comparison;
- playing at 2x advances recorded time 2 s per wall-clock second (within 10 %);
- the scene at t = 2 s looks different from t = 0;
- a page made by `ballbot view` from an FMPy recording works, and shows its fall;
- a 60 s run at 125 Hz gives a page of at most 2 MB with every row; a longer one is thinned and
  keeps its push.

Run after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`;
UPDATE_FIGURES=1 also writes docs/figures/viewer.png (the README's screenshot).
"""

import os
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import write_csv

from interop_helpers import DEG, ROOT, ballbot_bin, loop_fmus, read_csv, run_ballbot
from viewer_helpers import (
    Browser,
    body_rotation,
    changed_fraction,
    page_data,
    quaternion_matrix,
    rolled_ball,
    rotation_angle,
    wheel_frame,
    with_columns,
)

# Drawn poses agree with the recording to float32 precision (the page's data are float32).
ANGLE_TOL = 1e-5  # rad
POSITION_TOL = 1e-6  # m
WHEEL_TOL = 1e-4  # rad (wheel angles grow to tens of rad)
BALL_TOL = 1e-4  # rad (the ball's rotation is integrated over the run)
MAX_PAGE_BYTES = 2 * 1024 * 1024


@pytest.fixture(scope="module")
def browser():
    b = Browser()
    yield b
    b.close()


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("viewer")


@pytest.fixture(scope="module")
def tilted(work):
    """`different_ball`: tilted 2 deg in both planes on a larger ball (r_k = 0.12 m), 5 s."""
    out = work / "scenario"
    run_ballbot("scenario", "different_ball", "--stop", 5, "--out", out)
    return out / "different_ball.csv", out / "different_ball.html"


@pytest.fixture(scope="module")
def fmpy_fall(work):
    """The plant alone in FMPy (Model Exchange, CVode) falling from a tilt in both planes while
    turning, written by fmpy.util.write_csv, and its page from `ballbot view`."""
    fmu = loop_fmus() / "BallbotPlant.fmu"
    r = simulate_fmu(
        str(fmu),
        fmi_type="ModelExchange",
        stop_time=1.0,
        output_interval=0.005,
        start_values={"theta_x": 3 * DEG, "theta_y": -2 * DEG, "theta_z": 0.5, "omega_z": 0.8},
    )
    csv = work / "fmpy_fall.csv"
    write_csv(str(csv), r)
    html = work / "fmpy_fall_page.html"
    subprocess.run([str(ballbot_bin()), "view", str(csv), "-o", str(html)], check=True, capture_output=True)
    return csv, html


def geometry(page):
    return page.evaluate("ballbotView.geometry")


def pose_errors(page, rec, times):
    """Largest differences between what the page draws after seek(t) and what the recording's
    angles and positions at t (linearly interpolated) give by the contract's conventions."""
    g = geometry(page)
    t_rec = rec["time"]
    at = lambda name, t: float(np.interp(t, t_rec, rec[name]))
    err = dict(body=0.0, com=0.0, ball_position=0.0, wheel_centre=0.0, wheel_axis=0.0, wheel_angle=0.0, heading=0.0)
    for t in times:
        p = page.evaluate("t => ballbotView.seek(t)", t)
        assert abs(p["time"] - t) < 1e-9, (p["time"], t)
        thx, thy, thz, x, y = (at(n, t) for n in ("theta_x", "theta_y", "theta_z", "x_k", "y_k"))
        R = body_rotation(thx, thy, thz)
        # three.js's matrices are column-major.
        drawn = np.array(p["body"]["matrix"]).reshape(4, 4).T
        err["body"] = max(err["body"], rotation_angle(drawn[:3, :3], R))
        err["body"] = max(err["body"], rotation_angle(quaternion_matrix(p["body"]["quaternion"]), R))
        centre = np.array([x, y, g["r_k"]])
        err["ball_position"] = max(err["ball_position"], np.abs(np.array(p["ball"]["position"]) - centre).max())
        com = np.array(p["com"])
        err["com"] = max(err["com"], np.abs(com - (centre + R @ [0, 0, g["l"]])).max())
        # The contract: centre of mass at x_k + l sin(theta_y), y_k + l sin(theta_x) (until the
        # body lies flat, where no axis has both).
        if np.sin(thx) ** 2 + np.sin(thy) ** 2 <= 1:
            planar = [x + g["l"] * np.sin(thy), y + g["l"] * np.sin(thx)]
            err["com"] = max(err["com"], np.abs(com[:2] - planar).max())
        for i, w in enumerate(p["wheels"], start=1):
            c, a = wheel_frame(i, g)
            err["wheel_centre"] = max(err["wheel_centre"], np.abs(np.array(w["centre"]) - (centre + R @ c)).max())
            err["wheel_axis"] = max(err["wheel_axis"], np.abs(np.array(w["axis"]) - R @ a).max())
            if f"psi_{i}" in rec:
                err["wheel_angle"] = max(err["wheel_angle"], abs(w["angle"] - at(f"psi_{i}", t)))
        err["heading"] = max(err["heading"], np.abs(np.array(p["heading"]) - [np.cos(thz), np.sin(thz)]).max())
    return err


def assert_pose_matches(err):
    assert err["body"] < ANGLE_TOL, err
    assert err["heading"] < ANGLE_TOL, err
    for k in ("com", "ball_position", "wheel_centre", "wheel_axis"):
        assert err[k] < POSITION_TOL, (k, err)
    assert err["wheel_angle"] < WHEEL_TOL, err


def times_of(rec, n=7):
    """Times across the run, on rows and between them."""
    t0, t1 = rec["time"][0], rec["time"][-1]
    return [float(t) for t in np.linspace(t0, t1, n)] + [float(t0 + 0.3137 * (t1 - t0))]


def test_a_scenario_page_loads_offline_without_errors(browser, tilted):
    csv, html = tilted
    page = browser.open(html)
    rec = read_csv(csv)
    info = page.evaluate("({webgl: ballbotView.webgl, rows: ballbotView.rows, t1: ballbotView.t1, stride: ballbotView.stride, fall: ballbotView.fall})")
    page.evaluate("ballbotView.play()")
    page.wait_for_timeout(500)
    page.evaluate("ballbotView.pause()")
    assert page.errors == []
    assert page.requests == []
    assert info["webgl"], "the 3-D scene did not start (no WebGL)"
    assert info["rows"] == len(rec["time"]) and info["stride"] == 1
    assert info["t1"] == rec["time"][-1]
    assert info["fall"] is None
    # The scenario's own ball (r_k = 0.12 m), not the default one.
    assert geometry(page)["r_k"] == 0.12
    page.close()


def test_drawn_pose_follows_the_recorded_angles(browser, tilted):
    csv, html = tilted
    page = browser.open(html)
    rec = read_csv(csv)
    # Both tilts move (equally here: the scenario is symmetric; the FMPy recording below, tilted
    # 3 and -2 deg and turning, is the one that tells swapped axes and the heading's sign).
    assert np.abs(rec["theta_x"]).max() > DEG and np.abs(rec["theta_y"]).max() > DEG
    assert_pose_matches(pose_errors(page, rec, times_of(rec)))
    # The sign in words: at t = 0 both tilts are +2 deg, so the centre of mass is drawn at +x and +y
    # of the ball centre.
    p = page.evaluate("ballbotView.seek(0)")
    assert p["com"][0] > p["ball"]["position"][0] + 0.005
    assert p["com"][1] > p["ball"]["position"][1] + 0.005
    assert page.errors == [] and page.requests == []
    page.close()


@pytest.mark.parametrize(
    "mutation",
    ["theta_x sign flipped", "theta_y sign flipped", "theta_x and theta_y swapped", "theta_z sign flipped"],
)
def test_a_page_with_a_wrong_sign_or_axis_fails_the_pose_check(browser, fmpy_fall, work, mutation):
    """The same comparison on a page whose data were changed as a wrong convention would change
    them: it must report the difference."""
    csv, html = fmpy_fall

    def change(c):
        c = dict(c)
        if mutation == "theta_x sign flipped":
            c["theta_x"] = -c["theta_x"]
        elif mutation == "theta_y sign flipped":
            c["theta_y"] = -c["theta_y"]
        elif mutation == "theta_x and theta_y swapped":
            c["theta_x"], c["theta_y"] = c["theta_y"], c["theta_x"]
        else:
            c["theta_z"] = -c["theta_z"]
        return c

    wrong = with_columns(html, work / f"wrong_{mutation.replace(' ', '_')}.html", change)
    page = browser.open(wrong)
    err = pose_errors(page, read_csv(csv), [0.0, 0.2, 0.4])
    assert err["body"] > 100 * ANGLE_TOL, err
    page.close()


def test_an_fmpy_recording_makes_a_page_that_shows_the_fall(browser, fmpy_fall):
    csv, html = fmpy_fall
    rec = read_csv(csv)
    page = browser.open(html)
    assert page.errors == [] and page.requests == []
    assert_pose_matches(pose_errors(page, rec, times_of(rec, 9)))
    # The fall: the first row whose tilt is beyond 20 deg, and where the ball was then.
    tilt = np.maximum(np.abs(rec["theta_x"]), np.abs(rec["theta_y"]))
    k = int(np.argmax(tilt > 20 * DEG))
    assert k > 0
    fall = page.evaluate("ballbotView.fall")
    assert fall["time"] == pytest.approx(rec["time"][k], abs=1e-12)
    assert fall["x"] == pytest.approx(rec["x_k"][k], abs=1e-12)
    assert fall["y"] == pytest.approx(rec["y_k"][k], abs=1e-12)
    drawn = page.evaluate("ballbotView.pose().fall")
    assert drawn[:2] == pytest.approx([fall["x"], fall["y"]], abs=1e-6)
    button = page.locator("#fall")
    assert button.is_visible()
    button.click()
    page.wait_for_timeout(100)
    assert page.evaluate("ballbotView.frameTime()") == pytest.approx(fall["time"], abs=1e-9)
    page.close()


def quaternion_rotation(qw, qx, qy, qz):
    """Body-to-world rotation of a scalar-first quaternion (docs/VIEWER.md, "Columns")."""
    return quaternion_matrix(np.array([qx, qy, qz, qw]) / np.linalg.norm([qw, qx, qy, qz]))


def test_a_recorded_quaternion_sets_the_body_orientation(browser, work):
    """A coupled 3-D plant's recording: the body is drawn by q_w..q_z, not by the angles (left at
    0 here), and its tilt beyond 20 deg is the fall."""
    t = np.arange(0, 2.0001, 0.01)
    tilt = np.radians(30) * t / 2  # 0 to 30 deg about a horizontal axis turning with time
    axis_angle = 0.7 + 0.5 * t
    heading = 0.4 * t
    q = []
    for a, th, h in zip(axis_angle, tilt, heading):
        # Tilt about (cos a, sin a, 0) after the heading h about z (Hamilton product).
        tq = np.array([np.cos(th / 2), np.cos(a) * np.sin(th / 2), np.sin(a) * np.sin(th / 2), 0.0])
        hq = np.array([np.cos(h / 2), 0.0, 0.0, np.sin(h / 2)])
        w1, x1, y1, z1 = tq
        w2, x2, y2, z2 = hq
        q.append([w1 * w2 - z1 * z2, x1 * w2 + y1 * z2, y1 * w2 - x1 * z2, w1 * z2 + z1 * w2])
    q = np.array(q)
    x, y = 0.1 * t, -0.05 * t
    csv = work / "quaternion.csv"
    cols = {"time": t, "theta_x": 0 * t, "theta_y": 0 * t, "theta_z": heading, "x_k": x, "y_k": y,
            "q_w": q[:, 0], "q_x": q[:, 1], "q_y": q[:, 2], "q_z": q[:, 3]}
    csv.write_text(",".join(f'"{k}"' for k in cols) + "\n" + "\n".join(",".join(repr(float(v[k])) for v in cols.values()) for k in range(len(t))) + "\n")
    html = work / "quaternion.html"
    subprocess.run([str(ballbot_bin()), "view", str(csv), "-o", str(html)], check=True, capture_output=True)
    page = browser.open(html)
    assert page.errors == [] and page.requests == []
    l = geometry(page)["l"]
    worst_body = worst_com = 0.0
    for k in (0, 37, 100, 150, 200):
        p = page.evaluate("t => ballbotView.seek(t)", float(t[k]))
        R = quaternion_rotation(*q[k])
        drawn = np.array(p["body"]["matrix"]).reshape(4, 4).T[:3, :3]
        worst_body = max(worst_body, rotation_angle(drawn, R))
        centre = np.array([x[k], y[k], geometry(page)["r_k"]])
        worst_com = max(worst_com, np.abs(np.array(p["com"]) - (centre + R @ [0, 0, l])).max())
    assert worst_body < ANGLE_TOL and worst_com < POSITION_TOL, (worst_body, worst_com)
    # The tilt passes 20 deg at t = 4/3 s: the first row beyond is t = 1.34 s.
    fall = page.evaluate("ballbotView.fall")
    assert fall["time"] == pytest.approx(1.34, abs=1e-9)
    page.close()


def test_the_ball_rolls_without_slip(browser, tilted):
    csv, html = tilted
    rec = read_csv(csv)
    page = browser.open(html)
    r_k = geometry(page)["r_k"]
    rolled = rolled_ball(rec["x_k"], rec["y_k"], r_k)
    worst = 0.0
    for k in np.linspace(0, len(rec["time"]) - 1, 9).astype(int):
        p = page.evaluate("t => ballbotView.seek(t)", float(rec["time"][k]))
        worst = max(worst, rotation_angle(quaternion_matrix(p["ball"]["quaternion"]), rolled[k]))
    assert worst < BALL_TOL
    # It did roll: the ball turned by more than the tolerance.
    assert rotation_angle(rolled[-1], np.eye(3)) > 100 * BALL_TOL
    page.close()


def test_playing_at_2x_advances_recorded_time_twice_as_fast(browser, tilted):
    _, html = tilted
    page = browser.open(html)
    page.evaluate("ballbotView.seek(0); ballbotView.setSpeed(2); ballbotView.play()")
    a = page.evaluate("[performance.now(), ballbotView.time(), ballbotView.frames]")
    page.wait_for_timeout(1500)
    b = page.evaluate("[performance.now(), ballbotView.time(), ballbotView.frames, ballbotView.frameTime()]")
    page.evaluate("ballbotView.pause()")
    rate = (b[1] - a[1]) / ((b[0] - a[0]) / 1000)
    assert rate == pytest.approx(2.0, rel=0.10)
    # Frames were drawn along the way, and the last one shows a time at most 0.25 s of wall
    # clock (0.5 s of recording) old: a frame of software WebGL on a loaded machine is 0.1 s.
    assert b[2] > a[2] + 3
    assert b[1] - 0.5 <= b[3] <= b[1]
    for bad in (0.05, 20, float("nan")):
        msg = page.evaluate("s => { try { ballbotView.setSpeed(s); return null } catch (e) { return e.message } }", bad)
        assert msg and "0.1 to 10" in msg, (bad, msg)
    assert page.errors == []
    page.close()


def scene_shot(page, t):
    page.evaluate("t => ballbotView.seek(t)", t)
    return page.locator("#scene canvas").screenshot()


def test_the_scene_at_2_s_differs_from_the_scene_at_0(browser, tilted):
    _, html = tilted
    page = browser.open(html)
    page.evaluate("document.getElementById('hud').hidden = true")
    at0, at2, at2_again = scene_shot(page, 0.0), scene_shot(page, 2.0), scene_shot(page, 2.0)
    assert changed_fraction(at2, at2_again) < 1e-4
    assert changed_fraction(at0, at2) > 2e-3
    page.close()


def test_without_webgl_the_plots_still_work_and_the_page_says_why(tilted):
    _, html = tilted
    b = Browser(["--disable-webgl"])
    try:
        page = b.open(html)
        assert page.evaluate("ballbotView.webgl") is False
        assert page.evaluate("ballbotView.pose()") is None
        message = page.locator("#scene-message")
        assert message.is_visible() and "WebGL" in message.inner_text()
        # Seeking still moves the plots' cursor and the clock.
        page.evaluate("ballbotView.seek(1.5)")
        assert page.locator("#clock").inner_text() == "t = 1.500 s"
        assert page.locator(".plot").count() == 4
        # three.js reports the missing context on the console; nothing is thrown.
        assert all("WebGL" in e for e in page.errors), page.errors
        assert page.requests == []
    finally:
        b.close()


def test_a_60_s_run_makes_a_page_under_2_mb_with_every_row(browser, work):
    out = work / "long"
    run_ballbot("scenario", "push", "--stop", 60, "--out", out, timeout=300)
    html = out / "push.html"
    size = html.stat().st_size
    assert size <= MAX_PAGE_BYTES, size
    d = page_data(html)
    assert d["rows"] == 7501 and d["stride"] == 1
    page = browser.open(html)
    assert page.errors == [] and page.requests == []
    # The 10 N push at 2 s is drawn as an arrow ending at the centre of mass, pointing +y.
    p = page.evaluate("ballbotView.seek(2.05)")
    assert p["push"] is not None
    assert p["push"]["direction"] == pytest.approx([0, 1, 0], abs=1e-6)
    assert page.evaluate("ballbotView.seek(5).push") is None
    page.close()


def test_a_longer_run_is_thinned_and_keeps_its_push(work):
    out = work / "thinned"
    run_ballbot("scenario", "pham_impulse", "--stop", 20, "--output-interval", 0.001, "--out", out, timeout=300)
    rec = read_csv(out / "pham_impulse.csv")
    d = page_data(out / "pham_impulse.html")
    assert len(rec["time"]) == 20001
    assert d["stride"] == 4 and d["rows"] <= 8192
    assert d["time"][-1] == rec["time"][-1]
    assert out.joinpath("pham_impulse.html").stat().st_size <= MAX_PAGE_BYTES
    # The 10 ms kick is 10 rows of the CSV and 2 or 3 of the page: its peak is kept.
    pushed = [f for f in ("F_x", "F_y") if f in rec and np.abs(rec[f]).max() > 0]
    assert pushed
    for f in pushed:
        assert np.abs(d["columns"][f]).max() == pytest.approx(np.abs(rec[f]).max(), rel=1e-6)


def test_view_names_missing_columns_in_one_line(work):
    csv = work / "no_heading.csv"
    csv.write_text('"time","theta_x","theta_y","x_k"\n0,0,0,0\n')
    p = subprocess.run([str(ballbot_bin()), "view", str(csv)], capture_output=True, text=True)
    assert p.returncode == 1
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "missing columns theta_z, y_k" in lines[0] and "no_heading.csv" in lines[0], p.stderr
    assert not csv.with_suffix(".html").exists()


@pytest.mark.skipif(os.environ.get("UPDATE_FIGURES") != "1", reason="UPDATE_FIGURES=1 writes docs/figures/viewer.png")
def test_update_the_readme_screenshot(browser, work):
    out = work / "figure"
    run_ballbot("scenario", "push", "--stop", 6, "--out", out)
    page = browser.open(out / "push.html")
    # 0.08 s into the 10 N push along +y, seen from the +x side so the push points right.
    page.evaluate("ballbotView.setCamera([0.95, -0.45, 0.5], [0, 0.03, 0.2]); ballbotView.seek(2.08)")
    page.wait_for_timeout(200)
    page.screenshot(path=str(ROOT / "docs" / "figures" / "viewer.png"), full_page=True)
    assert page.errors == []
    page.close()
