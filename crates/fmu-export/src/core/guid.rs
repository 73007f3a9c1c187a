//! The GUID (FMI 2.0) and the instantiationToken (FMI 3.0) of a model: a 128-bit hash of its
//! declaration, written as a UUID. It is a `const fn`, so an exported model's token is worked out
//! when the FMU is compiled and fmi2Instantiate compares two strings instead of rendering the
//! XML; fmu-build writes the same value into modelDescription.xml. The XML follows from the
//! declaration and the layer's way of writing it, named by [`FORMAT`]: a test fails when the
//! example model's XML changes while its GUID does not (docs/FMI.md, "modelDescription.xml and
//! the GUID").

use crate::model::{ModelInfo, Var};

/// The layout of the FMI 2.0 XML the layer writes for a declaration. Bump it whenever the layer
/// starts to write a different XML for the same declaration, so that the GUID changes with the
/// XML.
pub const FORMAT: &str = "fmu-export model description 1";

/// The same for the FMI 3.0 XML and its instantiationToken.
pub const FORMAT_FMI3: &str = "fmu-export FMI 3.0 model description 2";

/// The interface a token is for: FMI 2.0 and FMI 3.0 descriptions of one model differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// FNV-1a, 128 bits: simple enough for `const fn`, and a GUID only has to change with its input.
#[derive(Clone, Copy)]
struct Fnv(u128);

const FNV_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

impl Fnv {
    const fn bytes(self, b: &[u8]) -> Fnv {
        let mut h = self.0;
        let mut i = 0;
        while i < b.len() {
            h ^= b[i] as u128;
            h = h.wrapping_mul(FNV_PRIME);
            i += 1;
        }
        Fnv(h)
    }
    const fn u64(self, x: u64) -> Fnv {
        self.bytes(&x.to_le_bytes())
    }
    /// Length first, so that ("ab", "c") and ("a", "bc") differ.
    const fn str(self, s: &str) -> Fnv {
        self.u64(s.len() as u64).bytes(s.as_bytes())
    }
    const fn f64(self, x: f64) -> Fnv {
        self.u64(x.to_bits())
    }
    const fn flag(self, b: bool) -> Fnv {
        self.u64(b as u64)
    }
    const fn opt_str(self, s: Option<&str>) -> Fnv {
        match s {
            Some(s) => self.u64(1).str(s),
            None => self.u64(0),
        }
    }
    const fn opt_f64(self, x: Option<f64>) -> Fnv {
        match x {
            Some(x) => self.u64(1).f64(x),
            None => self.u64(0),
        }
    }
    const fn opt_usize(self, x: Option<usize>) -> Fnv {
        match x {
            Some(x) => self.u64(1).u64(x as u64),
            None => self.u64(0),
        }
    }
    const fn var(self, v: &Var) -> Fnv {
        let mut h = self
            .str(v.name)
            .u64(v.ty as u64)
            .u64(v.causality as u64)
            .u64(v.variability as u64);
        h = match v.initial {
            Some(i) => h.u64(1).u64(i as u64),
            None => h.u64(0),
        };
        h = h
            .opt_str(v.unit)
            .opt_str(v.display_unit)
            .str(v.description)
            .f64(v.start)
            .opt_f64(v.min)
            .opt_f64(v.max)
            .opt_f64(v.nominal)
            .opt_usize(v.derivative_of);
        match v.depends_on {
            Some(d) => {
                h = h.u64(1).u64(d.len() as u64);
                let mut i = 0;
                while i < d.len() {
                    h = h.u64(d[i] as u64);
                    i += 1;
                }
                h
            }
            None => h.u64(0),
        }
    }
}

/// The hash of everything in `info` that the XML for `standard` is written from.
pub const fn declaration_hash(info: &ModelInfo, standard: Standard) -> u128 {
    let e = &info.default_experiment;
    let format = match standard {
        Standard::Fmi2 => FORMAT,
        Standard::Fmi3 => FORMAT_FMI3,
    };
    let mut h = Fnv(FNV_OFFSET)
        .str(format)
        .u64(standard as u64)
        .str(info.name)
        .str(info.description)
        .str(info.version)
        .flag(info.model_exchange)
        .flag(info.co_simulation)
        .u64(info.event_indicators as u64)
        .flag(info.directional_derivatives)
        .flag(info.variable_step)
        .f64(e.start)
        .f64(e.stop)
        .f64(e.tolerance)
        .f64(e.step)
        .u64(info.variables.len() as u64);
    let mut i = 0;
    while i < info.variables.len() {
        h = h.var(&info.variables[i]);
        i += 1;
    }
    h.0
}

