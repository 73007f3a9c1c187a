//! The physical parameters of the 3-D model: real (per-wheel) wheel inertia and
//! acceleration-to-torque constant, a body inertia tensor diag(J_bx, J_by, J_bz), and the
//! conversions from and to the planar model's virtual-wheel parameters (docs/MODEL3D.md,
//! "Parameters").

use crate::model::params::{parameter_set, ParamError, Params, Range};
use serde::{Deserialize, Serialize};

/// Default yaw inertia of the body about its centre of mass [kg m2]. Neither paper reports one; this
/// is an estimate (a 2.16 kg body of about 0.1 m radius, plus three 0.127 kg wheel modules 0.13 m
/// off the axis: 0.011 + 0.006), docs/MODEL3D.md. It is 0.4 % of the wheels' reflected yaw inertia,
/// so the heading hardly depends on it.
pub const J_BZ_DEFAULT: f64 = 0.017;

parameter_set! {
    /// Physical parameters of the 3-D model, all SI (angles in rad).
    ///
    /// The names shared with [`Params`] mean the same; the wheel parameters are per real wheel
    /// where [`Params`] has the virtual wheel of the planar model. [`Params3d::from_planar`]
    /// converts (and [`Default`] is the conversion of `Params::default()`), so that the 3-D
    /// model linearized upright equals the planar model in the yz- and xz-planes.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct Params3d {
        /// Omni-wheel zenith angle [rad], in [1, 89] deg.
        alpha: "alpha",
        /// Azimuth spacing of the wheels [rad]: wheel i at azimuth -(i-1) beta (clockwise seen
        /// from above), wheel 1 on the x axis; in [10, 170] deg.
        beta: "beta",
        /// Gravity [m/s2].
        g: "g",
        /// Ball radius [m].
        r_k: "r_k",
        /// Omni-wheel radius [m].
        r_w: "r_w",
        /// Ball mass [kg].
        #[serde(alias = "m_k")]
        m_k: "M_k",
        /// Body mass [kg].
        #[serde(alias = "m_b")]
        m_b: "M_b",
        /// Ball inertia [kg m2].
        #[serde(alias = "j_k")]
        j_k: "J_k",
        /// Body inertia about its body x axis, at the centre of mass [kg m2].
        #[serde(alias = "j_bx")]
        j_bx: "J_bx",
        /// Body inertia about its body y axis [kg m2].
        #[serde(alias = "j_by")]
        j_by: "J_by",
        /// Body inertia about its body z axis (yaw) [kg m2].
        #[serde(alias = "j_bz")]
        j_bz: "J_bz",
        /// Inertia of one omni-wheel about its axle, reflected motor and gear inertia included
        /// [kg m2]; 0 is the massless-wheel limit.
        #[serde(alias = "j_wheel")]
        j_wheel: "J_wheel",
        /// Acceleration-to-torque constant of one wheel: its acceleration command psi_ddot_i adds
        /// the motor torque G_wheel psi_ddot_i [kg m2].
        #[serde(alias = "g_wheel")]
        g_wheel: "G_wheel",
        /// Viscous friction ball-ground [N s/m].
        #[serde(alias = "b_vk")]
        b_vk: "B_vk",
        /// Height of the body's centre of mass above the ball centre, along the body z axis [m].
        l: "l",
        /// Viscous friction on the body's tilt rates (body x and y) [N m s/rad] (Pham).
        b_r: "b_r",
        /// Coulomb friction ball-ground [N] (Pham), along the ball's velocity.
        d_k: "d_k",
        /// Coulomb friction on the body's tilt rates [N m] (Pham).
        d_r: "d_r",
        /// Speed scale of the regularized sign() of the Coulomb terms, as in [`Params`] [m/s for
        /// the ball, rad/s for the body].
        coulomb_speed: "coulomb_speed",
    }
}

impl Default for Params3d {
    fn default() -> Self {
        Params3d::from_planar(&Params::default())
    }
}

