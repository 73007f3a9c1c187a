// The 3-D scene: floor grid with axes, the ball's trail, the ball (its markings roll with it),
// the body tilted by the recorded angles with its three omni-wheels turning, the heading arrow,
// the position reference, push arrows and the fall marker. World frame z up (docs/VIEWER.md).

import {
  AmbientLight,
  BoxGeometry,
  BufferGeometry,
  CanvasTexture,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  Float32BufferAttribute,
  GridHelper,
  Group,
  HemisphereLight,
  Line,
  LineBasicMaterial,
  Mesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  Quaternion,
  RingGeometry,
  Scene,
  SphereGeometry,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
} from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

import { wheelFrame } from "./kinematics.js";

const Z = new Vector3(0, 0, 1);
const Y = new Vector3(0, 1, 0);

// An arrow of solid parts (a shaft and a head) along its local +y, as three's ArrowHelper
// but thick enough to see; set() places its tail, direction and length.
class Arrow extends Group {
  constructor(color, radius) {
    super();
    const m = new MeshLambertMaterial({ color });
    this.radius = radius;
    this.shaft = new Mesh(new CylinderGeometry(radius, radius, 1, 12).translate(0, 0.5, 0), m);
    this.head = new Mesh(new ConeGeometry(2.5 * radius, 1, 16).translate(0, 0.5, 0), m);
    this.add(this.shaft, this.head);
  }

  set(tail, direction, length) {
    const head = Math.min(8 * this.radius, 0.4 * length);
    this.position.copy(tail);
    this.quaternion.setFromUnitVectors(Y, direction);
    this.shaft.scale.y = length - head;
    this.head.scale.y = head;
    this.head.position.y = length - head;
  }
}

// A cylinder along z (three's cylinders are along y).
function zCylinder(rTop, rBottom, height, segments = 24) {
  return new CylinderGeometry(rTop, rBottom, height, segments).rotateX(Math.PI / 2);
}

function material(color, extra = {}) {
  return new MeshLambertMaterial({ color, ...extra });
}

// The ball's markings: eight coloured gores and a white band, so that a turn about any
// horizontal axis shows.
function ballTexture() {
  const c = document.createElement("canvas");
  c.width = 512;
  c.height = 256;
  const g = c.getContext("2d");
  const colors = ["#d33", "#eee", "#36c", "#eee", "#d33", "#eee", "#36c", "#eee"];
  colors.forEach((col, k) => {
    g.fillStyle = col;
    g.fillRect((k * c.width) / 8, 0, c.width / 8, c.height);
  });
  g.fillStyle = "#222";
  g.fillRect(0, c.height / 2 - 10, c.width, 20);
  g.fillStyle = "#fc3";
  g.beginPath();
  g.arc(c.width / 16, c.height / 4, 22, 0, 2 * Math.PI);
  g.fill();
  const t = new CanvasTexture(c);
  t.colorSpace = SRGBColorSpace;
  return t;
}

// One omni-wheel: a hub, rollers round its rim, a coloured spoke that shows its angle, and the
// motor behind it. The returned group is placed at the wheel's centre with its z axis on the
// wheel's axis; `spin` turns about that axis by the wheel angle.
function omniWheel(rW, color) {
  const mount = new Group();
  const spin = new Group();
  mount.add(spin);
  const width = 0.3 * rW;
  spin.add(new Mesh(zCylinder(0.75 * rW, 0.75 * rW, width), material(color)));
  const rollers = 10;
  for (let k = 0; k < rollers; k++) {
    const a = (2 * Math.PI * k) / rollers;
    const roller = new Mesh(new CylinderGeometry(0.17 * rW, 0.17 * rW, 0.5 * rW, 10), material(0x222222));
    // A roller lies along the rim's tangent.
    roller.position.set(0.85 * rW * Math.cos(a), 0.85 * rW * Math.sin(a), 0);
    roller.rotation.z = a;
    spin.add(roller);
  }
  const spoke = new Mesh(new BoxGeometry(0.8 * rW, 0.18 * rW, 1.05 * width), material(0xffffff));
  spoke.position.x = 0.4 * rW;
  spin.add(spoke);
  const motor = new Mesh(zCylinder(0.45 * rW, 0.45 * rW, 1.4 * rW), material(0x888888));
  // Behind the wheel, towards the body.
  motor.position.z = -(width / 2 + 0.7 * rW);
  mount.add(motor);
  return { mount, spin };
}

