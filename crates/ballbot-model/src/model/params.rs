//! The physical parameter set of the ballbot (Abdelrahim et al. Tables 3 and 4, Pham friction terms),
//! with validation and TOML/JSON persistence.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// Declares the parameter struct and its list of (interface name, value) from one list of
/// fields, so the struct, its serde names and [`Params::fields`] cannot disagree.
macro_rules! parameter_set {
    (
        $(#[$attr:meta])*
        pub struct $name:ident {
            $($(#[$field_attr:meta])* $field:ident: $key:literal,)*
        }
    ) => {
        $(#[$attr])*
        pub struct $name {
            $($(#[$field_attr])* #[serde(rename = $key)] pub $field: f64,)*
        }

        impl $name {
            /// The interface names of the fields, in declaration order.
            pub const NAMES: [&'static str; [$($key),*].len()] = [$($key),*];

            /// All fields with their interface names, in declaration order (used by validation
            /// and tools).
            pub fn fields(&self) -> [(&'static str, f64); [$($key),*].len()] {
                [$(($key, self.$field)),*]
            }
        }
    };
}
// The 3-D model's parameter set is declared the same way (model3d/params.rs).
pub(crate) use parameter_set;

parameter_set! {
    /// Physical parameters, all SI (angles in rad).
    ///
    /// Rust field names are the interface's names (docs/INTERFACE.md) in lower case; in parameter files
    /// and messages the interface's own spelling is used (`M_k`, `J_w`, `B_vk`: the plant FMU's
    /// parameter names, so a file's keys can be passed to any FMI tool as start values). Files in
    /// the lower-case spelling load too.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct Params {
        /// Omni-wheel zenith angle [rad], in (0, pi/2).
        alpha: "alpha",
        /// Azimuth spacing of the motors [rad], wheel 1 on the x axis, wheel i at azimuth
        /// -(i-1) beta (clockwise seen from above, docs/MODEL3D.md), in (0, pi).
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
        /// Body inertia about x and y [kg m2].
        #[serde(alias = "j_b")]
        j_b: "J_b",
        /// Identified virtual wheel inertia [kg m2].
        #[serde(alias = "j_w")]
        j_w: "J_w",
        /// Acceleration-to-torque constant of the yz-plane, eq. 4 [kg m2].
        #[serde(alias = "g_x")]
        g_x: "G_x",
        /// Acceleration-to-torque constant of the xz-plane [kg m2].
        #[serde(alias = "g_y")]
        g_y: "G_y",
        /// Acceleration-to-torque constant of the xy-plane [kg m2].
        #[serde(alias = "g_z")]
        g_z: "G_z",
        /// Input factor of the heading plane, eq. 3 [1/(kg m2)]; default makes Q_z G_z = 2.122.
        #[serde(alias = "q_z")]
        q_z: "Q_z",
        /// Viscous friction ball-ground [N s/m].
        #[serde(alias = "b_vk")]
        b_vk: "B_vk",
        /// Height of the body's centre of mass above the ball centre [m].
        l: "l",
        /// Viscous friction ball-body [N m s/rad] (Pham).
        b_r: "b_r",
        /// Coulomb friction ball-ground [N] (Pham).
        d_k: "d_k",
        /// Coulomb friction ball-body [N m] (Pham).
        d_r: "d_r",
        /// Velocity scale of the regularized sign(): sign(v) is replaced by tanh(v / coulomb_speed)
        /// [m/s for the ball, rad/s for the body]. See docs/MODEL.md.
        coulomb_speed: "coulomb_speed",
    }
}

impl Params {
    /// The model's parameter values (Abdelrahim et al. Tables 3 and 4, no Pham friction): what
    /// [`Params::default`] gives and what the plant FMUs declare as their parameters' start
    /// values, written once.
    pub const DEFAULT: Params = Params {
        alpha: std::f64::consts::FRAC_PI_4,
        // 120 deg, correctly rounded (2 * FRAC_PI_3 is one ulp above), as in the interface.
        beta: 2.0943951023931953,
        g: 9.82,
        r_k: 0.115,
        r_w: 0.050,
        m_k: 0.426,
        m_b: 2.160,
        j_k: 0.01,
        j_b: 0.07,
        j_w: 0.43,
        g_x: 8.44,
        g_y: 8.44,
        g_z: 2.12,
        q_z: 1.0009433962264151,
        b_vk: 6.85,
        l: 0.19,
        b_r: 0.0,
        d_k: 0.0,
        d_r: 0.0,
        coulomb_speed: 0.01,
    };
}

impl Default for Params {
    fn default() -> Self {
        Params::DEFAULT
    }
}

/// Limits of [`Params::alpha`]: 1 and 89 deg.
pub const ALPHA_MIN: f64 = 0.017453292519943295;
pub const ALPHA_MAX: f64 = 1.5533430342749532;
/// Limits of [`Params::beta`]: 10 and 170 deg.
pub const BETA_MIN: f64 = 0.17453292519943295;
pub const BETA_MAX: f64 = 2.9670597283903604;

/// The range of one parameter: `min` (exclusive when `min_exclusive`) to `max` (inclusive), and
/// what a message says when a value falls below or above it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub min: f64,
    pub min_exclusive: bool,
    pub max: f64,
    pub why_min: &'static str,
    pub why_max: &'static str,
}

/// A TOML error in one line: where (line of `text`) and what, without the parser's source excerpt.
fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let what = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {what}")
        }
        None => what,
    }
}

/// What is wrong with a parameter set or a parameter file.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// A field has a non-physical value.
    Invalid {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// A file or string could not be parsed (message from the parser).
    Parse {
        format: &'static str,
        message: String,
    },
    /// A file could not be read or written.
    Io { path: String, message: String },
    /// What is wrong with the content of a parameter file.
    InFile {
        path: String,
        error: Box<ParamError>,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::Invalid {
                field,
                value,
                reason,
            } => write!(f, "parameter {field} = {value}: {reason}"),
            ParamError::Parse { format, message } => {
                write!(f, "cannot parse {format} parameters: {message}")
            }
            ParamError::Io { path, message } => write!(f, "parameter file {path}: {message}"),
            ParamError::InFile { path, error } => write!(f, "parameter file {path}: {error}"),
        }
    }
}

impl std::error::Error for ParamError {}

impl Params {
    /// Rejects non-finite values and values outside [`Params::range`]: non-positive masses,
    /// radii, inertias, gains and lengths, negative friction, alpha outside [1, 89] deg and beta
    /// outside [10, 170] deg (J^-1 is singular at 0 and 180 deg), and anything above the
    /// physically meaningful upper bounds, beyond which the model's numbers overflow.
    pub fn validate(&self) -> Result<(), ParamError> {
        let bad = |field, value, reason| {
            Err(ParamError::Invalid {
                field,
                value,
                reason,
            })
        };
        for (name, v) in self.fields() {
            if !v.is_finite() {
                return bad(name, v, "must be finite");
            }
            let r = Params::range(name);
            if r.min_exclusive && v <= r.min {
                return bad(name, v, "must be positive");
            }
            if v < r.min {
                return bad(name, v, r.why_min);
            }
            if v > r.max {
                return bad(name, v, r.why_max);
            }
        }
        Ok(())
    }

    /// The range a parameter must lie in (by interface name). The plant FMU declares these as
    /// its parameters' min and max.
    pub const fn range(name: &str) -> Range {
        const fn eq(a: &str, b: &str) -> bool {
            let (a, b) = (a.as_bytes(), b.as_bytes());
            if a.len() != b.len() {
                return false;
            }
            let mut i = 0;
            while i < a.len() {
                if a[i] != b[i] {
                    return false;
                }
                i += 1;
            }
            true
        }
        let friction = Range {
            min: 0.0,
            min_exclusive: false,
            max: 1e4,
            why_min: "friction must not be negative",
            why_max: "is above 1e4, beyond any physical friction",
        };
        const fn positive(max: f64, why_max: &'static str) -> Range {
            Range {
                min: 0.0,
                min_exclusive: true,
                max,
                why_min: "must be positive",
                why_max,
            }
        }
        if eq(name, "alpha") {
            Range {
                min: ALPHA_MIN,
                min_exclusive: false,
                max: ALPHA_MAX,
                why_min: "must lie in [1, 89] deg",
                why_max: "must lie in [1, 89] deg",
            }
        } else if eq(name, "beta") {
            Range {
                min: BETA_MIN,
                min_exclusive: false,
                max: BETA_MAX,
                why_min: "must lie in [10, 170] deg (the wheels must span space)",
                why_max: "must lie in [10, 170] deg (the wheels must span space)",
            }
        } else if eq(name, "B_vk") || eq(name, "b_r") || eq(name, "d_k") || eq(name, "d_r") {
            friction
        } else if eq(name, "g") {
            positive(100.0, "is above 100 m/s2")
        } else if eq(name, "r_k") || eq(name, "r_w") || eq(name, "l") {
            positive(10.0, "is above 10 m")
        } else if eq(name, "coulomb_speed") {
            positive(10.0, "is above 10 m/s")
        } else {
            positive(1e4, "is above 1e4, beyond any physical ballbot")
        }
    }

    /// Parses TOML (missing fields take their defaults, unknown fields are errors) and validates.
    pub fn from_toml_str(s: &str) -> Result<Self, ParamError> {
        let p: Params = toml::from_str(s).map_err(|e| ParamError::Parse {
            format: "TOML",
            message: toml_message(s, &e),
        })?;
        p.validate()?;
        Ok(p)
    }

    /// All fields as TOML.
    pub fn to_toml_string(&self) -> String {
        // A struct of plain f64 fields always serializes.
        toml::to_string(self).unwrap_or_default()
    }

    /// Parses JSON (missing fields take their defaults, unknown fields are errors) and validates.
    pub fn from_json_str(s: &str) -> Result<Self, ParamError> {
        let p: Params = serde_json::from_str(s).map_err(|e| ParamError::Parse {
            format: "JSON",
            message: e.to_string(),
        })?;
        p.validate()?;
        Ok(p)
    }

    /// All fields as pretty JSON (non-finite values, which validation rejects, become null).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Loads a `.json` file as JSON and anything else as TOML.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ParamError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let parsed = if is_json(path) {
            Self::from_json_str(&text)
        } else {
            Self::from_toml_str(&text)
        };
        parsed.map_err(|e| ParamError::InFile {
            path: path.display().to_string(),
            error: Box::new(e),
        })
    }

    /// Saves as JSON for a `.json` path and as TOML otherwise. Invalid sets are refused.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), ParamError> {
        self.validate()?;
        let path = path.as_ref();
        let text = if is_json(path) {
            self.to_json_string()
        } else {
            self.to_toml_string()
        };
        std::fs::write(path, text).map_err(|e| ParamError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}

fn is_json(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_tables() {
        let p = Params::default();
        p.validate().unwrap();
        assert!((p.q_z * p.g_z - 2.122).abs() < 1e-12);
        assert!((p.alpha.to_degrees() - 45.0).abs() < 1e-12);
        assert!((p.beta.to_degrees() - 120.0).abs() < 1e-12);
    }

    #[test]
    fn invalid_values_name_field_and_value() {
        let p = Params {
            r_k: -0.1,
            ..Params::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.to_string(), "parameter r_k = -0.1: must be positive");
        let p = Params {
            j_w: f64::NAN,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("J_w"));
        let p = Params {
            d_k: -1.0,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("d_k = -1"));
        let p = Params {
            alpha: std::f64::consts::FRAC_PI_2,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("alpha"));
        let p = Params {
            beta: std::f64::consts::PI,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("beta"));
        let p = Params {
            m_b: 0.0,
            ..Params::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("M_b = 0"));
    }

    #[test]
    fn toml_and_json_round_trip() {
        let p = Params {
            d_k: 0.3,
            l: 0.21,
            ..Params::default()
        };
        assert_eq!(Params::from_toml_str(&p.to_toml_string()).unwrap(), p);
        assert_eq!(Params::from_json_str(&p.to_json_string()).unwrap(), p);
    }

    #[test]
    fn partial_files_default_and_unknown_fields_fail() {
        let p = Params::from_toml_str("l = 0.2\n").unwrap();
        assert_eq!(p.l, 0.2);
        assert_eq!(p.m_b, Params::default().m_b);
        let e = Params::from_toml_str("lenght = 0.2\n").unwrap_err();
        assert!(e.to_string().contains("lenght"), "{e}");
        let e = Params::from_json_str("{\"r_w\": -1}").unwrap_err();
        assert!(e.to_string().contains("r_w = -1"), "{e}");
    }

    #[test]
    fn files_use_the_interface_names_and_accept_lower_case() {
        let text = Params::default().to_toml_string();
        for key in [
            "M_k =", "M_b =", "J_w =", "G_x =", "Q_z =", "B_vk =", "l =", "r_k =",
        ] {
            assert!(text.lines().any(|l| l.starts_with(key)), "{key} in\n{text}");
        }
        let upper = Params::from_toml_str("M_b = 2.5\nJ_w = 0.4\n").unwrap();
        let lower = Params::from_toml_str("m_b = 2.5\nj_w = 0.4\n").unwrap();
        assert_eq!((upper.m_b, upper.j_w), (2.5, 0.4));
        assert_eq!(upper, lower);
        // Both spellings of one parameter in one file is an error, not a silent choice.
        let e = Params::from_toml_str("M_b = 2.5\nm_b = 2.6\n").unwrap_err();
        assert!(e.to_string().contains("M_b"), "{e}");
    }

    #[test]
    fn load_and_save_by_extension() {
        let dir = std::env::temp_dir().join(format!("ballbot-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = Params {
            b_r: 0.05,
            ..Params::default()
        };
        for name in ["p.toml", "p.json"] {
            let path = dir.join(name);
            p.save(&path).unwrap();
            assert_eq!(Params::load(&path).unwrap(), p);
        }
        let e = Params::load(dir.join("missing.toml")).unwrap_err();
        assert!(matches!(e, ParamError::Io { .. }));
        // Content errors name the file and the parameter.
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, "M_b = -2\n").unwrap();
        let e = Params::load(&bad).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("M_b = -2"), "{e}");
        // An unknown key: one line naming the line and the key.
        std::fs::write(&bad, "M_b = 2.16\nenergy = 1\n").unwrap();
        let e = Params::load(&bad).unwrap_err().to_string();
        assert!(
            !e.contains('\n') && e.contains("line 2") && e.contains("unknown field `energy`"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
