//! Shards: one sweep split over several processes (the tasks of a cluster's job array),
//! each writing a shard file, and the shard files merged back into the sweep's records.
//!
//! # Which points a shard holds
//!
//! Shard `K/N` of a sweep of `total` points holds the indices `i < total` with
//! `i % N == K - 1`: the grid is dealt out like cards, so each shard gets cheap and
//! costly runs alike (neighbouring points of a grid cost about the same, and costly
//! regions are contiguous), and the shards' sizes differ by at most one. `K` counts
//! from 1 to `N`, as the task ids of a job array usually do (Slurm's `--array=1-N`
//! sets `SLURM_ARRAY_TASK_ID` from 1), so `--shard $SLURM_ARRAY_TASK_ID/N` needs no
//! arithmetic. `N` may exceed `total`: shards past the grid hold no point and still
//! write their (empty) shard file, so that a merge finds every shard of `1..=N`.
//!
//! A shard runs the sweep over its indices with [`run_shard`](crate::run_shard),
//! journaled in the sweep's own journal (same header, same records), so a killed shard
//! resumes from its journal like a whole sweep does.
//!
//! # The shard file
//!
//! ```text
//!     head (32 bytes):  magic "ROTORSHD" | version u32 | 0 u32 | info length u64
//!                       | FNV-1a 64 of these 24 bytes
//!     info:             the ShardInfo, serialized with postcard | FNV-1a 64 of it
//!     journal:          a complete journal of the sweep (see [`journal`]): its header
//!                       (fingerprint, number of points, record type and schema) and
//!                       one record per point of the shard, in index order
//! ```
//!
//! The [`ShardInfo`] carries what a merge checks (the sweep's fingerprint, record type
//! and schema, number of points, `K`, `N`, the code version) and what it needs to
//! write the final file (the study's name and arguments). The records carry their
//! indices, which a reader checks are exactly those of shard `K/N`. Every part is
//! checksummed, and the file is written under a temporary name and renamed once
//! complete ([`write()`]), so a shard file is whole or absent, never half-written.
//!
//! # Merging
//!
//! [`merge_journal`] reads a set of shard files and assembles the complete journal of
//! their sweep: its header and every point's record in index order, byte for byte as
//! the shards computed them. A study resumed from that journal computes nothing and
//! writes, through its own code, the file a single process would have written
//! ([`merge`] decodes the records instead, for a caller that writes them itself). The
//! merge refuses, in one line naming the offending files or indices: a file given
//! twice, a damaged file, shards of different sweeps (another study, arguments,
//! fingerprint, record type, number of points, `N` or code version), two files of the
//! same shard, and a set that misses points.

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::Record;
use crate::journal::{self, Header, fnv1a};

/// One shard `K/N` of a sweep: `k` counts from 1 to `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// This shard's number, from 1 to `n`.
    pub k: usize,
    /// The number of shards.
    pub n: usize,
}

impl Shard {
    /// Shard `k/n`, or why it is not one (`k` from 1 to `n`).
    pub fn new(k: usize, n: usize) -> Result<Shard> {
        if n == 0 {
            bail!("shard {k}/{n}: N must be at least 1");
        }
        if k == 0 || k > n {
            bail!(
                "shard {k}/{n}: K must be from 1 to N = {n} (shards are numbered 1..N, as job array task ids are)"
            );
        }
        Ok(Shard { k, n })
    }

    /// The whole sweep as one shard, `1/1`.
    pub const WHOLE: Shard = Shard { k: 1, n: 1 };

    /// Whether point `i` belongs to this shard: `i % n == k - 1`.
    pub fn holds(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// The indices of this shard's points in a sweep of `total` points, increasing.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.k - 1..total).step_by(self.n).collect()
    }

    /// The number of this shard's points in a sweep of `total` points.
    pub fn len(&self, total: usize) -> usize {
        total.saturating_sub(self.k - 1).div_ceil(self.n)
    }