// The body: lower plate, three posts, top plate, the centre-of-mass marker and a nose on the
// top plate pointing along the body's +x (the heading).
function body(g) {
  const group = new Group();
  const sa = Math.sin(g.alpha);
  const ca = Math.cos(g.alpha);
  const plateZ = (g.r_k + g.r_w) * ca + 0.035;
  const plateR = (g.r_k + g.r_w) * sa + 0.03;
  const topZ = Math.max(0.45, g.l + 0.12);
  const plate = new Mesh(zCylinder(plateR, plateR, 0.012, 3), material(0x9aa7b8, { transparent: true, opacity: 0.85 }));
  plate.position.z = plateZ;
  // A triangular plate with a corner between wheels 1 and 3.
  plate.rotation.z = g.beta / 2;
  group.add(plate);
  const top = new Mesh(zCylinder(0.11, 0.11, 0.012, 32), material(0x9aa7b8));
  top.position.z = topZ;
  group.add(top);
  for (let k = 0; k < 3; k++) {
    const a = (2 * Math.PI * k) / 3 + Math.PI / 3;
    const post = new Mesh(zCylinder(0.006, 0.006, topZ - plateZ, 8), material(0x666666));
    post.position.set(0.08 * Math.cos(a), 0.08 * Math.sin(a), (plateZ + topZ) / 2);
    group.add(post);
  }
  const com = new Mesh(new SphereGeometry(0.022, 20, 12), material(0xff8800, { emissive: 0x442200 }));
  com.position.z = g.l;
  group.add(com);
  const nose = new Mesh(new ConeGeometry(0.025, 0.07, 16), material(0xe0a000));
  nose.rotation.z = -Math.PI / 2;
  nose.position.set(0.11, 0, topZ);
  group.add(nose);
  return { group, com };
}

// The floor: a grid of 10 cm squares over the run's extent (at least 2 m), and the x (red)
// and y (green) axes from the origin.
function floor(data) {
  const xs = data.columns.x_k;
  const ys = data.columns.y_k;
  let r = 1;
  for (let k = 0; k < data.n; k++) r = Math.max(r, Math.abs(xs[k]) + 0.6, Math.abs(ys[k]) + 0.6);
  const size = 2 * Math.ceil(r);
  const group = new Group();
  const grid = new GridHelper(size, size * 10, 0x8899aa, 0xc8d0d8);
  grid.rotation.x = Math.PI / 2;
  group.add(grid);
  const axes = [
    [new Vector3(1, 0, 0), 0xdd2222],
    [new Vector3(0, 1, 0), 0x22aa22],
  ];
  for (const [dir, color] of axes) {
    const arrow = new Arrow(color, 0.004);
    arrow.set(new Vector3(0, 0, 0.004), dir, 0.5);
    group.add(arrow);
  }
  return group;
}

function line(points, color, opacity) {
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new Float32BufferAttribute(points, 3));
  return new Line(geometry, new LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
}

export class BallbotScene {
  constructor(container, data) {
    this.data = data;
    const g = data.geometry;
    this.g = g;
    this.renderer = new WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.appendChild(this.renderer.domElement);
    this.scene = new Scene();
    this.scene.background = new Color(0xf4f6f8);
    this.camera = new PerspectiveCamera(45, 1, 0.01, 200);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(0.75, -1.0, 0.62);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, g.r_k + 0.1);
    this.controls.update();

    this.scene.add(new HemisphereLight(0xffffff, 0x667788, 1.6));
    this.scene.add(new AmbientLight(0xffffff, 0.3));
    const sun = new DirectionalLight(0xffffff, 1.8);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.scene.add(floor(data));

    // The trail: the whole path faint, the part up to the current time strong.
    const path = new Float32Array(3 * data.n);
    for (let k = 0; k < data.n; k++) {
      path[3 * k] = data.columns.x_k[k];
      path[3 * k + 1] = data.columns.y_k[k];
      path[3 * k + 2] = 0.002;
    }
    this.scene.add(line(path, 0x3366cc, 0.25));
    this.trail = line(path, 0x3366cc, 1);
    this.scene.add(this.trail);

    this.ball = new Mesh(new SphereGeometry(g.r_k, 48, 32), new MeshLambertMaterial({ map: ballTexture() }));
    // The texture's poles on the ball's x axis, so its gores show the usual roll about y.
    this.ball.geometry.rotateZ(Math.PI / 2);
    this.scene.add(this.ball);

    const b = body(g);
    this.body = b.group;
    this.com = b.com;
    this.scene.add(this.body);
    const colors = [0xdd2222, 0x22aa22, 0x2255dd];
    this.wheels = [0, 1, 2].map((i) => {
      const f = wheelFrame(i, g);
      const w = omniWheel(g.r_w, colors[i]);
      w.mount.position.fromArray(f.centre);
      w.mount.quaternion.setFromUnitVectors(Z, new Vector3().fromArray(f.axis));
      this.body.add(w.mount);
      return { ...w, frame: f };
    });

    this.heading = new Arrow(0xe0a000, 0.006);
    this.scene.add(this.heading);
    this.headingRef = new Arrow(0x999999, 0.004);
    this.headingRef.visible = false;
    this.scene.add(this.headingRef);