/// `h` as a braced UUID string, with the version and variant bits of a custom (version 8) UUID.
pub fn uuid_text(h: u128) -> String {
    let mut b = h.to_be_bytes();
    b[6] = (b[6] & 0x0f) | 0x80;
    b[8] = (b[8] & 0x3f) | 0x80;
    let x = u128::from_be_bytes(b);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        x >> 96,
        (x >> 80) & 0xffff,
        (x >> 64) & 0xffff,
        (x >> 48) & 0xffff,
        x & 0xffff_ffff_ffff
    )
}

/// The GUID or instantiationToken of `info` (worked out at run time: fmu-build, tests).
pub fn token(info: &ModelInfo, standard: Standard) -> String {
    uuid_text(declaration_hash(info, standard))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::example::Oscillator;
    use crate::model::FmuModel;

    /// FNV-1a, 64 bits, of a text (only to notice that it changed).
    fn fingerprint(s: &str) -> u64 {
        s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
        })
    }

    /// If this fails because the example's declaration changed, update all four values. If only
    /// an XML fingerprint changed (the layer now writes a different XML for the same
    /// declaration), bump [`FORMAT`] (FMI 2.0) or [`FORMAT_FMI3`] first, so that every model's
    /// GUID or instantiationToken changes with its XML.
    #[test]
    fn the_guid_changes_when_the_xml_does() {
        let info = &Oscillator::INFO;
        let got = (
            fingerprint(&crate::fmi2::xml::canonical(info).unwrap()),
            token(info, Standard::Fmi2),
            fingerprint(&crate::fmi3::xml::canonical(info).unwrap()),
            token(info, Standard::Fmi3),
        );
        let expected = (
            10371680742269942811,
            String::from("{c9bc9eb7-7f46-8b6d-a8d3-7480c31ed71a}"),
            6883652243156193465,
            String::from("{6ff3c6db-2c8c-88f5-acba-d7d57e5f1a57}"),
        );
        assert_eq!(got, expected);
    }

    #[test]
    fn every_part_of_the_declaration_counts() {
        let info = Oscillator::INFO;
        let base = declaration_hash(&info, Standard::Fmi2);
        assert_ne!(base, declaration_hash(&info, Standard::Fmi3));
        let mut vars: Vec<Var> = info.variables.to_vec();
        let changes: [fn(&mut Var); 6] = [
            |v| v.start += 1.0,
            |v| v.description = "other",
            |v| v.min = Some(-1e9),
            |v| v.nominal = Some(2.0),
            |v| v.unit = Some("m"),
            |v| v.depends_on = Some(&[]),
        ];
        for change in changes {
            let saved = vars[0];
            change(&mut vars[0]);
            let leaked: &'static [Var] = Box::leak(vars.clone().into_boxed_slice());
            let other = ModelInfo {
                variables: leaked,
                ..info
            };
            assert_ne!(declaration_hash(&other, Standard::Fmi2), base);
            vars[0] = saved;
        }
        let other = ModelInfo {
            version: "another",
            ..info
        };
        assert_ne!(declaration_hash(&other, Standard::Fmi2), base);
    }

    #[test]
    fn tokens_are_uuids_of_version_8() {
        let t = token(&Oscillator::INFO, Standard::Fmi2);
        assert_eq!(t.len(), 38, "{t}");
        assert!(t.starts_with('{') && t.ends_with('}'));
        let parts: Vec<&str> = t[1..37].split('-').collect();
        assert_eq!(
            parts.iter().map(|p| p.len()).collect::<Vec<_>>(),
            [8, 4, 4, 4, 12]
        );
        assert!(parts[2].starts_with('8'), "{t}");
        assert!("89ab".contains(&parts[3][..1]), "{t}");
    }
}
