//! The documented byte format of a serialized FMU state (docs/FMI.md, "FMU state format"), as
//! far as tests that forge states need it: where the payload and its values array lie, and the
//! checksum recomputed after a change, as anyone could.

use std::ops::Range;

/// Where the parts of a serialized state lie.
pub struct Layout {
    /// The postcard payload.
    pub payload: Range<usize>,
    /// The values array inside it: one little-endian f64 per variable, by value reference.
    pub values: Range<usize>,
}

/// The layout of `bytes` with `n` values, or why it does not fit the documented format: the
/// payload starts with the state-machine state (one byte), the time (f64) and the number of
/// values (a varint) followed by the values.
pub fn layout(bytes: &[u8], n: usize) -> Result<Layout, String> {
    if bytes.len() < 12 {
        return Err(format!("{} bytes: shorter than the header", bytes.len()));
    }
    let g = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    let head = 12 + g + 8;
    let p = u64::from_le_bytes(bytes[12 + g..head].try_into().unwrap()) as usize;
    if head + p + 4 != bytes.len() {
        return Err("the payload length does not match the size".into());
    }
    let mut at = head + 1 + 8;
    let mut count = 0u64;
    for k in 0..10 {
        let b = bytes[at];
        at += 1;
        count |= u64::from(b & 0x7f) << (7 * k);
        if b & 0x80 == 0 {
            break;
        }
    }
    if count as usize != n || at + 8 * n > head + p {
        return Err(format!("{count} values where {n} are declared"));
    }
    Ok(Layout {
        payload: head..head + p,
        values: at..at + 8 * n,
    })
}

/// Recompute the CRC-32 at the end of `bytes` after a change.
pub fn recompute_checksum(bytes: &mut [u8]) {
    let body = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..body]);
    bytes[body..].copy_from_slice(&crc.to_le_bytes());
}

/// Every offset inside `within` at which the 8 bytes of `x` (little-endian) begin.
pub fn find_f64(bytes: &[u8], within: Range<usize>, x: f64) -> Vec<usize> {
    let needle = x.to_le_bytes();
    let end = within.end.saturating_sub(7);
    (within.start..end)
        .filter(|&i| bytes[i..i + 8] == needle)
        .collect()
}
