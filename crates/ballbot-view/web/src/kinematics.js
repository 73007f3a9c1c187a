// The conventions of docs/INTERFACE.md turned into poses (docs/VIEWER.md, "Conventions").
// World frame: x, y on the floor, z up; quaternions are [x, y, z, w] (three.js's order) and
// rotate body-frame vectors into the world frame.

// The body's axis (unit vector from the ball centre towards the centre of mass) for the planar
// tilts: the centre of mass is at x_k + l sin(theta_y), y_k + l sin(theta_x), so a positive
// theta_x leans to +y (a negative rotation about x) and a positive theta_y to +x (a positive
// rotation about y). Past a horizontal lean (sin^2 + sin^2 > 1) the axis stays horizontal.
export function bodyAxis(thetaX, thetaY) {
  let ux = Math.sin(thetaY);
  let uy = Math.sin(thetaX);
  const h = ux * ux + uy * uy;
  if (h > 1) {
    const s = 1 / Math.sqrt(h);
    ux *= s;
    uy *= s;
    return [ux, uy, 0];
  }
  return [ux, uy, Math.sqrt(1 - h)];
}

function multiply(a, b) {
  const [ax, ay, az, aw] = a;
  const [bx, by, bz, bw] = b;
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

function normalize(q) {
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  return n > 0 ? q.map((v) => v / n) : [0, 0, 0, 1];
}

// The shortest rotation taking +z to the unit vector u.
function swing(u) {
  // q = (z x u, 1 + z.u) normalized; at u = -z any horizontal axis does.
  if (u[2] < -1 + 1e-12) return [1, 0, 0, 0];
  return normalize([-u[1], u[0], 0, 1 + u[2]]);
}

// Rotation by angle about +z.
function twist(angle) {
  return [0, 0, Math.sin(angle / 2), Math.cos(angle / 2)];
}

// Body orientation from the recorded angles: first the heading theta_z about the body's own
// axis, then the tilt that puts the axis at bodyAxis(theta_x, theta_y).
export function bodyQuaternion(thetaX, thetaY, thetaZ) {
  return multiply(swing(bodyAxis(thetaX, thetaY)), twist(thetaZ));
}

// Body orientation from recorded quaternion columns (q_w, q_x, q_y, q_z: body to world).
export function quaternionColumns(qw, qx, qy, qz) {
  return normalize([qx, qy, qz, qw]);
}

// Omni-wheel i (0-based) in the body frame: wheel 1 on the x axis, wheel i at azimuth
// -(i-1) beta seen from above (clockwise), touching the ball at zenith angle alpha; its centre
// is r_w beyond the contact point along the ball's radius and it turns about
// (cos(alpha) cos(phi), cos(alpha) sin(phi), -sin(alpha)): a positive wheel speed psi_dot_i
// moves the ball's surface at the contact point in the +azimuth direction relative to the body,
// which is what makes psi_dot_r = J^-1 psi_dot_v of docs/INTERFACE.md hold.
export function wheelFrame(i, g) {
  const phi = -i * g.beta;
  const sa = Math.sin(g.alpha);
  const ca = Math.cos(g.alpha);
  const n = [sa * Math.cos(phi), sa * Math.sin(phi), ca];
  const d = g.r_k + g.r_w;
  return {
    azimuth: phi,
    contact: n.map((v) => v * g.r_k),
    centre: n.map((v) => v * d),
    axis: [ca * Math.cos(phi), ca * Math.sin(phi), -sa],
  };
}

// The ball's orientation at every row, rolling without slip and without spin about the
// vertical (docs/INTERFACE.md): a step (dx, dy) turns it by |d| / r_k about (-dy, dx, 0) / |d|.
// Returns 4 floats per row, starting from the identity.
export function rollBall(x, y, rK) {
  const n = x.length;
  const out = new Float64Array(4 * n);
  let q = [0, 0, 0, 1];
  for (let k = 0; k < n; k++) {
    if (k > 0) {
      const dx = x[k] - x[k - 1];
      const dy = y[k] - y[k - 1];
      const dist = Math.hypot(dx, dy);
      if (dist > 0) {
        const half = dist / rK / 2;
        const s = Math.sin(half) / dist;
        q = normalize(multiply([-dy * s, dx * s, 0, Math.cos(half)], q));
      }
    }
    out.set(q, 4 * k);
  }
  return out;
}
