"""Independent check of the 3-D ballbot model (docs/MODEL3D.md, "Independent check").

The Rust model (crates/ballbot-model/src/model3d) uses Kane's equations in five independent speeds.
This file derives the same mechanics twice more, in numpy only, without calling the Rust code:

* Newton-Euler with constraint forces: the ball, the body and the three wheels each with their own
  velocities (15 in all), and the ten contact and joint constraints (ball on ground 3, no spin 1,
  body on the ball centre 3, wheels on the ball 3) enforced by Lagrange multipliers, the
  constraints' time derivative by complex-step differentiation;
* Lagrange-d'Alembert in Tait-Bryan coordinates: the Euler-Lagrange operator of the Lagrangian
  without the wheels, plus the wheels' inertia forces W^T J_wheel d/dt(W q'), mass matrices by
  polarization of the kinetic energy and all derivatives by complex steps.

Both are compared with the Rust trajectory on a large coupled motion (25 deg in both planes plus a
5 rad/s yaw rate, 1 s), free and with every input and friction term on. The second one, with the
wheels put into the Lagrangian instead (the constraints substituted before Euler-Lagrange, as
Kugle's published derivation does), shows what that mistake does.

The Rust trajectory comes from the example `model3d_trajectory`, which `cargo test --release`
builds (or `cargo build --release -p ballbot-model --example model3d_trajectory`).
"""

import json
import math
import subprocess

import numpy as np
import pytest

from interop_helpers import target_dir

DEG = math.pi / 180.0
EZ = np.array([0.0, 0.0, 1.0])
# The planar model's parameters (Tables 3 and 4) the 3-D defaults are derived from.
PLANAR = dict(alpha=math.pi / 4, beta=2.0943951023931953, J_b=0.07, J_w=0.43, G_x=8.44, G_y=8.44)
# The large coupled motion: 25 deg in both planes, a 5 rad/s heading rate.
LARGE = dict(theta_x=25.0 * DEG, theta_y=25.0 * DEG, omega_z=5.0)


# --- the Rust trajectory ---------------------------------------------------------------------

def rust(**args):
    """Runs the example; returns (parameters, {column: array})."""
    exe = target_dir() / "release" / "examples" / "model3d_trajectory"
    if not exe.is_file():
        pytest.fail(f"no {exe}: run `cargo build --release -p ballbot-model --example model3d_trajectory`")
    cmd = [str(exe), *(f"{k}={v!r}" for k, v in args.items())]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        pytest.fail(f"{' '.join(cmd)}: {p.stderr}")
    lines = p.stdout.splitlines()
    assert lines[0].startswith("# params ")
    params = json.loads(lines[0][len("# params "):])
    header = lines[1].split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[2:]])
    return params, {name: data[:, k] for k, name in enumerate(header)}


# --- rotations ---------------------------------------------------------------------------------

def rot(q):
    """R of a unit quaternion (w, x, y, z), body to inertial; complex entries allowed."""
    w, x, y, z = q
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ])


def cross(a, b):
    """a x b along the first axis (either may be (3,) or (3, k))."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def qmul(a, b):
    return np.array([
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ])


def tait_bryan_matrix(th):
    """The interface's angles: R = R_z(theta_z) R_y(theta_y) R_x(-theta_x)."""
    tx, ty, tz = th
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(-tx), -s(-tx)], [0, s(-tx), c(-tx)]])
    ry = np.array([[c(ty), 0, s(ty)], [0, 1, 0], [-s(ty), 0, c(ty)]])
    rz = np.array([[c(tz), -s(tz), 0], [s(tz), c(tz), 0], [0, 0, 1]])
    return rz @ ry @ rx


def body_rates(th, th_dot):
    """Body-axes angular velocity of the angles th changing at th_dot (from R^T R' = [w]x)."""
    phi, the = -th[0], th[1]
    phi_d, the_d, psi_d = -th_dot[0], th_dot[1], th_dot[2]
    return np.array([
        phi_d - psi_d * np.sin(the),
        the_d * np.cos(phi) + psi_d * np.cos(the) * np.sin(phi),
        -the_d * np.sin(phi) + psi_d * np.cos(the) * np.cos(phi),
    ])


