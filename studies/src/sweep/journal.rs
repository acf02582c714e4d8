//! The journal of a resumable sweep: an append-only binary file of checksummed records.
//!
//! ```text
//!     header (48 bytes):  magic "ROTORJNL" | version u32 | 0 u32 | fingerprint u64
//!                         | n u64 | row width u64 | FNV-1a 64 of the 40 bytes before
//!     record (per point): "REC1" | 0 u32 | index u64 | rows u64
//!                         | FNV-1a 64 of these 24 bytes                   (frame head)
//!                         | rows x row width f64                           (payload)
//!                         | FNV-1a 64 of the frame head and the payload    (frame tail)
//! ```
//!
//! Every integer and float is little-endian, so a journal holds each payload bit for
//! bit. The fingerprint hashes everything that determines the sweep's results; `n` is
//! the number of points. FNV-1a detects every change confined to one byte (each step of
//! the hash is a bijection of its state), and a random change of several bytes with
//! probability 1 - 2^-64.
//!
//! A record is written with one `write` as soon as its point is computed, so a run
//! killed at any moment leaves whole records followed by at most one partial record
//! (the *torn tail*); the file is flushed to disk every [`SYNC_INTERVAL`] and when the
//! sweep ends. On opening:
//!
//! - a torn tail (the file ends inside a record, or inside the header while it was being
//!   created, or in zeros from its last whole record on, as a crash of the machine can
//!   leave the unflushed end of a file) is dropped: the file is cut back to its last
//!   whole record and the points after it are computed again;
//! - a whole record or header whose checksum fails, a record head without its marker, an
//!   index out of range, a point recorded twice, an unknown format version or a file
//!   that is not a journal is corruption: the sweep refuses to run, naming the journal
//!   and the record, and nothing is changed;
//! - a journal of another sweep (fingerprint, `n` or row width) is refused as such.
//!
//! While a sweep runs it holds an exclusive lock on its journal, so a second run of the
//! same sweep into the same output refuses to start instead of interleaving records.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Result, bail};

/// First bytes of every journal.
pub const MAGIC: [u8; 8] = *b"ROTORJNL";
/// The format version this program writes and reads.
pub const VERSION: u32 = 1;
/// Bytes of the header.
pub const HEADER_LEN: usize = 48;
/// First bytes of every record.
pub const RECORD_MAGIC: [u8; 4] = *b"REC1";
/// Bytes of a record's head (marker, index, row count, head checksum).
pub const RECORD_HEAD_LEN: usize = 32;
/// Bytes of a record's tail (the frame checksum).
pub const RECORD_TAIL_LEN: usize = 8;
/// How often records are flushed to disk while a sweep runs.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(2);

/// FNV-1a, 64 bits.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_from(0xcbf2_9ce4_8422_2325, bytes)
}

fn fnv1a_from(mut h: u64, bytes: &[u8]) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}

/// What a journal's header says: the sweep it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// Hash of everything that determines the results.
    pub fingerprint: u64,
    /// Number of points of the sweep.
    pub n: u64,
    /// Width of every payload row.
    pub row_width: u64,
}

impl Header {
    /// The header's bytes, checksum included.
    pub fn to_bytes(&self) -> [u8; HEADER_LEN] {
        let mut b = [0u8; HEADER_LEN];
        b[0..8].copy_from_slice(&MAGIC);
        b[8..12].copy_from_slice(&VERSION.to_le_bytes());
        b[16..24].copy_from_slice(&self.fingerprint.to_le_bytes());
        b[24..32].copy_from_slice(&self.n.to_le_bytes());
        b[32..40].copy_from_slice(&self.row_width.to_le_bytes());
        let sum = fnv1a(&b[0..40]);
        b[40..48].copy_from_slice(&sum.to_le_bytes());
        b
    }
}

/// One whole record found in a journal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// The point's index.
    pub index: u64,
    /// Number of payload rows.
    pub rows: u64,
    /// Byte offset of the record in the file.
    pub start: usize,
    /// Byte offset just past the record.
    pub end: usize,
}

impl Frame {
    /// The payload's bytes within the journal's bytes.
    fn payload<'a>(&self, bytes: &'a [u8]) -> &'a [u8] {
        &bytes[self.start + RECORD_HEAD_LEN..self.end - RECORD_TAIL_LEN]
    }
}

/// The structure of a journal's bytes: its header and whole records.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scan {
    /// The header.
    pub header: Header,
    /// Every whole record, in file order.
    pub frames: Vec<Frame>,
    /// Length of the whole part (header and whole records); bytes past it are a torn tail.
    pub whole_len: usize,
}

/// Why a journal cannot be used.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// The file is damaged (the reason, naming the record and its byte offset).
    Corrupt(String),
    /// The file is not a journal of this format.
    NotAJournal,
    /// A journal of another format version.
    Version(u32),
    /// A journal of another sweep.
    DifferentSweep,
}

