// The replay page: reads the embedded recording, builds the scene and the plots, runs the
// clock, and exposes window.ballbotView for tests and scripts (docs/VIEWER.md, "Test hook").

import { locate, readData, valueAt } from "./data.js";
import { bodyQuaternion, quaternionColumns, rollBall } from "./kinematics.js";
import { Player } from "./player.js";
import { Plots } from "./plots.js";
import { BallbotScene } from "./scene.js";

const DEG = 180 / Math.PI;

function slerp(q, i, j, f) {
  // Quaternions of rows i and j (4 floats each in q), f of the way; nlerp with the shorter arc
  // (rows are close, so this is slerp to well below a pixel).
  let dot = 0;
  for (let k = 0; k < 4; k++) dot += q[4 * i + k] * q[4 * j + k];
  const s = dot < 0 ? -1 : 1;
  const out = [0, 1, 2, 3].map((k) => (1 - f) * q[4 * i + k] + f * s * q[4 * j + k]);
  const n = Math.hypot(...out);
  return out.map((v) => v / n);
}

// Everything the scene shows at time t, interpolated between the recorded rows.
function poser(data) {
  const c = data.columns;
  const ball = rollBall(c.x_k, c.y_k, data.geometry.r_k);
  let body = null;
  if (data.has("q_w")) {
    body = new Float64Array(4 * data.n);
    for (let k = 0; k < data.n; k++) body.set(quaternionColumns(c.q_w[k], c.q_x[k], c.q_y[k], c.q_z[k]), 4 * k);
  }
  return (t) => {
    const at = locate(data.time, t);
    const v = (name) => valueAt(c[name], at);
    const opt = (name, otherwise) => (data.has(name) ? v(name) : otherwise);
    const next = Math.min(at.i + 1, data.n - 1);
    const thetaX = v("theta_x");
    const thetaY = v("theta_y");
    const thetaZ = v("theta_z");
    return {
      t,
      row: at.i,
      x: v("x_k"),
      y: v("y_k"),
      thetaX,
      thetaY,
      thetaZ,
      body: body ? slerp(body, at.i, next, at.f) : bodyQuaternion(thetaX, thetaY, thetaZ),
      ball: slerp(ball, at.i, next, at.f),
      wheels: [1, 2, 3].map((i) => opt(`psi_${i}`, 0)),
      heading: thetaZ,
      headingRef: opt("theta_z_ref", null),
      xRef: opt("x_ref", 0),
      yRef: opt("y_ref", 0),
      fx: opt("F_x", 0),
      fy: opt("F_y", 0),
    };
  };
}

// Fixed decimals without "-0.000".
function fixed(v, digits) {
  const s = v.toFixed(digits);
  return Number(s) === 0 ? (0).toFixed(digits) : s;
}

function text(id, s) {
  document.getElementById(id).textContent = s;
}