def wheel_geometry(p):
    """Contact points p_i and drive directions d_i in body axes, wheel i at azimuth -(i-1) beta."""
    a = p["alpha"]
    pts, dirs = [], []
    for i in range(3):
        phi = -i * p["beta"]
        pts.append(p["r_k"] * np.array([np.sin(a) * np.cos(phi), np.sin(a) * np.sin(phi), np.cos(a)]))
        dirs.append(np.array([-np.sin(phi), np.cos(phi), 0.0]))
    return np.array(pts), np.array(dirs)


def coulomb(d, v, scale):
    """d tanh(|v| / scale) v / |v| (zero at rest)."""
    n = math.sqrt(v[0] ** 2 + v[1] ** 2)
    if d == 0.0 or n == 0.0:
        return np.zeros(2)
    return d * math.tanh(n / scale) * np.asarray(v) / n


def rk4(f, y, h, n):
    for _ in range(n):
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y


# --- formulation 1: Newton-Euler with constraint forces ----------------------------------------

class NewtonEuler:
    """State y = [x, y, q (4), psi (3), nu (15)], nu = [v_ball, w_ball (inertial), v_com,
    w_body (body axes), psi_dot]. M nu' = F + A^T lambda with A(q) nu = 0."""

    def __init__(self, p, inputs=None):
        self.p = p
        self.pts, self.dirs = wheel_geometry(p)
        u = dict(psi_ddot_1=0, psi_ddot_2=0, psi_ddot_3=0, tau_1=0, tau_2=0, tau_3=0, F_x=0, F_y=0, T_z=0)
        u.update(inputs or {})
        self.u = u
        jb = np.array([p["J_bx"], p["J_by"], p["J_bz"]])
        self.jb = jb
        self.mass = np.concatenate([np.full(3, p["M_k"]), np.full(3, p["J_k"]), np.full(3, p["M_b"]), jb,
                                    np.full(3, p["J_wheel"])])

    def constraints(self, q, nu):
        """c(q, nu) for nu of shape (15,) or (15, k): linear in nu."""
        p = self.p
        r = rot(q)
        vb, wb, vc, om, pd = nu[0:3], nu[3:6], nu[6:9], nu[9:12], nu[12:15]
        ground = vb + cross(wb, -p["r_k"] * EZ)
        spin = wb[2:3]
        joint = vc - vb - r @ cross(om, p["l"] * EZ)
        rel = r.T @ wb - om
        wheels = [p["r_w"] * pd[i] - self.dirs[i] @ cross(rel, self.pts[i]) for i in range(3)]
        return np.concatenate([ground, spin, joint, np.array(wheels)])

    def initial(self, x, y, q, v, w):
        """A consistent state from the independent quantities: the rest from the constraints."""
        p = self.p
        wb = np.array([-v[1], v[0], 0.0]) / p["r_k"]
        vc = np.array([v[0], v[1], 0.0]) + rot(q) @ cross(w, p["l"] * EZ)
        rel = rot(q).T @ wb - w
        pd = np.array([self.dirs[i] @ cross(rel, self.pts[i]) / p["r_w"] for i in range(3)])
        nu = np.concatenate([[v[0], v[1], 0.0], wb, vc, w, pd])
        return np.concatenate([[x, y], q, np.zeros(3), nu])

    def forces(self, q, nu):
        p, u = self.p, self.u
        r = rot(q)
        v, om = nu[0:2], nu[9:12]
        ck = coulomb(p["d_k"], v, p["coulomb_speed"])
        cr = coulomb(p["d_r"], om[:2], p["coulomb_speed"])
        f_ball = np.array([-p["B_vk"] * v[0] - ck[0], -p["B_vk"] * v[1] - ck[1], -p["M_k"] * p["g"]])
        f_body = np.array([u["F_x"], u["F_y"], -p["M_b"] * p["g"]])
        t_body = -cross(om, self.jb * om) + r.T @ (u["T_z"] * EZ)
        t_body[:2] -= p["b_r"] * om[:2] + cr
        t_wheels = np.array([u[f"tau_{i}"] + p["G_wheel"] * u[f"psi_ddot_{i}"] for i in (1, 2, 3)])
        return np.concatenate([f_ball, np.zeros(3), f_body, t_body, t_wheels])

    def rhs(self, s):
        q, nu = s[2:6], s[9:24]
        qdot = 0.5 * qmul(q, np.concatenate([[0.0], nu[9:12]]))
        a = self.constraints(q, np.eye(15))
        h = 1e-30
        a_dot_nu = self.constraints(q + 1j * h * qdot, nu.astype(complex)).imag / h
        kkt = np.zeros((25, 25))
        kkt[:15, :15] = np.diag(self.mass)
        kkt[:15, 15:] = -a.T
        kkt[15:, :15] = a
        rhs = np.concatenate([self.forces(q, nu), -a_dot_nu])
        nu_dot = np.linalg.solve(kkt, rhs)[:15]
        return np.concatenate([nu[0:2], qdot, nu[12:15], nu_dot])

    def energy(self, s):
        q, nu = s[2:6], s[9:24]
        return 0.5 * np.sum(self.mass * nu * nu) + self.p["M_b"] * self.p["g"] * self.p["l"] * rot(q)[2, 2]