/// Virtual x (and y) wheel inertia per unit real-wheel inertia for three wheels at zenith angle
/// `alpha`: 1.5 cos^2(alpha). Exact for beta = 120 deg; for another beta it is the mean of the
/// virtual x and y inertias (docs/MODEL3D.md).
pub fn virtual_tilt_factor(alpha: f64) -> f64 {
    let c = alpha.cos();
    1.5 * c * c
}

/// Virtual z (heading) wheel inertia per unit real-wheel inertia: 3 sin^2(alpha), any beta.
pub fn virtual_heading_factor(alpha: f64) -> f64 {
    let s = alpha.sin();
    3.0 * s * s
}

impl Params3d {
    /// The 3-D parameters of a planar parameter set (for example an identified parameter file):
    /// the shared names carry over, J_bx = J_by = J_b, the per-wheel inertia and
    /// acceleration-to-torque constant are the virtual ones divided by
    /// [`virtual_tilt_factor`] (G from the mean of G_x and G_y), and J_bz is [`J_BZ_DEFAULT`].
    /// Q_z and G_z have no counterpart: the heading follows from the per-wheel constants and
    /// J_bz (docs/MODEL3D.md, "Heading").
    pub fn from_planar(p: &Params) -> Self {
        let f = virtual_tilt_factor(p.alpha);
        Params3d {
            alpha: p.alpha,
            beta: p.beta,
            g: p.g,
            r_k: p.r_k,
            r_w: p.r_w,
            m_k: p.m_k,
            m_b: p.m_b,
            j_k: p.j_k,
            j_bx: p.j_b,
            j_by: p.j_b,
            j_bz: J_BZ_DEFAULT,
            j_wheel: p.j_w / f,
            g_wheel: 0.5 * (p.g_x + p.g_y) / f,
            b_vk: p.b_vk,
            l: p.l,
            b_r: p.b_r,
            d_k: p.d_k,
            d_r: p.d_r,
            coulomb_speed: p.coulomb_speed,
        }
    }

    /// The planar parameter set this model linearizes to at the upright (exactly for beta =
    /// 120 deg and J_bx = J_by): J_w, G_x = G_y from the per-wheel values, J_b the mean of J_bx
    /// and J_by, and the heading's G_z = 3 sin^2(alpha) G_wheel with Q_z = (r_k/r_w) / I_z, where
    /// I_z = J_bz + 3 sin^2(alpha) J_wheel (r_k/r_w)^2 is the yaw inertia with the wheels'
    /// share. So `Q_z G_z` is the 3-D heading's input gain (docs/MODEL3D.md, "Heading").
    pub fn to_planar(&self) -> Params {
        let f = virtual_tilt_factor(self.alpha);
        let fz = virtual_heading_factor(self.alpha);
        Params {
            alpha: self.alpha,
            beta: self.beta,
            g: self.g,
            r_k: self.r_k,
            r_w: self.r_w,
            m_k: self.m_k,
            m_b: self.m_b,
            j_k: self.j_k,
            j_b: 0.5 * (self.j_bx + self.j_by),
            j_w: f * self.j_wheel,
            g_x: f * self.g_wheel,
            g_y: f * self.g_wheel,
            g_z: fz * self.g_wheel,
            q_z: (self.r_k / self.r_w) / self.yaw_inertia(),
            b_vk: self.b_vk,
            l: self.l,
            b_r: self.b_r,
            d_k: self.d_k,
            d_r: self.d_r,
            coulomb_speed: self.coulomb_speed,
        }
    }

    /// Yaw inertia at the upright with the wheels' reflected share: J_bz + 3 sin^2(alpha) J_wheel
    /// (r_k/r_w)^2 [kg m2].
    pub fn yaw_inertia(&self) -> f64 {
        let ratio = self.r_k / self.r_w;
        self.j_bz + virtual_heading_factor(self.alpha) * self.j_wheel * ratio * ratio
    }