function start() {
  // Milliseconds since the navigation started at each stage of the load (docs/VIEWER.md).
  const timing = { script: performance.now() };
  const hook = { ready: false, frames: 0, firstFrameMs: null, webgl: false, timing };
  window.ballbotView = hook;
  const data = readData(JSON.parse(document.getElementById("ballbot-data").textContent));
  timing.data = performance.now();
  const pose = poser(data);
  const player = new Player(data.t0, data.t1);

  text("title", data.title || "ballbot replay");
  text("description", data.description || "");
  const thinned = data.stride > 1 ? `, shown every ${data.stride} rows` : "";
  text(
    "facts",
    `${(data.t1 - data.t0).toFixed(3)} s, ${data.sourceRows} rows${thinned}; peak tilt ${(data.peakTilt * DEG).toFixed(2)} deg`,
  );
  const fallButton = document.getElementById("fall");
  if (data.fall) {
    const f = data.fall;
    fallButton.hidden = false;
    fallButton.textContent = `fell at t = ${f.time.toFixed(3)} s, x = ${f.x.toFixed(3)} m, y = ${f.y.toFixed(3)} m (tilt beyond ${(data.fallLimit * DEG).toFixed(0)} deg)`;
  }

  let scene = null;
  const sceneBox = document.getElementById("scene");
  try {
    scene = new BallbotScene(sceneBox, data);
    hook.webgl = true;
    timing.scene = performance.now();
  } catch (e) {
    const m = document.getElementById("scene-message");
    m.hidden = false;
    m.textContent = `The 3-D view needs WebGL, which this browser did not give (${e.message}); the plots below work without it.`;
  }

  const slider = document.getElementById("slider");
  slider.min = data.t0;
  slider.max = data.t1;
  const playButton = document.getElementById("play");
  const speed = document.getElementById("speed");
  const follow = document.getElementById("follow");
  let shown = null;
  let dirty = true;

  const plots = new Plots(document.getElementById("plots"), data, (t) => {
    player.seek(t);
    dirty = true;
  });
  timing.plots = performance.now();

  function show(t) {
    const p = pose(t);
    if (scene) {
      scene.update(p, follow.checked);
      scene.render();
    }
    plots.cursor(t);
    slider.value = t;
    text("clock", `t = ${t.toFixed(3)} s`);
    const tilt = Math.max(Math.abs(p.thetaX), Math.abs(p.thetaY)) * DEG;
    const push = Math.hypot(p.fx, p.fy);
    text(
      "hud",
      `tilt ${fixed(tilt, 2)} deg   heading ${fixed(p.heading * DEG, 1)} deg   ball ${fixed(p.x, 3)}, ${fixed(p.y, 3)} m` +
        (push > 1e-6 ? `   push ${push.toFixed(1)} N` : ""),
    );
    playButton.textContent = player.playing ? "pause" : "play";
    shown = t;
    dirty = false;
    hook.frames += 1;
    if (hook.firstFrameMs === null) {
      hook.firstFrameMs = performance.now();
      timing.firstFrame = hook.firstFrameMs;
      hook.ready = true;
    }
  }

  function frame() {
    const t = player.time();
    if (dirty || t !== shown) show(t);
    requestAnimationFrame(frame);
  }

  const toggle = () => {
    if (player.playing) player.pause();
    else player.play();
    dirty = true;
  };
  playButton.addEventListener("click", toggle);
  slider.addEventListener("input", () => {
    player.seek(Number(slider.value));
    dirty = true;
  });
  speed.addEventListener("change", () => player.setSpeed(Number(speed.value)));
  follow.addEventListener("change", () => (dirty = true));
  fallButton.addEventListener("click", () => {
    player.pause();
    player.seek(data.fall.time);
    dirty = true;
  });
  document.getElementById("reset").addEventListener("click", () => {
    if (!scene) return;
    const p = pose(player.time());
    scene.controls.target.set(p.x, p.y, data.geometry.r_k + 0.1);
    scene.camera.position.set(p.x + 0.75, p.y - 1.0, 0.62);
    scene.controls.update();
    dirty = true;
  });
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    if (e.key === " ") {
      e.preventDefault();
      toggle();
    } else if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
      // One recorded row forward or back.
      const at = locate(data.time, player.time());
      const i = e.key === "ArrowRight" ? Math.min(at.i + 1, data.n - 1) : Math.max(at.f > 0 ? at.i : at.i - 1, 0);
      player.pause();
      player.seek(data.time[i]);
      dirty = true;
    }
  });
  if (scene) scene.controls.addEventListener("change", () => (dirty = true));
  window.addEventListener("resize", () => {
    if (scene) scene.resize();
    plots.draw();
    dirty = true;
  });

  Object.assign(hook, {
    t0: data.t0,
    t1: data.t1,
    rows: data.n,
    sourceRows: data.sourceRows,
    stride: data.stride,
    geometry: data.geometry,
    fall: data.fall,
    // Seeks and draws at once; returns what is drawn (pose()).
    seek(t) {
      player.seek(t);
      show(player.time());
      return hook.pose();
    },
    time: () => player.time(),
    frameTime: () => shown,
    play() {
      player.play();
      dirty = true;
    },
    pause() {
      player.pause();
      dirty = true;
    },
    setSpeed(s) {
      player.setSpeed(s);
      speed.value = String(s);
    },
    speed: () => player.rate,
    // Puts the camera at `position` looking at `target` (world frame) and stops following.
    setCamera(position, target) {
      if (!scene) return;
      follow.checked = false;
      scene.camera.position.fromArray(position);
      scene.controls.target.fromArray(target);
      scene.controls.update();
      show(player.time());
    },
    playing: () => player.playing,
    // The poses as the scene's objects hold them (world frame, z up), read back from three.js.
    pose: () => (scene ? { time: shown, ...scene.drawn() } : null),
  });
  show(player.time());
  requestAnimationFrame(frame);
}

try {
  start();
} catch (e) {
  const m = document.getElementById("scene-message");
  m.hidden = false;
  m.textContent = `This page could not show the recording: ${e.message}`;
  throw e;
}