/// The header and whole records of a journal's bytes, or why they are not a journal.
/// The bytes must hold at least a whole header ([`HEADER_LEN`]).
pub fn scan(bytes: &[u8]) -> std::result::Result<Scan, Refusal> {
    if bytes.len() < HEADER_LEN {
        return Err(if bytes.starts_with(&MAGIC[..bytes.len().min(8)]) {
            Refusal::Corrupt(format!(
                "the header is cut short ({} of {HEADER_LEN} bytes)",
                bytes.len()
            ))
        } else {
            Refusal::NotAJournal
        });
    }
    if bytes[0..8] != MAGIC {
        return Err(Refusal::NotAJournal);
    }
    if u64_at(bytes, 40) != fnv1a(&bytes[0..40]) {
        return Err(Refusal::Corrupt("header checksum mismatch".into()));
    }
    let version = u32_at(bytes, 8);
    if version != VERSION {
        return Err(Refusal::Version(version));
    }
    if u32_at(bytes, 12) != 0 {
        return Err(Refusal::Corrupt("unknown header flags".into()));
    }
    let header = Header {
        fingerprint: u64_at(bytes, 16),
        n: u64_at(bytes, 24),
        row_width: u64_at(bytes, 32),
    };
    let mut frames = Vec::new();
    let mut pos = HEADER_LEN;
    loop {
        let left = bytes.len() - pos;
        if left < RECORD_HEAD_LEN || bytes[pos..].iter().all(|b| *b == 0) {
            // Nothing more, a torn record head, or a tail the file system extended
            // without writing it (a crash before the data reached the disk).
            break;
        }
        let head = &bytes[pos..pos + RECORD_HEAD_LEN];
        let record = frames.len();
        if head[0..4] != RECORD_MAGIC
            || u32_at(head, 4) != 0
            || u64_at(head, 24) != fnv1a(&head[0..24])
        {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {pos}: damaged record head"
            )));
        }
        let (index, rows) = (u64_at(head, 8), u64_at(head, 16));
        if index >= header.n {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {pos}: point {index} out of range (the sweep has {} points)",
                header.n
            )));
        }
        let Some(len) = rows
            .checked_mul(header.row_width)
            .and_then(|v| v.checked_mul(8))
            .and_then(|v| v.checked_add((RECORD_HEAD_LEN + RECORD_TAIL_LEN) as u64))
            .and_then(|v| usize::try_from(v).ok())
        else {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {pos}: impossible row count {rows}"
            )));
        };
        if len > left {
            break; // a torn record
        }
        let end = pos + len;
        let sum = fnv1a(&bytes[pos..end - RECORD_TAIL_LEN]);
        if u64_at(bytes, end - RECORD_TAIL_LEN) != sum {
            return Err(Refusal::Corrupt(format!(
                "record {record} (point {index}) at byte {pos}: checksum mismatch"
            )));
        }
        frames.push(Frame {
            index,
            rows,
            start: pos,
            end,
        });
        pos = end;
    }
    Ok(Scan {
        header,
        frames,
        whole_len: pos,
    })
}

/// The payload of every point of a sweep, by index (`None` where not yet computed).
pub type Payloads = Vec<Option<Vec<f64>>>;

/// The payloads a journal's bytes hold for the sweep `expected`, by index, and the
/// length of their whole part; or why they cannot be used.
pub fn read(bytes: &[u8], expected: &Header) -> std::result::Result<(Payloads, usize), Refusal> {
    let s = scan(bytes)?;
    if s.header != *expected {
        return Err(Refusal::DifferentSweep);
    }
    let n = usize::try_from(expected.n).map_err(|_| Refusal::DifferentSweep)?;
    let mut done: Payloads = vec![None; n];
    for (record, f) in s.frames.iter().enumerate() {
        let slot = &mut done[f.index as usize];
        if slot.is_some() {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {}: point {} recorded twice",
                f.start, f.index
            )));
        }
        let payload = f
            .payload(bytes)
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect();
        *slot = Some(payload);
    }
    Ok((done, s.whole_len))
}

