//! The parameters identification can estimate, by their interface names, read from and written
//! into a parameter set.

use crate::IdentError;
use ballbot_model::model::Params;

/// The parameters identification can estimate (section IV: J_k, J_b, J_w, G_x, G_y, G_z, B_vk, l;
/// Q_z only in the product Q_z G_z).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    Jk,
    Jb,
    Jw,
    Gx,
    Gy,
    Gz,
    Bvk,
    L,
    Qz,
}

impl Param {
    pub const ALL: [Param; 9] = [
        Param::Jk,
        Param::Jb,
        Param::Jw,
        Param::Gx,
        Param::Gy,
        Param::Gz,
        Param::Bvk,
        Param::L,
        Param::Qz,
    ];

    /// The interface's name: the key in parameter files and the plant FMU's parameter.
    pub fn name(self) -> &'static str {
        match self {
            Param::Jk => "J_k",
            Param::Jb => "J_b",
            Param::Jw => "J_w",
            Param::Gx => "G_x",
            Param::Gy => "G_y",
            Param::Gz => "G_z",
            Param::Bvk => "B_vk",
            Param::L => "l",
            Param::Qz => "Q_z",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Param::Jk | Param::Jb | Param::Jw | Param::Gx | Param::Gy | Param::Gz => "kg.m2",
            Param::Bvk => "N.s/m",
            Param::L => "m",
            Param::Qz => "1/(kg.m2)",
        }
    }

    /// Accepts the name in any case ("J_w", "j_w").
    pub fn parse(s: &str) -> Result<Param, IdentError> {
        let low = s.trim().to_ascii_lowercase();
        Param::ALL
            .into_iter()
            .find(|p| p.name().to_ascii_lowercase() == low)
            .ok_or_else(|| {
                let names: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
                IdentError::options(format!(
                    "unknown parameter {s:?}; expected one of {}",
                    names.join(", ")
                ))
            })
    }

    pub fn get(self, p: &Params) -> f64 {
        match self {
            Param::Jk => p.j_k,
            Param::Jb => p.j_b,
            Param::Jw => p.j_w,
            Param::Gx => p.g_x,
            Param::Gy => p.g_y,
            Param::Gz => p.g_z,
            Param::Bvk => p.b_vk,
            Param::L => p.l,
            Param::Qz => p.q_z,
        }
    }

    pub fn set(self, p: &mut Params, v: f64) {
        match self {
            Param::Jk => p.j_k = v,
            Param::Jb => p.j_b = v,
            Param::Jw => p.j_w = v,
            Param::Gx => p.g_x = v,
            Param::Gy => p.g_y = v,
            Param::Gz => p.g_z = v,
            Param::Bvk => p.b_vk = v,
            Param::L => p.l = v,
            Param::Qz => p.q_z = v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back() {
        for q in Param::ALL {
            assert_eq!(Param::parse(q.name()).unwrap(), q);
            assert_eq!(Param::parse(&q.name().to_uppercase()).unwrap(), q);
        }
        assert!(Param::parse("mass")
            .unwrap_err()
            .to_string()
            .contains("J_w"));
        let mut p = Params::default();
        for (i, q) in Param::ALL.into_iter().enumerate() {
            q.set(&mut p, i as f64 + 0.5);
            assert_eq!(q.get(&p), i as f64 + 0.5);
        }
    }
}