# --- formulation 2: Lagrange-d'Alembert in Tait-Bryan coordinates ------------------------------

class TaitBryanLagrange:
    """Coordinates s = [x_k, y_k, theta_x, theta_y, theta_z]. `substituted=False`: the correct
    equations, Euler-Lagrange of the wheel-free Lagrangian plus W^T J_wheel (W s'' + W' s').
    `substituted=True`: Euler-Lagrange of the Lagrangian with the wheels' energy 0.5 J_wheel
    |W s'|^2 in it (the constraints substituted first). Free motion only."""

    def __init__(self, p, substituted):
        self.p = p
        self.pts, self.dirs = wheel_geometry(p)
        self.substituted = substituted

    def parts(self, s, sd):
        """(kinetic energy without wheels, wheel speeds) for sd of shape (5,) or (5, k)."""
        p = self.p
        r = tait_bryan_matrix(s[2:5])
        w = body_rates(s[2:5], sd[2:5])
        zero = 0.0 * sd[0]
        v = np.array([sd[0], sd[1], zero])
        wb = np.array([-sd[1], sd[0], zero]) / p["r_k"]
        vc = v + r @ cross(w, p["l"] * EZ)
        t = 0.5 * (p["M_k"] * np.sum(v * v, axis=0) + p["J_k"] * np.sum(wb * wb, axis=0)
                   + p["M_b"] * np.sum(vc * vc, axis=0)
                   + p["J_bx"] * w[0] ** 2 + p["J_by"] * w[1] ** 2 + p["J_bz"] * w[2] ** 2)
        rel = r.T @ wb - w
        pd = np.array([self.dirs[i] @ cross(rel, self.pts[i]) / p["r_w"] for i in range(3)])
        return t, pd

    def mass_and_wheels(self, s):
        """The Lagrangian's mass matrix (by polarization) and W = d psi_dot / d s'."""
        e = np.eye(5)
        pairs = [(j, k) for j in range(5) for k in range(j + 1, 5)]
        basis = np.concatenate([e, np.array([e[j] + e[k] for j, k in pairs])]).T
        t, pd = self.parts(s, basis)
        if self.substituted:
            t = t + 0.5 * self.p["J_wheel"] * np.sum(pd * pd, axis=0)
        m = np.zeros((5, 5), dtype=t.dtype)
        for j in range(5):
            m[j, j] = 2 * t[j]
        for n, (j, k) in enumerate(pairs):
            m[j, k] = m[k, j] = t[5 + n] - t[j] - t[k]
        return m, pd[:, :5]

    def potential(self, s):
        return self.p["M_b"] * self.p["g"] * self.p["l"] * tait_bryan_matrix(s[2:5])[2, 2]

    def rhs(self, y):
        s, sd = y[:5], y[5:]
        h = 1e-30
        m, w = self.mass_and_wheels(s)
        # partial derivatives by complex steps; nothing depends on x_k, y_k
        grad = np.zeros(5)
        m_dot = np.zeros((5, 5))
        w_dot = np.zeros((3, 5))
        for j in range(2, 5):
            sj = s.astype(complex)
            sj[j] += 1j * h
            dm, dw = (x.imag / h for x in self.mass_and_wheels(sj))
            grad[j] = 0.5 * sd @ dm @ sd - self.potential(sj).imag / h
            m_dot += dm * sd[j]
            w_dot += dw * sd[j]
        lhs = m.real
        rhs = grad - m_dot @ sd
        if not self.substituted:
            jw = self.p["J_wheel"]
            lhs = lhs + jw * w.T @ w
            rhs = rhs - jw * w.T @ (w_dot @ sd)
        return np.concatenate([sd, np.linalg.solve(lhs, rhs)])


