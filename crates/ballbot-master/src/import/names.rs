//! The closest of a list of names to a misspelt one, for messages that suggest the fix.

/// Edit distance (insertions, deletions, substitutions) between `a` and `b`, ignoring case.
pub fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The name of `known` closest to `name`, if one is close enough to be a misspelling of it (at
/// most a third of its letters differ); the first of equally close ones.
pub fn closest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    known
        .into_iter()
        .filter(|k| *k != name)
        .map(|k| (distance(name, k), k))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("theta_x", "theta_x"), 0);
        assert_eq!(distance("thetaX", "theta_x"), 1);
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn the_closest_name_or_none() {
        let known = ["theta_x", "theta_y", "omega_x", "psi_1"];
        assert_eq!(closest("thetaX", known), Some("theta_x"));
        assert_eq!(closest("omegax", known), Some("omega_x"));
        assert_eq!(closest("pressure", known), None);
    }
}