    this.reference = new Group();
    const ring = new Mesh(new RingGeometry(0.05, 0.065, 40), material(0x9933cc, { side: 2 }));
    this.reference.add(ring);
    for (const a of [0, Math.PI / 2]) {
      const bar = new Mesh(new BoxGeometry(0.16, 0.008, 0.002), material(0x9933cc));
      bar.rotation.z = a;
      this.reference.add(bar);
    }
    this.reference.visible = data.has("x_ref") || data.has("y_ref");
    this.scene.add(this.reference);

    this.push = new Arrow(0xcc00cc, 0.008);
    this.push.visible = false;
    this.scene.add(this.push);

    if (data.fall) {
      const mark = new Group();
      for (const a of [Math.PI / 4, -Math.PI / 4]) {
        const bar = new Mesh(new BoxGeometry(0.3, 0.025, 0.004), material(0xdd0000));
        bar.rotation.z = a;
        mark.add(bar);
      }
      mark.add(new Mesh(new RingGeometry(0.13, 0.15, 40), material(0xdd0000, { side: 2 })));
      mark.position.set(data.fall.x, data.fall.y, 0.003);
      this.fallMark = mark;
      this.scene.add(mark);
    }
    this.resize();
  }

  resize() {
    const el = this.renderer.domElement.parentElement;
    const w = Math.max(el.clientWidth, 1);
    const h = Math.max(el.clientHeight, 1);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // Puts everything where the pose says (see main.js, pose()).
  update(p, follow) {
    const g = this.g;
    const ballCentre = new Vector3(p.x, p.y, g.r_k);
    if (follow) {
      const delta = ballCentre.clone().setZ(g.r_k + 0.1).sub(this.controls.target);
      this.camera.position.add(delta);
      this.controls.target.add(delta);
      this.controls.update();
    }
    this.ball.position.copy(ballCentre);
    this.ball.quaternion.fromArray(p.ball);
    this.body.position.copy(ballCentre);
    this.body.quaternion.fromArray(p.body);
    this.wheels.forEach((w, i) => {
      w.spin.rotation.z = p.wheels[i];
    });
    this.trail.geometry.setDrawRange(0, p.row + 1);
    // From the ball's edge, so the ball does not hide it.
    const dir = new Vector3(Math.cos(p.heading), Math.sin(p.heading), 0);
    this.heading.set(new Vector3(p.x, p.y, 0.008).addScaledVector(dir, g.r_k), dir, 0.25);
    if (p.headingRef !== null) {
      this.headingRef.visible = true;
      const ref = new Vector3(Math.cos(p.headingRef), Math.sin(p.headingRef), 0);
      this.headingRef.set(new Vector3(p.x, p.y, 0.005).addScaledVector(ref, g.r_k), ref, 0.3);
    }
    if (this.reference.visible) this.reference.position.set(p.xRef, p.yRef, 0.003);
    this.scene.updateMatrixWorld(true);
    const f = Math.hypot(p.fx, p.fy);
    this.push.visible = f > 1e-6;
    if (this.push.visible) {
      // The arrow ends at the centre of mass, where the force acts: 3 cm per newton, 8-60 cm.
      const len = Math.min(Math.max(0.03 * f, 0.08), 0.6);
      const d = new Vector3(p.fx / f, p.fy / f, 0);
      const com = this.com.getWorldPosition(new Vector3());
      this.push.set(com.addScaledVector(d, -len), d, len);
      this.push.updateMatrixWorld(true);
    }
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // What is drawn, read back from the scene's objects (the test hook, docs/VIEWER.md).
  drawn() {
    const v = (o) => o.getWorldPosition(new Vector3()).toArray();
    const q = (o) => o.getWorldQuaternion(new Quaternion()).toArray();
    return {
      body: { position: v(this.body), quaternion: q(this.body), matrix: this.body.matrixWorld.toArray() },
      com: v(this.com),
      ball: { position: v(this.ball), quaternion: q(this.ball) },
      wheels: this.wheels.map((w) => ({
        centre: v(w.mount),
        axis: new Vector3(0, 0, 1).applyQuaternion(w.mount.getWorldQuaternion(new Quaternion())).toArray(),
        angle: w.spin.rotation.z,
      })),
      heading: new Vector3(0, 1, 0).applyQuaternion(this.heading.quaternion).toArray().slice(0, 2),
      reference: this.reference.visible ? v(this.reference) : null,
      push: this.push.visible
        ? { tail: v(this.push), direction: new Vector3(0, 1, 0).applyQuaternion(this.push.quaternion).toArray() }
        : null,
      fall: this.fallMark ? v(this.fallMark) : null,
    };
  }
}