# --- helpers -------------------------------------------------------------------------------------

def rust_state(r, k):
    """(x, y, q, v, w) of row k of a Rust trajectory."""
    q = np.array([r[n][k] for n in ("q_w", "q_x", "q_y", "q_z")])
    return (r["x_k"][k], r["y_k"][k], q, np.array([r["v_x"][k], r["v_y"][k]]),
            np.array([r["w_x"][k], r["w_y"][k], r["w_z"][k]]))


def newton_euler_vs_rust(args, inputs, h=2e-4, every=50):
    """Integrates the Newton-Euler formulation along the Rust rows; returns the largest
    differences per quantity, the largest constraint violation and the largest tilt seen."""
    p, r = rust(**args, **inputs, h=h, every=every)
    ne = NewtonEuler(p, inputs)
    s = ne.initial(*rust_state(r, 0))
    # absolute in m, m/s, rad, rad/s; relative for the energy
    err = dict(position=0.0, velocity=0.0, rotation=0.0, body_rates=0.0, psi=0.0, psi_dot=0.0, energy=0.0, angles=0.0)
    violation, tilt = 0.0, 0.0
    for k in range(len(r["time"])):
        if k > 0:
            s = rk4(ne.rhs, s, h, every)
        x, y, q, v, w = rust_state(r, k)
        err["position"] = max(err["position"], abs(s[0] - x), abs(s[1] - y))
        err["velocity"] = max(err["velocity"], np.abs(s[9:11] - v).max())
        err["rotation"] = max(err["rotation"], np.abs(rot(s[2:6]) - rot(q)).max())
        err["body_rates"] = max(err["body_rates"], np.abs(s[18:21] - w).max())
        err["psi"] = max(err["psi"], np.abs(s[6:9] - [r[f"psi_{i}"][k] for i in (1, 2, 3)]).max())
        err["psi_dot"] = max(err["psi_dot"], np.abs(s[21:24] - [r[f"psi_dot_{i}"][k] for i in (1, 2, 3)]).max())
        err["energy"] = max(err["energy"], abs(ne.energy(s) - r["energy"][k]) / abs(r["energy"][k]))
        # the interface's angles from our own rotation matrix
        rr = rot(s[2:6])
        ours = np.array([-math.atan2(rr[2, 1], rr[2, 2]), math.asin(-rr[2, 0]), math.atan2(rr[1, 0], rr[0, 0])])
        theirs = np.array([r["theta_x"][k], r["theta_y"][k], r["theta_z"][k]])
        d = (ours - theirs + math.pi) % (2 * math.pi) - math.pi
        err["angles"] = max(err["angles"], np.abs(d).max())
        violation = max(violation, np.abs(ne.constraints(s[2:6], s[9:24])).max())
        tilt = max(tilt, math.acos(max(-1.0, min(1.0, rr[2, 2]))))
    return p, err, violation, tilt


# --- tests ---------------------------------------------------------------------------------------

def test_defaults_are_the_planar_parameters_converted():
    p, r = rust(t_end=0.0)
    f = 1.5 * math.cos(PLANAR["alpha"]) ** 2
    assert p["J_bx"] == p["J_by"] == PLANAR["J_b"]
    assert abs(p["J_wheel"] - PLANAR["J_w"] / f) < 1e-15
    assert abs(p["G_wheel"] - 0.5 * (PLANAR["G_x"] + PLANAR["G_y"]) / f) < 1e-14
    # The initial state is the interface's Tait-Bryan sequence.
    p, r = rust(theta_x=0.3, theta_y=-0.5, theta_z=2.0, t_end=0.0)
    assert np.abs(rot(rust_state(r, 0)[2]) - tait_bryan_matrix([0.3, -0.5, 2.0])).max() < 1e-15