    /// Whether this shard holds no point of a sweep of `total` points.
    pub fn is_empty(&self, total: usize) -> bool {
        self.len(total) == 0
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl FromStr for Shard {
    type Err = anyhow::Error;

    /// `K/N` with `1 <= K <= N`; the error names the value and what is wrong with it.
    fn from_str(s: &str) -> Result<Shard> {
        let Some((k, n)) = s.split_once('/') else {
            bail!("shard {s:?} is not K/N (e.g. 2/8)");
        };
        let number = |x: &str, which: &str| -> Result<usize> {
            x.trim().parse().map_err(|_| {
                anyhow::anyhow!("shard {s:?}: {which} {x:?} is not a whole number >= 0")
            })
        };
        let (k, n) = (number(k, "K")?, number(n, "N")?);
        Shard::new(k, n).map_err(|e| anyhow::anyhow!("shard {s:?}: {}", after_colon(&e)))
    }
}

/// The reason of a [`Shard::new`] error, without its `shard k/n: ` prefix.
fn after_colon(e: &anyhow::Error) -> String {
    let text = e.to_string();
    text.split_once(": ")
        .map_or(text.clone(), |(_, r)| r.to_string())
}

/// What a shard file says about itself and its sweep.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardInfo {
    /// The study that wrote it (the program that writes the final file).
    pub study: String,
    /// The study's arguments, without `--shard` and `--out`: what the final file is
    /// written with.
    pub args: Vec<String>,
    /// Hash of everything that determines the results (the journal's fingerprint).
    pub fingerprint: u64,
    /// The record type's name ([`Record::NAME`]).
    pub record: String,
    /// The record type's schema version ([`Record::SCHEMA`]).
    pub schema: u32,
    /// Number of points of the whole sweep.
    pub total: u64,
    /// Which shard this is.
    pub shard: Shard,
    /// The version of the program that computed it (its commit, as the output files'
    /// provenance records it).
    pub code_version: String,
}

impl ShardInfo {
    /// The journal header of the sweep the shard belongs to.
    fn header(&self) -> Header {
        Header {
            fingerprint: self.fingerprint,
            n: self.total,
            record: self.record.clone(),
            schema: self.schema,
        }
    }

    /// What differs between this shard's sweep and `other`'s, named (empty when they
    /// are shards of the same sweep).
    pub fn differences(&self, other: &ShardInfo) -> Vec<String> {
        let mut out = Vec::new();
        let mut differ = |same: bool, what: String| {
            if !same {
                out.push(what);
            }
        };
        differ(
            self.study == other.study,
            format!("study {} / {}", self.study, other.study),
        );
        differ(
            self.args == other.args,
            format!(
                "arguments `{}` / `{}`",
                self.args.join(" "),
                other.args.join(" ")
            ),
        );
        differ(
            self.fingerprint == other.fingerprint,
            format!(
                "fingerprint (parameters, grid or settings) {:016x} / {:016x}",
                self.fingerprint, other.fingerprint
            ),
        );
        differ(
            self.record == other.record && self.schema == other.schema,
            format!(
                "records {} (schema {}) / {} (schema {})",
                self.record, self.schema, other.record, other.schema
            ),
        );
        differ(
            self.total == other.total,
            format!("points {} / {}", self.total, other.total),
        );
        differ(
            self.shard.n == other.shard.n,
            format!("N {} / {}", self.shard.n, other.shard.n),
        );
        differ(
            self.code_version == other.code_version,
            format!(
                "code version {} / {}",
                self.code_version, other.code_version
            ),
        );
        out
    }
}

/// First bytes of every shard file.
pub const MAGIC: [u8; 8] = *b"ROTORSHD";
/// The format version of shard files this program writes and reads.
pub const VERSION: u32 = 1;
/// Bytes of a shard file's head.
pub const HEAD_LEN: usize = 32;

/// The bytes of the shard file of `info` holding `records` (point index, record), which
/// must be exactly the shard's points in index order.
pub fn to_bytes<R: Record>(info: &ShardInfo, records: &[(usize, R)]) -> Result<Vec<u8>> {
    anyhow::ensure!(
        info.record == R::NAME && info.schema == R::SCHEMA,
        "shard of {} (schema {}) records written with {} (schema {})",
        info.record,
        info.schema,
        R::NAME,
        R::SCHEMA
    );
    let total = usize::try_from(info.total)?;
    let indices: Vec<usize> = records.iter().map(|(i, _)| *i).collect();
    anyhow::ensure!(
        indices == info.shard.indices(total),
        "shard {}: the records are not the shard's points of {total}",
        info.shard
    );
    let meta = postcard::to_allocvec(info)
        .map_err(|e| anyhow::anyhow!("cannot serialize a shard's description: {e}"))?;
    let mut b = Vec::new();
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&(meta.len() as u64).to_le_bytes());
    let head = fnv1a(&b);
    b.extend_from_slice(&head.to_le_bytes());
    b.extend_from_slice(&meta);
    b.extend_from_slice(&fnv1a(&meta).to_le_bytes());
    b.extend_from_slice(&info.header().to_bytes());
    let mut frame = Vec::new();
    for (i, r) in records {
        journal::record_bytes(*i as u64, &journal::payload_bytes(r)?, &mut frame);
        b.extend_from_slice(&frame);
    }
    Ok(b)
}

