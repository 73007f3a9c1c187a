//! Which columns of a recording the page uses, found by name in a header (docs/VIEWER.md).

use crate::ViewError;

/// Columns a recording must have: the time, the body's angles and the ball's position.
pub const REQUIRED: [&str; 6] = ["time", "theta_x", "theta_y", "theta_z", "x_k", "y_k"];

/// Columns shown when present: wheel angles and speeds, references, push forces.
pub const OPTIONAL: [&str; 11] = [
    "psi_1",
    "psi_2",
    "psi_3",
    "psi_dot_1",
    "psi_dot_2",
    "psi_dot_3",
    "x_ref",
    "y_ref",
    "theta_z_ref",
    "F_x",
    "F_y",
];

/// The body's orientation as a unit quaternion (body to world, scalar first), as a coupled 3-D
/// plant gives it: all four or none.
pub const QUATERNION: [&str; 4] = ["q_w", "q_x", "q_y", "q_z"];

/// Columns whose short peaks must survive thinning: a 10 ms push is one row at 125 Hz.
pub const IMPULSES: [&str; 2] = ["F_x", "F_y"];

/// The used columns: their names and where each is in a row of the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    pub names: Vec<&'static str>,
    pub source: Vec<usize>,
}

/// Where `name` is in `header`: the column of that name, else the plant's column
/// `plant.<name>` (how our master and examples/fmpy_loop.py name an output that two
/// components have).
fn find(header: &[&str], name: &str) -> Option<usize> {
    let prefixed = format!("plant.{name}");
    header
        .iter()
        .position(|h| *h == name)
        .or_else(|| header.iter().position(|h| *h == prefixed))
}

/// At most this many of a header's names are quoted in a message.
const QUOTED: usize = 12;

fn have(header: &[&str]) -> String {
    let mut s = header
        .iter()
        .take(QUOTED)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if header.len() > QUOTED {
        s.push_str(&format!(", ... ({} columns)", header.len()));
    }
    s
}

impl Selection {
    /// The required, optional and quaternion columns found in `header`; the others are ignored.
    pub fn from_header(header: &[&str]) -> Result<Selection, ViewError> {
        let missing: Vec<&str> = REQUIRED
            .iter()
            .copied()
            .filter(|n| find(header, n).is_none())
            .collect();
        if !missing.is_empty() {
            return Err(ViewError::MissingColumns(format!(
                "missing column{} {} (a recording needs {}; it has {})",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", "),
                REQUIRED.join(", "),
                have(header)
            )));
        }
        let quaternion: Vec<Option<usize>> = QUATERNION.iter().map(|n| find(header, n)).collect();
        let found = quaternion.iter().filter(|q| q.is_some()).count();
        if found != 0 && found != QUATERNION.len() {
            let absent: Vec<&str> = QUATERNION
                .iter()
                .zip(&quaternion)
                .filter(|(_, q)| q.is_none())
                .map(|(n, _)| *n)
                .collect();
            return Err(ViewError::MissingColumns(format!(
                "missing column{} {} (the orientation quaternion needs all of {})",
                if absent.len() > 1 { "s" } else { "" },
                absent.join(", "),
                QUATERNION.join(", ")
            )));
        }
        let mut sel = Selection {
            names: Vec::new(),
            source: Vec::new(),
        };
        for name in REQUIRED.iter().chain(&OPTIONAL).chain(&QUATERNION) {
            if let Some(k) = find(header, name) {
                sel.names.push(name);
                sel.source.push(k);
            }
        }
        Ok(sel)
    }

    /// Position of `name` among the used columns.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| *n == name)
    }

    pub fn has_quaternion(&self) -> bool {
        self.index("q_w").is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_required_columns_are_named_in_one_line() {
        let e = Selection::from_header(&["time", "theta_x", "x_k", "extra"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing columns theta_y, theta_z, y_k"), "{e}");
        assert!(e.contains("it has time, theta_x, x_k, extra"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }

    #[test]
    fn extra_columns_are_ignored_and_plant_prefixes_found() {
        let h = [
            "omega_x",
            "time",
            "plant.theta_x",
            "controller.theta_x",
            "theta_y",
            "theta_z",
            "x_k",
            "y_k",
            "F_y",
        ];
        let s = Selection::from_header(&h).unwrap();
        assert_eq!(
            s.names,
            ["time", "theta_x", "theta_y", "theta_z", "x_k", "y_k", "F_y"]
        );
        assert_eq!(s.source, [1, 2, 4, 5, 6, 7, 8]);
        assert!(!s.has_quaternion());
    }

    #[test]
    fn a_partial_quaternion_is_refused() {
        let mut h: Vec<&str> = REQUIRED.to_vec();
        h.extend(["q_w", "q_x", "q_z"]);
        let e = Selection::from_header(&h).unwrap_err().to_string();
        assert!(e.contains("missing column q_y"), "{e}");
        h.push("q_y");
        assert!(Selection::from_header(&h).unwrap().has_quaternion());
    }
}