    /// The heading's input gain at the upright: omega_z' = B_z psi_ddot_z with psi_ddot_z the
    /// virtual heading acceleration (eq. 8), B_z = 3 sin^2(alpha) (r_k/r_w) G_wheel / I_z
    /// [1/s2 per rad/s2]. The planar model's is Q_z G_z (2.122 by default).
    pub fn heading_gain(&self) -> f64 {
        virtual_heading_factor(self.alpha) * (self.r_k / self.r_w) * self.g_wheel
            / self.yaw_inertia()
    }

    /// The range a parameter must lie in (by interface name): the planar model's for the shared
    /// names and the body inertias, and J_wheel may be 0.
    pub const fn range(name: &str) -> Range {
        let r = Params::range(name);
        if name.len() == 7 && is_j_wheel(name.as_bytes()) {
            Range {
                min: 0.0,
                min_exclusive: false,
                why_min: "must not be negative",
                ..r
            }
        } else {
            r
        }
    }

    /// Rejects non-finite values and values outside [`Params3d::range`].
    pub fn validate(&self) -> Result<(), ParamError> {
        for (field, value) in self.fields() {
            let bad = |reason| {
                Err(ParamError::Invalid {
                    field,
                    value,
                    reason,
                })
            };
            if !value.is_finite() {
                return bad("must be finite");
            }
            let r = Params3d::range(field);
            if r.min_exclusive && value <= r.min {
                return bad("must be positive");
            }
            if value < r.min {
                return bad(r.why_min);
            }
            if value > r.max {
                return bad(r.why_max);
            }
        }
        Ok(())
    }
}

const fn is_j_wheel(b: &[u8]) -> bool {
    let want = b"J_wheel";
    let mut i = 0;
    while i < want.len() {
        if b[i] != want[i] {
            return false;
        }
        i += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_convert_back() {
        let p3 = Params3d::default();
        p3.validate().unwrap();
        let p = Params::default();
        // 0.43 / (1.5 cos^2 45 deg) and 8.44 / 0.75
        assert!((p3.j_wheel - 0.43 / 0.75).abs() < 1e-15);
        assert!((p3.g_wheel - 8.44 / 0.75).abs() < 1e-14);
        let back = p3.to_planar();
        for (name, v) in back.fields() {
            let want = p.fields().iter().find(|(n, _)| *n == name).unwrap().1;
            if name == "Q_z" || name == "G_z" {
                continue;
            }
            assert!(
                (v - want).abs() <= 1e-14 * want.abs(),
                "{name}: {v} vs {want}"
            );
        }
        assert_eq!(Params3d::from_planar(&back), p3);
        // The heading gain the conversion reports is Q_z G_z of the planar set it returns.
        assert!((back.q_z * back.g_z - p3.heading_gain()).abs() < 1e-12);
    }

    #[test]
    fn ranges_and_messages() {
        assert!(Params3d {
            j_wheel: 0.0,
            ..Params3d::default()
        }
        .validate()
        .is_ok());
        let e = Params3d {
            j_wheel: -1.0,
            ..Params3d::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter J_wheel = -1: must not be negative"
        );
        let e = Params3d {
            j_bz: 0.0,
            ..Params3d::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.to_string(), "parameter J_bz = 0: must be positive");
        let e = Params3d {
            beta: 3.1,
            ..Params3d::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("beta"), "{e}");
        let e = Params3d {
            l: f64::NAN,
            ..Params3d::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("l = NaN"), "{e}");
    }

    #[test]
    fn serde_uses_the_interface_names() {
        let p3 = Params3d::default();
        let text = toml::to_string(&p3).unwrap();
        for key in ["J_bx =", "J_bz =", "J_wheel =", "G_wheel =", "M_b ="] {
            assert!(text.lines().any(|l| l.starts_with(key)), "{key} in\n{text}");
        }
        let back: Params3d = toml::from_str(&text).unwrap();
        assert_eq!(back, p3);
        assert!(toml::from_str::<Params3d>("J_w = 0.4\n").is_err());
    }
}