/// Writes the shard file of `info` holding `records` ([`to_bytes`]) to `path`, through
/// a temporary file beside it (`<name>.tmp`) renamed into place once complete and
/// flushed: `path` holds a whole shard file or nothing (or what it held before).
pub fn write<R: Record>(path: &Path, info: &ShardInfo, records: &[(usize, R)]) -> Result<()> {
    let bytes = to_bytes(info, records)?;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(&bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        bail!("cannot write shard file {}: {e}", path.display());
    }
    Ok(())
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    u64::from_le_bytes(a)
}

/// The info of a shard file's bytes and where its journal starts, or why they are not
/// a shard file.
fn parse_info(bytes: &[u8]) -> std::result::Result<(ShardInfo, usize), String> {
    if bytes.len() < HEAD_LEN || bytes[0..8] != MAGIC {
        return Err("not a shard file (no shard signature)".into());
    }
    if u64_at(bytes, 24) != fnv1a(&bytes[0..24]) {
        return Err("corrupt (head checksum mismatch)".into());
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != VERSION {
        return Err(format!(
            "a shard file of format version {version}, this program reads version {VERSION}"
        ));
    }
    let len = usize::try_from(u64_at(bytes, 16)).unwrap_or(usize::MAX);
    let end = HEAD_LEN.saturating_add(len);
    if end.saturating_add(8) > bytes.len() {
        return Err("cut short (its description is incomplete)".into());
    }
    let meta = &bytes[HEAD_LEN..end];
    if u64_at(bytes, end) != fnv1a(meta) {
        return Err("corrupt (description checksum mismatch)".into());
    }
    let info: ShardInfo =
        postcard::from_bytes(meta).map_err(|e| format!("corrupt (description: {e})"))?;
    if let Err(e) = Shard::new(info.shard.k, info.shard.n) {
        return Err(format!("corrupt ({e})"));
    }
    Ok((info, end + 8))
}

fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).with_context(|| format!("cannot read shard file {}", path.display()))
}

/// The description of the shard file at `path` (without reading its records), or why
/// it is not one, naming the file.
pub fn read_info(path: &Path) -> Result<ShardInfo> {
    let bytes = read_bytes(path)?;
    parse_info(&bytes).map_or_else(
        |why| bail!("shard file {}: {why}", path.display()),
        |(info, _)| Ok(info),
    )
}

/// A shard file read and checked: its description, its journal's bytes and whole
/// records.
struct Loaded {
    info: ShardInfo,
    journal: Vec<u8>,
    frames: Vec<journal::Frame>,
}

/// Reads the shard file at `path` and checks it: its description and journal intact
/// (every checksum), the journal of the sweep the description names, nothing past its
/// last whole record, and its records exactly the shard's points in index order. The
/// records' payloads are not decoded. Every refusal names the file.
fn load(path: &Path) -> Result<Loaded> {
    let p = path.display();
    let mut bytes = read_bytes(path)?;
    let (info, start) = parse_info(&bytes).or_else(|why| bail!("shard file {p}: {why}"))?;
    let journal = bytes.split_off(start);
    let scan = match journal::scan(&journal) {
        Ok(scan) => scan,
        Err(journal::Refusal::Corrupt(why)) => {
            bail!("shard file {p}: its records are corrupt ({why})")
        }
        Err(_) => bail!("shard file {p}: its records are not a journal of this program"),
    };
    if scan.header != info.header() {
        bail!("shard file {p}: its records belong to another sweep than its description names");
    }
    if scan.whole_len != journal.len() {
        bail!(
            "shard file {p} is cut short ({} bytes past its last whole record)",
            journal.len() - scan.whole_len
        );
    }
    let total = usize::try_from(info.total)?;
    let held: Vec<usize> = scan.frames.iter().map(|f| f.index as usize).collect();
    if held != info.shard.indices(total) {
        let foreign: Vec<usize> = held
            .iter()
            .copied()
            .filter(|&i| !info.shard.holds(i))
            .collect();
        bail!(
            "shard file {p} of shard {} does not hold exactly its points in order ({} records for its {} points, {} of other shards{})",
            info.shard,
            held.len(),
            info.shard.len(total),
            foreign.len(),
            list_some(&foreign)
        );
    }
    Ok(Loaded {
        info,
        journal,
        frames: scan.frames,
    })
}

/// `: i, j, k, ...` for the first few of `indices` (nothing when empty).
fn list_some(indices: &[usize]) -> String {
    const SHOWN: usize = 8;
    if indices.is_empty() {
        return String::new();
    }
    let mut s: Vec<String> = indices.iter().take(SHOWN).map(usize::to_string).collect();
    if indices.len() > SHOWN {
        s.push(format!("... ({} in all)", indices.len()));
    }
    format!(": {}", s.join(", "))
}

