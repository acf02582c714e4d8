//! The journal of a resumable sweep: an append-only binary file of checksummed records.
//!
//! ```text
//!     header (80 bytes):  magic "ROTORJNL" | version u32 | 0 u32 | fingerprint u64
//!                         | n u64 | record schema u32 | 0 u32
//!                         | record type name (32 bytes, UTF-8, zero padded)
//!                         | FNV-1a 64 of the 72 bytes before
//!     record (per point): "REC2" | 0 u32 | index u64 | payload length u64 (bytes)
//!                         | FNV-1a 64 of these 24 bytes                   (frame head)
//!                         | the point's record, serialized with postcard   (payload)
//!                         | FNV-1a 64 of the frame head and the payload    (frame tail)
//! ```
//!
//! Every integer of the frame is little-endian. The payload is the point's typed record
//! (a serde struct of the study, named in the header with its own schema version) in
//! postcard's format, which writes every `f64` as its 8 little-endian bytes, so a
//! journal holds each value bit for bit, NaNs included. The fingerprint hashes
//! everything that determines the sweep's results; `n` is the number of points. FNV-1a
//! detects every change confined to one byte (each step of the hash is a bijection of
//! its state), and a random change of several bytes with probability 1 - 2^-64.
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
//!   index out of range, a point recorded twice, a payload that does not decode as the
//!   header's record type or a file that is not a journal is corruption: the sweep
//!   refuses to run, naming the journal and the record, and nothing is changed;
//! - a journal of format version 1 (rows of floats, written by an older version of this
//!   program) or of a newer format version is refused as such;
//! - a journal of another record type or record schema version is refused as such;
//! - a journal of another sweep (fingerprint or `n`) is refused as such.
//!
//! While a sweep runs it holds an exclusive lock on its journal, so a second run of the
//! same sweep into the same output refuses to start instead of interleaving records.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Result, bail};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// First bytes of every journal.
pub const MAGIC: [u8; 8] = *b"ROTORJNL";
/// The format version this program writes and reads.
pub const VERSION: u32 = 2;
/// The format version of journals of rows of floats, written by older versions.
pub const OLD_VERSION: u32 = 1;
/// Bytes of a header of [`OLD_VERSION`].
pub const OLD_HEADER_LEN: usize = 48;
/// Bytes of the header.
pub const HEADER_LEN: usize = 80;
/// Longest record type name, in bytes.
pub const NAME_LEN: usize = 32;
/// First bytes of every record.
pub const RECORD_MAGIC: [u8; 4] = *b"REC2";
/// Bytes of a record's head (marker, index, payload length, head checksum).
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

/// What a journal's header says: the sweep it belongs to and the type of its records.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// Hash of everything that determines the results.
    pub fingerprint: u64,
    /// Number of points of the sweep.
    pub n: u64,
    /// Name of the record type (at most [`NAME_LEN`] bytes, no NUL).
    pub record: String,
    /// Schema version of the record type.
    pub schema: u32,
}

impl Header {
    /// The header's bytes, checksum included. Panics if the record name is longer than
    /// [`NAME_LEN`] bytes or holds a NUL (a programming error: the names are constants).
    pub fn to_bytes(&self) -> [u8; HEADER_LEN] {
        let name = self.record.as_bytes();
        assert!(
            name.len() <= NAME_LEN && !name.contains(&0),
            "record type name {:?} is not at most {NAME_LEN} bytes without NUL",
            self.record
        );
        let mut b = [0u8; HEADER_LEN];
        b[0..8].copy_from_slice(&MAGIC);
        b[8..12].copy_from_slice(&VERSION.to_le_bytes());
        b[16..24].copy_from_slice(&self.fingerprint.to_le_bytes());
        b[24..32].copy_from_slice(&self.n.to_le_bytes());
        b[32..36].copy_from_slice(&self.schema.to_le_bytes());
        b[40..40 + name.len()].copy_from_slice(name);
        let sum = fnv1a(&b[0..72]);
        b[72..80].copy_from_slice(&sum.to_le_bytes());
        b
    }
}