/// The bytes of the record of point `index` with `payload` (`rows` rows).
pub fn record_bytes(index: u64, rows: u64, payload: &[f64], out: &mut Vec<u8>) {
    out.clear();
    out.extend_from_slice(&RECORD_MAGIC);
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&index.to_le_bytes());
    out.extend_from_slice(&rows.to_le_bytes());
    let head = fnv1a(&out[0..24]);
    out.extend_from_slice(&head.to_le_bytes());
    for v in payload {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let sum = fnv1a(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// A journal open for appending, locked against other runs.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: File,
    header: Header,
    frame: Vec<u8>,
    last_sync: Instant,
    unsynced: bool,
}

/// What [`Journal::open`] found.
#[derive(Debug)]
pub struct Opened {
    /// The journal, ready for new records.
    pub journal: Journal,
    /// The payloads already there, by index.
    pub done: Payloads,
    /// Bytes of a torn tail dropped from the end of the file (0 if none).
    pub torn_bytes: u64,
}

fn refusal_message(path: &Path, r: &Refusal) -> String {
    let p = path.display();
    match r {
        Refusal::DifferentSweep => format!(
            "journal {p} belongs to a different sweep (other parameters, grid or settings): delete it, or pass --fresh"
        ),
        Refusal::Corrupt(why) => format!(
            "journal {p} is corrupt ({why}): delete it, or pass --fresh to start the sweep over"
        ),
        Refusal::NotAJournal => format!(
            "journal {p} is corrupt or not a journal of this program (no journal signature; perhaps one written by an earlier version): delete it, or pass --fresh to start the sweep over"
        ),
        Refusal::Version(v) => format!(
            "journal {p} is in format version {v}, this program reads version {VERSION}: delete it, or pass --fresh to start the sweep over"
        ),
    }
}

impl Journal {
    /// Opens the journal at `path` for the sweep `header`, creating it if need be, and
    /// returns the points already in it. With `fresh`, any previous content is discarded.
    /// A torn tail is cut off; any other damage, a journal of another sweep or a journal
    /// in use by another run is refused with one line naming the file, and the file is
    /// left as it was.
    pub fn open(path: &Path, header: Header, fresh: bool) -> Result<Opened> {
        let p = path.display();
        let mut file = match OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
        {
            Ok(f) => f,
            Err(e) => bail!("cannot open journal {p}: {e}"),
        };
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "journal {p} is in use by another run of this sweep: wait for it to end, or stop it"
            ),
            // A file system without locks: run unlocked.
            Err(std::fs::TryLockError::Error(_)) => {}
        }
        let n = usize::try_from(header.n)?;
        let mut bytes = Vec::new();
        if !fresh && let Err(e) = file.read_to_end(&mut bytes) {
            bail!("cannot read journal {p}: {e}");
        }
        let expected = header.to_bytes();
        let (done, keep, torn_bytes) =
            if bytes.is_empty() || (bytes.len() < HEADER_LEN && expected.starts_with(&bytes)) {
                // New, discarded, or torn while its header was written: start afresh.
                (vec![None; n], 0, bytes.len() as u64)
            } else {
                match read(&bytes, &header) {
                    Ok((done, whole)) => (done, whole, (bytes.len() - whole) as u64),
                    Err(r) => bail!("{}", refusal_message(path, &r)),
                }
            };
        let io = |what: &str, e: std::io::Error| anyhow::anyhow!("cannot {what} journal {p}: {e}");
        if keep == 0 {
            file.set_len(0).map_err(|e| io("reset", e))?;
            file.seek(SeekFrom::Start(0)).map_err(|e| io("reset", e))?;
            file.write_all(&expected).map_err(|e| io("write", e))?;
            file.sync_data().map_err(|e| io("sync", e))?;
        } else {
            if torn_bytes > 0 {
                file.set_len(keep as u64).map_err(|e| io("truncate", e))?;
            }
            file.seek(SeekFrom::Start(keep as u64))
                .map_err(|e| io("seek in", e))?;
        }
        Ok(Opened {
            journal: Journal {
                path: path.to_path_buf(),
                file,
                header,
                frame: Vec::new(),
                last_sync: Instant::now(),
                unsynced: false,
            },
            done,
            torn_bytes: if keep == 0 { 0 } else { torn_bytes },
        })
    }

    /// Appends the record of point `index` (its payload a whole number of rows), in one
    /// write; flushes to disk if the last flush is older than [`SYNC_INTERVAL`].
    pub fn append(&mut self, index: usize, payload: &[f64]) -> Result<()> {
        let w = self.header.row_width as usize;
        anyhow::ensure!(
            (index as u64) < self.header.n && w > 0 && payload.len().is_multiple_of(w),
            "point {index}: payload of {} values is not whole rows of {w}",
            payload.len()
        );
        record_bytes(
            index as u64,
            (payload.len() / w) as u64,
            payload,
            &mut self.frame,
        );
        if let Err(e) = self.file.write_all(&self.frame) {
            bail!("cannot write journal {}: {e}", self.path.display());
        }
        self.unsynced = true;
        if self.last_sync.elapsed() >= SYNC_INTERVAL {
            self.sync()?;
        }
        Ok(())
    }

    /// Flushes the records written so far to disk.
    pub fn sync(&mut self) -> Result<()> {
        if self.unsynced {
            if let Err(e) = self.file.sync_data() {
                bail!("cannot sync journal {}: {e}", self.path.display());
            }
            self.unsynced = false;
        }
        self.last_sync = Instant::now();
        Ok(())
    }
}