/// Shard files merged into the journal of their whole sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Merged {
    /// The shards' common description (the first file's).
    pub info: ShardInfo,
    /// The shard files, as given, in the order of their shards (`1/N` first).
    pub files: Vec<PathBuf>,
    /// A complete journal of the sweep: its header and the record of every point, in
    /// index order, each as its shard file holds it. Resuming the sweep from it
    /// computes nothing.
    pub journal: Vec<u8>,
}

/// The shard files at `paths` merged into the journal of their whole sweep. Refused, in
/// one line naming the files or the indices, with nothing returned: no file, a file
/// given twice (the same path or the same file under two names), a damaged or
/// unreadable file (every checksum is checked, and that its records are exactly the
/// shard's points), shards of different sweeps ([`ShardInfo::differences`]), two files
/// of the same shard, points held by no file.
pub fn merge_journal(paths: &[PathBuf]) -> Result<Merged> {
    let Some(first_path) = paths.first() else {
        bail!("no shard files to merge");
    };
    let mut seen: Vec<(PathBuf, &PathBuf)> = Vec::new();
    for p in paths {
        let canonical = std::fs::canonicalize(p)
            .with_context(|| format!("cannot read shard file {}", p.display()))?;
        if let Some((_, earlier)) = seen.iter().find(|(c, _)| *c == canonical) {
            bail!(
                "shard file {} is given twice (as {} and {})",
                p.display(),
                earlier.display(),
                p.display()
            );
        }
        seen.push((canonical, p));
    }
    let loaded = paths.iter().map(|p| load(p)).collect::<Result<Vec<_>>>()?;
    let first = &loaded[0].info;
    for (p, l) in paths.iter().zip(&loaded).skip(1) {
        let d = first.differences(&l.info);
        if !d.is_empty() {
            bail!(
                "{} and {} are shards of different sweeps: {}",
                first_path.display(),
                p.display(),
                d.join("; ")
            );
        }
    }
    for (a, la) in loaded.iter().enumerate() {
        if let Some(b) = (a + 1..loaded.len()).find(|&b| loaded[b].info.shard == la.info.shard) {
            bail!(
                "{} and {} are both shard {}",
                paths[a].display(),
                paths[b].display(),
                la.info.shard
            );
        }
    }
    // Each point's (file, record): the shards are disjoint, as checked above.
    let total = usize::try_from(first.total)?;
    let mut by_index: Vec<Option<(usize, usize)>> = vec![None; total];
    for (f, l) in loaded.iter().enumerate() {
        for (r, frame) in l.frames.iter().enumerate() {
            by_index[frame.index as usize] = Some((f, r));
        }
    }
    let missing: Vec<usize> = (0..total).filter(|&i| by_index[i].is_none()).collect();
    if !missing.is_empty() {
        let n = first.shard.n;
        let absent: Vec<String> = (1..=n)
            .filter(|&k| !loaded.iter().any(|l| l.info.shard.k == k))
            .map(|k| format!("{k}/{n}"))
            .collect();
        let absent = match absent.len() {
            0 => String::new(),
            1 => format!(" (shard {} not given)", absent[0]),
            _ => format!(" (shards {} not given)", absent.join(", ")),
        };
        bail!(
            "the shards given miss {} of the {total} points{}{absent}",
            missing.len(),
            list_some(&missing),
        );
    }
    let mut journal = first.header().to_bytes().to_vec();
    for (f, r) in by_index.into_iter().flatten() {
        let frame = &loaded[f].frames[r];
        journal.extend_from_slice(&loaded[f].journal[frame.start..frame.end]);
    }
    let mut files: Vec<(usize, PathBuf)> = (loaded.iter().map(|l| l.info.shard.k))
        .zip(paths.iter().cloned())
        .collect();
    files.sort_by_key(|f| f.0);
    Ok(Merged {
        info: first.clone(),
        files: files.into_iter().map(|f| f.1).collect(),
        journal,
    })
}

/// The shard files at `paths` merged ([`merge_journal`]): their common description and
/// every record of the sweep in index order, decoded as `R`. Refused as
/// [`merge_journal`] refuses, and when a record does not decode as `R`.
pub fn merge<R: Record>(paths: &[PathBuf]) -> Result<(ShardInfo, Vec<R>)> {
    let m = merge_journal(paths)?;
    let header = m.info.header();
    if header.record != R::NAME || header.schema != R::SCHEMA {
        bail!(
            "the shards hold records of type {} (schema {}), not {} (schema {})",
            header.record,
            header.schema,
            R::NAME,
            R::SCHEMA
        );
    }
    let (records, _) = journal::read::<R>(&m.journal, &header)
        .map_err(|r| anyhow::anyhow!("the shards' records do not decode ({r:?})"))?;
    let records = records.into_iter().flatten().collect();
    Ok((m.info, records))
}
