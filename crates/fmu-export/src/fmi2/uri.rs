//! fmuResourceLocation: a `file:` URI (RFC 8089) with percent-encoding, turned into a path.

use std::path::PathBuf;

/// Decode `file:///a/b%20c`, `file://localhost/a/b`, `file:/a/b` (the forms importers send) into a
/// path; a plain absolute path (some older importers send one) is taken as it is. Other schemes
/// and remote hosts are errors.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    if uri.starts_with('/') {
        return Ok(PathBuf::from(uri));
    }
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| format!("\"{uri}\" is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority up to the next '/': empty or localhost
        let (host, p) = after.split_at(after.find('/').unwrap_or(after.len()));
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("\"{uri}\" names the remote host \"{host}\""));
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("\"{uri}\" has no absolute path"));
    }
    let path = path.split(['?', '#']).next().unwrap_or(path);
    Ok(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok());
            let byte = hex
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-escape at byte {i} of \"{s}\""))?;
            out.push(byte);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("\"{s}\" decodes to invalid UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_importers_send() {
        assert_eq!(
            file_uri_to_path("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            file_uri_to_path("file://localhost/x/y/").unwrap(),
            PathBuf::from("/x/y/")
        );
        assert_eq!(
            file_uri_to_path("file:/x/%C3%A4").unwrap(),
            PathBuf::from("/x/ä")
        );
    }

    #[test]
    fn bad_uris_are_explained() {
        assert!(file_uri_to_path("http://x/y")
            .unwrap_err()
            .contains("not a file"));
        assert!(file_uri_to_path("file://server/share")
            .unwrap_err()
            .contains("remote host"));
        assert!(file_uri_to_path("file:///a%2")
            .unwrap_err()
            .contains("percent"));
        assert!(file_uri_to_path("file:relative").is_err());
    }
}
