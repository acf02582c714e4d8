//! The journal, checked exhaustively: every single-byte change of a small journal is
//! refused, every truncation keeps exactly the records wholly before the cut, a journal
//! of another sweep, record type, format version or in use is refused. The random
//! choices come from SplitMix64 seeded with [`SEED`], so a failure is reproducible.

use poincare::rng::SplitMix64;
use std::path::{Path, PathBuf};

use sweep::journal::{self, Header, Journal};
use sweep::legacy::v1_bytes;

/// The records of the small journal of these tests: vectors of floats.
type Payloads = journal::Records<Vec<f64>>;

/// Seed of every random choice in this file.
const SEED: u64 = 0x00fa_0175_eed5_2026;

/// The seeded generator of one stream of choices: SplitMix64 from [`SEED`].
fn seeded(k: u64) -> SplitMix64 {
    SplitMix64::new(SEED ^ k.wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// A journal of four points with payloads of several sizes (no rows, NaNs with
/// payloads, infinities, signed zeros), written through [`Journal`]; returns the
/// header, the payloads by index and the byte ranges of the records.
fn small_journal(path: &Path) -> (Header, Payloads, Vec<(usize, usize)>) {
    let header = Header {
        fingerprint: 0x0123_4567_89ab_cdef,
        n: 6,
        record: "test.Floats".into(),
        schema: 1,
    };
    let mut done: Payloads = vec![None; 6];
    done[3] = Some(vec![1.5, -0.0, f64::INFINITY, 2.0, 3.0, 4.0]);
    done[0] = Some(vec![]);
    done[5] = Some(vec![f64::from_bits(0x7ff8_0000_dead_beef), 1e-300, -7.25]);
    done[1] = Some((0..12).map(|v| v as f64 / 3.0).collect());
    let mut ranges = Vec::new();
    let mut at = journal::HEADER_LEN;
    let opened = Journal::open::<Vec<f64>>(path, &header, false).unwrap();
    assert!(opened.done.iter().all(Option::is_none));
    let mut j = opened.journal;
    for i in [3, 0, 5, 1] {
        let p = done[i].as_ref().unwrap();
        j.append(i, p).unwrap();
        // postcard: the length as one varint byte (< 128), then each value's 8 bytes.
        let len = journal::RECORD_HEAD_LEN + 1 + 8 * p.len() + journal::RECORD_TAIL_LEN;
        ranges.push((at, at + len));
        at += len;
    }
    j.sync().unwrap();
    (header, done, ranges)
}

/// The small journal written in a fresh folder (removed when this is dropped), with its
/// path, header, payloads, the byte ranges of its records and its bytes as written.
struct Fixture {
    _dir: tempfile::TempDir,
    path: PathBuf,
    header: Header,
    done: Payloads,
    ranges: Vec<(usize, usize)>,
    bytes: Vec<u8>,
}

fn fixture() -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("j.journal");
    let (header, done, ranges) = small_journal(&path);
    let bytes = std::fs::read(&path).unwrap();
    Fixture {
        _dir: dir,
        path,
        header,
        done,
        ranges,
        bytes,
    }
}

/// The journal at `path` opened for `header`, which must succeed.
fn reopen(path: &Path, header: &Header) -> journal::Opened<Vec<f64>> {
    Journal::open::<Vec<f64>>(path, header, false).unwrap()
}

/// Why opening the journal at `path` for `header` is refused, which it must be.
fn refusal(path: &Path, header: &Header) -> String {
    Journal::open::<Vec<f64>>(path, header, false)
        .unwrap_err()
        .to_string()
}

fn same_bits(a: &Payloads, b: &Payloads) -> bool {
    let bits = |v: &Payloads| -> Vec<Option<Vec<u64>>> {
        v.iter()
            .map(|p| p.as_ref().map(|p| p.iter().map(|x| x.to_bits()).collect()))
            .collect()
    };
    bits(a) == bits(b)
}

#[test]
fn a_journal_reads_back_bit_for_bit() {
    let f = fixture();
    assert_eq!(f.bytes.len(), f.ranges.last().unwrap().1);
    let (read, whole) = journal::read::<Vec<f64>>(&f.bytes, &f.header).unwrap();
    assert_eq!(whole, f.bytes.len());
    assert!(same_bits(&read, &f.done));
    let opened = reopen(&f.path, &f.header);
    assert!(same_bits(&opened.done, &f.done));
    assert_eq!(opened.torn_bytes, 0);
}

/// Every change confined to one byte, anywhere in the file, is refused as corruption
/// (FNV-1a detects every one), and the file is left as it was.
#[test]
fn every_single_byte_change_of_a_journal_is_refused() {
    let f = fixture();
    let mut rng = seeded(1);
    for at in 0..f.bytes.len() {
        for mask in [0x01, 0x80, 0xff, rng.index(1, 256) as u8] {
            let mut b = f.bytes.clone();
            b[at] ^= mask;
            match journal::read::<Vec<f64>>(&b, &f.header) {
                Err(journal::Refusal::Corrupt(_)) => {}
                Err(journal::Refusal::NotAJournal) => assert!(at < 8, "byte {at}"),
                other => panic!("byte {at} ^ {mask:#x}: {other:?}"),
            }
        }
        if at % 5 == 0 {
            let mut b = f.bytes.clone();
            b[at] ^= rng.index(1, 256) as u8;
            std::fs::write(&f.path, &b).unwrap();
            let e = refusal(&f.path, &f.header);
            assert!(
                e.contains(&f.path.display().to_string()) && e.contains("corrupt"),
                "{e}"
            );
            assert_eq!(
                std::fs::read(&f.path).unwrap(),
                b,
                "byte {at}: file changed"
            );
        }
    }
}

/// Every truncation keeps exactly the records wholly before the cut, cuts the file back
/// to them, and further records append after them.
#[test]
fn every_truncation_keeps_the_records_before_the_cut() {
    let f = fixture();
    let order = [3usize, 0, 5, 1];
    for len in 0..=f.bytes.len() {
        std::fs::write(&f.path, &f.bytes[..len]).unwrap();
        let opened = reopen(&f.path, &f.header);
        let mut expected: Payloads = vec![None; 6];
        let mut keep = journal::HEADER_LEN;
        for (r, &(_, end)) in f.ranges.iter().enumerate() {
            if end <= len {
                expected[order[r]] = f.done[order[r]].clone();
                keep = end;
            }
        }
        assert!(same_bits(&opened.done, &expected), "cut at {len}");
        let torn = if len < journal::HEADER_LEN {
            0
        } else {
            len - keep
        };
        assert_eq!(opened.torn_bytes as usize, torn, "cut at {len}");
        assert_eq!(
            std::fs::read(&f.path).unwrap(),
            f.bytes[..keep],
            "cut at {len}"
        );
        // Resume: the missing points append after the kept ones.
        let mut j = opened.journal;
        for i in 0..6 {
            if expected[i].is_none()
                && let Some(p) = &f.done[i]
            {
                j.append(i, p).unwrap();
            }
        }
        drop(j);
        let again = reopen(&f.path, &f.header);
        assert!(same_bits(&again.done, &f.done), "cut at {len}, resumed");
    }
}

/// Zeros from the last whole record on (what a machine crash can leave of unflushed
/// appends) are a torn tail; zeros followed by records are corruption.
#[test]
fn a_zero_filled_tail_is_dropped_and_zeros_inside_are_refused() {
    let f = fixture();
    for zeros in [1, 8, journal::RECORD_HEAD_LEN, 4096] {
        let mut b = f.bytes.clone();
        b.resize(f.bytes.len() + zeros, 0);
        std::fs::write(&f.path, &b).unwrap();
        let opened = reopen(&f.path, &f.header);
        assert!(same_bits(&opened.done, &f.done), "{zeros} zeros");
        assert_eq!(opened.torn_bytes as usize, zeros);
        assert_eq!(std::fs::read(&f.path).unwrap(), f.bytes);
    }
    // A zeroed record before the last one.
    let (a, b) = f.ranges[1];
    let mut z = f.bytes.clone();
    z[a..b].fill(0);
    std::fs::write(&f.path, &z).unwrap();
    let e = refusal(&f.path, &f.header);
    assert!(e.contains("corrupt") && e.contains("record 1"), "{e}");
    assert_eq!(std::fs::read(&f.path).unwrap(), z);
}

#[test]
fn a_journal_of_another_sweep_or_version_or_in_use_is_refused() {
    let f = fixture();
    for other in [
        Header {
            fingerprint: f.header.fingerprint ^ 1,
            ..f.header.clone()
        },
        Header {
            n: 7,
            ..f.header.clone()
        },
    ] {
        let e = refusal(&f.path, &other);
        assert!(e.contains("belongs to a different sweep"), "{e}");
        assert_eq!(std::fs::read(&f.path).unwrap(), f.bytes);
    }
    // Another record type, or another schema version of the same type.
    for other in [
        Header {
            record: "fig6.SpeedPoint".into(),
            ..f.header.clone()
        },
        Header {
            schema: 2,
            ..f.header.clone()
        },
    ] {
        assert_eq!(
            journal::read::<Vec<f64>>(&f.bytes, &other),
            Err(journal::Refusal::RecordType {
                record: "test.Floats".into(),
                schema: 1
            })
        );
        let e = refusal(&f.path, &other);
        assert!(
            e.contains("holds records of type test.Floats (schema 1)")
                && e.contains(&format!(
                    "writes {} (schema {})",
                    other.record, other.schema
                ))
                && e.contains("delete it, or pass --fresh"),
            "{e}"
        );
        assert_eq!(std::fs::read(&f.path).unwrap(), f.bytes);
    }
    // A newer format version with a valid header checksum.
    let mut v3 = f.bytes.clone();
    v3[8] = 3;
    let sum = journal::fnv1a(&v3[0..72]);
    v3[72..80].copy_from_slice(&sum.to_le_bytes());
    assert_eq!(
        journal::read::<Vec<f64>>(&v3, &f.header),
        Err(journal::Refusal::Version(3))
    );
    std::fs::write(&f.path, &v3).unwrap();
    let e = refusal(&f.path, &f.header);
    assert!(e.contains("format version 3"), "{e}");
    // A journal of format version 1 (rows of floats), as older versions wrote it.
    let v1 = v1_bytes(f.header.fingerprint, f.header.n);
    assert_eq!(
        journal::read::<Vec<f64>>(&v1, &f.header),
        Err(journal::Refusal::Old)
    );
    std::fs::write(&f.path, &v1).unwrap();
    let e = refusal(&f.path, &f.header);
    assert!(
        e.contains("written by an older version") && e.contains("delete it, or pass --fresh"),
        "{e}"
    );
    assert_eq!(std::fs::read(&f.path).unwrap(), v1);
    // --fresh discards it.
    let opened = Journal::open::<Vec<f64>>(&f.path, &f.header, true).unwrap();
    assert!(opened.done.iter().all(Option::is_none));
    assert_eq!(std::fs::read(&f.path).unwrap(), f.header.to_bytes());
    // In use: a second open is refused while the first holds the journal.
    let e = refusal(&f.path, &f.header);
    assert!(e.contains("in use by another run"), "{e}");
    drop(opened);
    assert!(Journal::open::<Vec<f64>>(&f.path, &f.header, false).is_ok());
}