def test_wheel_kinematics_at_the_upright_are_the_contracts_j_inverse():
    """psi_dot_i = cos a cos((i-1)b) psi_dot_x + cos a sin((i-1)b) psi_dot_y - sin a psi_dot_z with
    psi_dot_x = (v_y - r_k omega_x)/r_w, psi_dot_y = (v_x - r_k omega_y)/r_w,
    psi_dot_z = (r_k/r_w) omega_z, from our own geometry (wheel i at azimuth -(i-1) beta)."""
    p, _ = rust(t_end=0.0)
    ne = NewtonEuler(p)
    rng = np.random.default_rng(1)
    a, b = p["alpha"], p["beta"]
    for _ in range(20):
        vx, vy, ox, oy, oz = rng.uniform(-2, 2, 5)
        w = body_rates([0, 0, 0], [ox, oy, oz])
        s = ne.initial(0.0, 0.0, np.array([1.0, 0, 0, 0]), np.array([vx, vy]), w)
        pv = np.array([(vy - p["r_k"] * ox) / p["r_w"], (vx - p["r_k"] * oy) / p["r_w"], p["r_k"] / p["r_w"] * oz])
        jinv = np.array([[math.cos(a) * math.cos(i * b), math.cos(a) * math.sin(i * b), -math.sin(a)] for i in range(3)])
        assert np.abs(s[21:24] - jinv @ pv).max() < 1e-13


@pytest.mark.parametrize("case", ["free", "forced"])
def test_newton_euler_with_constraint_forces_agrees_with_the_rust_model(case):
    if case == "free":
        args, inputs = dict(LARGE, t_end=1.0, B_vk=0.0), {}
    else:
        args = dict(LARGE, t_end=1.0, v_x=0.3, v_y=-0.2, b_r=0.05, d_k=0.3, d_r=0.02, coulomb_speed=0.05)
        inputs = dict(psi_ddot_1=2.0, psi_ddot_2=-3.0, psi_ddot_3=1.0, tau_1=0.2, tau_2=-0.1, tau_3=0.05,
                      F_x=1.0, F_y=-2.0, T_z=0.3)
    p, err, violation, tilt = newton_euler_vs_rust(args, inputs)
    print(f"\n{case}: largest tilt {tilt / DEG:.0f} deg, constraint violation {violation:.1e}")
    for k, v in err.items():
        print(f"  max |Newton-Euler - Rust| {k}: {v:.2e}")
    assert tilt > 60 * DEG  # a large motion
    assert violation < 1e-9
    assert max(err.values()) < 1e-8, err


def run_lagrange(p, s0, sd0, substituted, t_end, h):
    model = TaitBryanLagrange(p, substituted)
    y = np.concatenate([s0, sd0])
    n = int(round(t_end / h))
    return rk4(model.rhs, y, h, n)


def lagrange_vs_rust(args, t_end=0.5, h=1e-3, correct=True):
    """(Rust angles at t_end, correct Lagrange-d'Alembert's (if `correct`), substituted
    Lagrangian's)."""
    p, r = rust(**args, t_end=t_end, h=h, every=int(round(t_end / h)))
    s0 = np.array([0.0, 0.0, args["theta_x"], args["theta_y"], 0.0])
    sd0 = np.array([0.0, 0.0, 0.0, 0.0, args["omega_z"]])
    th_rust = np.array([r["theta_x"][-1], r["theta_y"][-1], r["theta_z"][-1]])
    correct = run_lagrange(p, s0, sd0, False, t_end, h)[2:5] if correct else None
    wrong = run_lagrange(p, s0, sd0, True, t_end, h)[2:5]
    return th_rust, correct, wrong


def test_lagrange_dalembert_agrees_and_substituting_the_constraints_does_not():
    """The correct equations in Tait-Bryan coordinates agree with the Rust model; putting the
    wheels' energy into the Lagrangian first gives a different motion with the default wheel
    inertia, and the same motion with massless wheels (docs/MODEL3D.md, "Substituting the
    constraints")."""
    args = dict(LARGE, B_vk=0.0)
    th_rust, correct, wrong = lagrange_vs_rust(args)
    d_correct = np.abs(correct - th_rust).max()
    d_wrong = np.abs(wrong - th_rust)
    print(f"\nat 0.5 s: Rust angles {np.round(th_rust / DEG, 2)} deg")
    print(f"  Lagrange-d'Alembert: max difference {d_correct:.2e} rad")
    print(f"  substituted Lagrangian: {np.round(wrong / DEG, 2)} deg, differences {np.round(d_wrong, 3)} rad")
    assert d_correct < 1e-7
    assert d_wrong.max() > 0.5
    # massless wheels: the substitution is harmless
    args0 = dict(args, J_wheel=0.0)
    th_rust0, _, wrong0 = lagrange_vs_rust(args0, correct=False)
    d0 = np.abs(wrong0 - th_rust0).max()
    print(f"  massless wheels: substituted vs Rust {d0:.2e} rad")
    assert d0 < 1e-7
