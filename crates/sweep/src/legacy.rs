//! The journal of format version 1 ([`OLD_VERSION`]), which this version refuses.
//!
//! Version 1 journaled positional rows of f64, decoded by position:
//!
//! ```text
//! header  MAGIC | version 1 (u32) | 0 (u32) | fingerprint (u64) | n (u64) | row width (u64) | FNV-1a of the above (u64)
//! record  "REC1" | 0 (u32) | index (u64) | rows (u64) | FNV-1a of the head (u64) | rows x width f64 | FNV-1a of the record (u64)
//! ```
//!
//! all little-endian. [`v1_bytes`] writes one, so that the refusal of an old journal
//! (by the journal and by every study that resumes from one) can be tested.

use crate::journal::{MAGIC, OLD_VERSION, fnv1a};

/// The bytes of a version-1 journal of `n` points with the given fingerprint, holding
/// one record: point 0, one row of eight floats.
pub fn v1_bytes(fingerprint: u64, n: u64) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&OLD_VERSION.to_le_bytes());
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&fingerprint.to_le_bytes());
    b.extend_from_slice(&n.to_le_bytes());
    b.extend_from_slice(&8u64.to_le_bytes());
    let sum = fnv1a(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    let start = b.len();
    b.extend_from_slice(b"REC1");
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&0u64.to_le_bytes());
    b.extend_from_slice(&1u64.to_le_bytes());
    let head = fnv1a(&b[start..]);
    b.extend_from_slice(&head.to_le_bytes());
    for v in [2.0f64, 1.0, 0.0, 0.5, 0.25, 0.125, 0.0, 0.5] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let sum = fnv1a(&b[start..]);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}
