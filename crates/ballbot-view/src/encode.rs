//! Numbers for the page: columns as base64 of little-endian floats (5.3 characters per value as
//! float32, against 8 to 20 as decimal text), decoded in the page into typed arrays without
//! parsing; and JSON strings safe inside a `<script>` element.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with padding (what the browser's `atob` reads).
pub fn base64(bytes: &[u8]) -> String {
    let sextet = |n: u32, k: u32| ALPHABET[((n >> (18 - 6 * k)) & 63) as usize];
    let mut out = Vec::with_capacity(bytes.len().div_ceil(3) * 4);
    let mut chunks = bytes.chunks_exact(3);
    for c in &mut chunks {
        let n = (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2]);
        out.extend_from_slice(&[sextet(n, 0), sextet(n, 1), sextet(n, 2), sextet(n, 3)]);
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        let b1 = rest.get(1).copied().unwrap_or(0);
        let n = (u32::from(rest[0]) << 16) | (u32::from(b1) << 8);
        out.extend_from_slice(&[sextet(n, 0), sextet(n, 1)]);
        out.push(if rest.len() == 2 { sextet(n, 2) } else { b'=' });
        out.push(b'=');
    }
    String::from_utf8(out).expect("base64 is ASCII")
}

/// `values` as float32 (the page draws in float32; 7 significant digits).
pub fn f32_base64(values: &[f64]) -> String {
    let mut bytes = Vec::with_capacity(4 * values.len());
    for &v in values {
        bytes.extend_from_slice(&(v as f32).to_le_bytes());
    }
    base64(&bytes)
}

/// `values` as float64 (the time axis: a long run's times keep their 1 ms steps).
pub fn f64_base64(values: &[f64]) -> String {
    let mut bytes = Vec::with_capacity(8 * values.len());
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    base64(&bytes)
}

/// A JSON string literal of `s`; `<`, `>` and `&` are escaped so that no `</script>` or `<!--`
/// in a title can end the element the JSON is in.
pub fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' | '>' | '&' | '\u{2028}' | '\u{2029}' => {
                out.push_str(&format!("\\u{:04x}", c as u32))
            }
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `s` as HTML text.
pub fn html_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in cases {
            assert_eq!(base64(plain.as_bytes()), coded, "{plain:?}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
        // 1.0f32 little-endian is 00 00 80 3f.
        assert_eq!(f32_base64(&[1.0]), base64(&[0, 0, 0x80, 0x3f]));
    }

    #[test]
    fn json_strings_cannot_end_a_script_element() {
        let s = json_string("a \"b\"\\ </script><!-- \n\u{1}");
        assert_eq!(
            s,
            r#""a \"b\"\\ \u003c/script\u003e\u003c!-- \u000a\u0001""#
        );
        assert_eq!(html_text("<b>&\"</b>"), "&lt;b&gt;&amp;&quot;&lt;/b&gt;");
    }
}