/// One whole record found in a journal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// The point's index.
    pub index: u64,
    /// Bytes of the payload.
    pub len: u64,
    /// Byte offset of the record in the file.
    pub start: usize,
    /// Byte offset just past the record.
    pub end: usize,
}

impl Frame {
    /// The payload's bytes within the journal's bytes.
    pub fn payload<'a>(&self, bytes: &'a [u8]) -> &'a [u8] {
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
    /// A journal of [`OLD_VERSION`], written by an older version of this program.
    Old,
    /// A journal of another (newer) format version.
    Version(u32),
    /// A journal of another record type or schema version: what it holds.
    RecordType {
        /// The record type name the journal holds.
        record: String,
        /// Its schema version.
        schema: u32,
    },
    /// A journal of another sweep.
    DifferentSweep,
}

/// Whether `bytes` start with a whole, intact header of [`OLD_VERSION`].
fn is_old(bytes: &[u8]) -> bool {
    bytes.len() >= OLD_HEADER_LEN
        && bytes[0..8] == MAGIC
        && u32_at(bytes, 8) == OLD_VERSION
        && u64_at(bytes, 40) == fnv1a(&bytes[0..40])
}

/// The header and whole records of a journal's bytes, or why they are not a journal.
/// The bytes must hold at least a whole header ([`HEADER_LEN`]), or a whole header of an
/// older version.
pub fn scan(bytes: &[u8]) -> std::result::Result<Scan, Refusal> {
    if is_old(bytes) {
        return Err(Refusal::Old);
    }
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
    if u64_at(bytes, 72) != fnv1a(&bytes[0..72]) {
        return Err(Refusal::Corrupt("header checksum mismatch".into()));
    }
    let version = u32_at(bytes, 8);
    if version != VERSION {
        return Err(Refusal::Version(version));
    }
    let name = &bytes[40..72];
    let name_len = name.iter().position(|b| *b == 0).unwrap_or(NAME_LEN);
    if u32_at(bytes, 12) != 0 || u32_at(bytes, 36) != 0 || name[name_len..].iter().any(|b| *b != 0)
    {
        return Err(Refusal::Corrupt("unknown header flags".into()));
    }
    let Ok(record) = std::str::from_utf8(&name[..name_len]) else {
        return Err(Refusal::Corrupt("record type name is not UTF-8".into()));
    };
    let header = Header {
        fingerprint: u64_at(bytes, 16),
        n: u64_at(bytes, 24),
        record: record.to_string(),
        schema: u32_at(bytes, 32),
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
        let (index, payload_len) = (u64_at(head, 8), u64_at(head, 16));
        if index >= header.n {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {pos}: point {index} out of range (the sweep has {} points)",
                header.n
            )));
        }
        let Some(len) = payload_len
            .checked_add((RECORD_HEAD_LEN + RECORD_TAIL_LEN) as u64)
            .and_then(|v| usize::try_from(v).ok())
        else {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {pos}: impossible payload length {payload_len}"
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
            len: payload_len,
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

/// The record of every point of a sweep, by index (`None` where not yet computed).
pub type Records<R> = Vec<Option<R>>;

/// The records a journal's bytes hold for the sweep `expected`, by index, and the
/// length of their whole part; or why they cannot be used.
pub fn read<R: DeserializeOwned>(
    bytes: &[u8],
    expected: &Header,
) -> std::result::Result<(Records<R>, usize), Refusal> {
    let s = scan(bytes)?;
    if s.header.record != expected.record || s.header.schema != expected.schema {
        return Err(Refusal::RecordType {
            record: s.header.record,
            schema: s.header.schema,
        });
    }
    if s.header != *expected {
        return Err(Refusal::DifferentSweep);
    }
    let n = usize::try_from(expected.n).map_err(|_| Refusal::DifferentSweep)?;
    let mut done: Records<R> = (0..n).map(|_| None).collect();
    for (record, f) in s.frames.iter().enumerate() {
        let slot = &mut done[f.index as usize];
        if slot.is_some() {
            return Err(Refusal::Corrupt(format!(
                "record {record} at byte {}: point {} recorded twice",
                f.start, f.index
            )));
        }
        let value = match postcard::take_from_bytes::<R>(f.payload(bytes)) {
            Ok((v, [])) => v,
            Ok((_, rest)) => {
                return Err(Refusal::Corrupt(format!(
                    "record {record} (point {}) at byte {}: {} bytes past the end of its {} record",
                    f.index,
                    f.start,
                    rest.len(),
                    expected.record
                )));
            }
            Err(e) => {
                return Err(Refusal::Corrupt(format!(
                    "record {record} (point {}) at byte {}: not a {} record ({e})",
                    f.index, f.start, expected.record
                )));
            }
        };
        *slot = Some(value);
    }
    Ok((done, s.whole_len))
}

/// The bytes of the record of point `index` whose serialized payload is `payload`.
pub fn record_bytes(index: u64, payload: &[u8], out: &mut Vec<u8>) {
    out.clear();
    out.extend_from_slice(&RECORD_MAGIC);
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&index.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let head = fnv1a(&out[0..24]);
    out.extend_from_slice(&head.to_le_bytes());
    out.extend_from_slice(payload);
    let sum = fnv1a(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// The serialized payload of a record.
pub fn payload_bytes<R: Serialize>(record: &R) -> Result<Vec<u8>> {
    postcard::to_allocvec(record).map_err(|e| anyhow::anyhow!("cannot serialize a record: {e}"))
}

/// A journal open for appending, locked against other runs.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: File,
    n: u64,
    frame: Vec<u8>,
    last_sync: Instant,
    unsynced: bool,
}

/// What [`Journal::open`] found.
#[derive(Debug)]
pub struct Opened<R> {
    /// The journal, ready for new records.
    pub journal: Journal,
    /// The records already there, by index.
    pub done: Records<R>,
    /// Bytes of a torn tail dropped from the end of the file (0 if none).
    pub torn_bytes: u64,
}

fn refusal_message(path: &Path, r: &Refusal, expected: &Header) -> String {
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
        Refusal::Old => format!(
            "journal {p} was written by an older version of this program (format version {OLD_VERSION}, rows of floats; this one reads typed records, version {VERSION}): delete it, or pass --fresh to start the sweep over"
        ),
        Refusal::Version(v) => format!(
            "journal {p} is in format version {v}, this program reads version {VERSION}: delete it, or pass --fresh to start the sweep over"
        ),
        Refusal::RecordType { record, schema } => format!(
            "journal {p} holds records of type {record} (schema {schema}), this sweep writes {} (schema {}): delete it, or pass --fresh to start the sweep over",
            expected.record, expected.schema
        ),
    }
}

impl Journal {
    /// Opens the journal at `path` for the sweep `header`, creating it if need be, and
    /// returns the points already in it. With `fresh`, any previous content is discarded.
    /// A torn tail is cut off; any other damage, a journal of another sweep or a journal
    /// in use by another run is refused with one line naming the file, and the file is
    /// left as it was.
    pub fn open<R: DeserializeOwned>(
        path: &Path,
        header: &Header,
        fresh: bool,
    ) -> Result<Opened<R>> {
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
                ((0..n).map(|_| None).collect(), 0, bytes.len() as u64)
            } else {
                match read(&bytes, header) {
                    Ok((done, whole)) => (done, whole, (bytes.len() - whole) as u64),
                    Err(r) => bail!("{}", refusal_message(path, &r, header)),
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
                n: header.n,
                frame: Vec::new(),
                last_sync: Instant::now(),
                unsynced: false,
            },
            done,
            torn_bytes: if keep == 0 { 0 } else { torn_bytes },
        })
    }

    /// Appends the record of point `index`, in one write; flushes to disk if the last
    /// flush is older than [`SYNC_INTERVAL`].
    pub fn append<R: Serialize>(&mut self, index: usize, record: &R) -> Result<()> {
        anyhow::ensure!(
            (index as u64) < self.n,
            "point {index} is out of range (the sweep has {} points)",
            self.n
        );
        let payload = payload_bytes(record)?;
        record_bytes(index as u64, &payload, &mut self.frame);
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
