//! Unit strings such as "N.m.s/rad" or "1/(kg.m2)" turned into the SI base-unit exponents of a
//! `<BaseUnit>` element, and the display units the layer knows (deg for rad, rpm for rad/s).

/// Exponents of kg, m, s, A, K, mol, cd, rad (the BaseUnit attributes of FMI 2.0), and a factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    pub exp: [i32; 8],
    pub factor: f64,
}

/// 180/pi: how many degrees make one radian.
pub const DEG_PER_RAD: f64 = 57.29577951308232;

fn symbol(s: &str) -> Option<BaseUnit> {
    let e = |exp: [i32; 8], factor: f64| Some(BaseUnit { exp, factor });
    match s {
        "1" => e([0; 8], 1.0),
        "kg" => e([1, 0, 0, 0, 0, 0, 0, 0], 1.0),
        "g" => e([1, 0, 0, 0, 0, 0, 0, 0], 1e-3),
        "m" => e([0, 1, 0, 0, 0, 0, 0, 0], 1.0),
        "mm" => e([0, 1, 0, 0, 0, 0, 0, 0], 1e-3),
        "s" => e([0, 0, 1, 0, 0, 0, 0, 0], 1.0),
        "ms" => e([0, 0, 1, 0, 0, 0, 0, 0], 1e-3),
        "A" => e([0, 0, 0, 1, 0, 0, 0, 0], 1.0),
        "K" => e([0, 0, 0, 0, 1, 0, 0, 0], 1.0),
        "mol" => e([0, 0, 0, 0, 0, 1, 0, 0], 1.0),
        "cd" => e([0, 0, 0, 0, 0, 0, 1, 0], 1.0),
        "rad" => e([0, 0, 0, 0, 0, 0, 0, 1], 1.0),
        "Hz" => e([0, 0, -1, 0, 0, 0, 0, 0], 1.0),
        "N" => e([1, 1, -2, 0, 0, 0, 0, 0], 1.0),
        "J" => e([1, 2, -2, 0, 0, 0, 0, 0], 1.0),
        "W" => e([1, 2, -3, 0, 0, 0, 0, 0], 1.0),
        "V" => e([1, 2, -3, -1, 0, 0, 0, 0], 1.0),
        "Ohm" => e([1, 2, -3, -2, 0, 0, 0, 0], 1.0),
        _ => None,
    }
}

/// One factor like "m2" or "s-1": a symbol with an optional integer exponent.
fn factor(tok: &str) -> Option<BaseUnit> {
    let split = tok
        .find(|c: char| c.is_ascii_digit() || c == '-')
        .unwrap_or(tok.len());
    let (sym, pow) = tok.split_at(split);
    if sym.is_empty() {
        return if tok == "1" { symbol("1") } else { None };
    }
    let p: i32 = if pow.is_empty() { 1 } else { pow.parse().ok()? };
    let b = symbol(sym)?;
    Some(BaseUnit {
        exp: b.exp.map(|x| x * p),
        factor: b.factor.powi(p),
    })
}

/// A product "a.b2.c": factors separated by '.', optionally in parentheses.
fn product(s: &str) -> Option<BaseUnit> {
    let s = s
        .strip_prefix('(')
        .and_then(|x| x.strip_suffix(')'))
        .unwrap_or(s);
    let mut acc = BaseUnit {
        exp: [0; 8],
        factor: 1.0,
    };
    for tok in s.split('.') {
        let f = factor(tok)?;
        for (a, b) in acc.exp.iter_mut().zip(f.exp) {
            *a += b;
        }
        acc.factor *= f.factor;
    }
    Some(acc)
}

/// Parse "num/den" (at most one '/'); `None` if a symbol is unknown (then no BaseUnit is written).
pub fn parse(unit: &str) -> Option<BaseUnit> {
    let mut parts = unit.splitn(2, '/');
    let num = product(parts.next()?)?;
    let Some(den) = parts.next() else {
        return Some(num);
    };
    if den.contains('/') {
        return None;
    }
    let den = product(den)?;
    let mut exp = num.exp;
    for (a, b) in exp.iter_mut().zip(den.exp) {
        *a -= b;
    }
    Some(BaseUnit {
        exp,
        factor: num.factor / den.factor,
    })
}

/// The factor of a display unit: value_display = factor * value (FMI 2.0 DisplayUnit).
/// Known: any unit with "rad" shown in "deg" (e.g. rad/s as deg/s), and rad/s as rpm.
pub fn display_factor(unit: &str, display: &str) -> Result<f64, String> {
    if unit.contains("rad") && display == unit.replacen("rad", "deg", 1) {
        return Ok(DEG_PER_RAD);
    }
    if unit == "rad/s" && display == "rpm" {
        return Ok(60.0 / (2.0 * std::f64::consts::PI));
    }
    Err(format!(
        "display unit \"{display}\" for unit \"{unit}\" is unknown (known: \"rad\"->\"deg\" in any unit, rad/s->rpm)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compound_units() {
        assert_eq!(parse("N.m.s/rad").unwrap().exp, [1, 2, -1, 0, 0, 0, 0, -1]);
        assert_eq!(parse("1/(kg.m2)").unwrap().exp, [-1, -2, 0, 0, 0, 0, 0, 0]);
        assert_eq!(parse("rad/s2").unwrap().exp, [0, 0, -2, 0, 0, 0, 0, 1]);
        assert_eq!(parse("m/s").unwrap().exp, [0, 1, -1, 0, 0, 0, 0, 0]);
        assert!((parse("mm").unwrap().factor - 1e-3).abs() < 1e-18);
        assert!(parse("furlong").is_none());
        assert!(parse("m/s/s").is_none());
    }

    #[test]
    fn degrees() {
        assert_eq!(display_factor("rad", "deg").unwrap(), 57.29577951308232);
        assert_eq!(DEG_PER_RAD, 180.0 / std::f64::consts::PI);
        assert_eq!(display_factor("rad/s", "deg/s").unwrap(), DEG_PER_RAD);
        assert!(display_factor("m", "deg").is_err());
    }
}
