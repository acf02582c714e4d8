//! The registry of study datasets, parsed from the table of `datasets.md`, and the
//! check of a file against it.
//!
//! A row documents one or more datasets of one or more studies:
//!
//! ```text
//! | `fig3`: `/sweep/{settle_time,steady_duration}` | f64 | `[n]` | `1/omega` | meaning |
//! ```
//!
//! The path cell names the studies (before the colon) and the dataset paths (each in
//! backticks, starting with `/`). A path may hold alternatives `{a,b}`, each a dataset
//! of its own, and placeholders `<i>`, `<parameter>`, `{...}` that stand for any one
//! path component (or part of one). The type cell is `f64` or `i64`, or one type per
//! path (`f64, i64`). The unit cell is checked where it is a plain list of units in
//! backticks: one for every dataset of the row, or one per alternative; where it says
//! more (`as above`, `then as the state`, `(or ...)`) the unit is not checked. Rows of
//! attributes (the type or the path cell says `attr`) document no dataset.

use std::sync::OnceLock;

use crate::reader::FileReader;
use crate::schema::UNIT_ATTR;
use crate::value::{AttrValue, DType};

/// The table, as the documentation shows it.
const DATASETS_MD: &str = include_str!("datasets.md");

/// Element type of a documented dataset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementType {
    /// IEEE f64.
    F64,
    /// Signed 64-bit integer.
    I64,
}

/// One documented dataset path pattern: a study's dataset, its type and (where the
/// table states it plainly) its unit.
#[derive(Clone, Debug, PartialEq)]
pub struct DatasetPattern {
    /// The pattern with one alternative chosen; `<...>` and `{...}` stand for any
    /// characters but `/`.
    pub pattern: String,
    /// The documented element type.
    pub dtype: ElementType,
    /// The documented unit, `None` where the table does not state one plainly.
    pub unit: Option<String>,
}

/// One row of the registry.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Line of the row in `datasets.md` (1-based).
    pub line: usize,
    /// The studies the row documents (`fig3`, `orbit`, ...).
    pub studies: Vec<String>,
    /// The datasets of the row; empty for a row of attributes.
    pub datasets: Vec<DatasetPattern>,
}

impl Row {
    /// The row as written, for messages: its line and first path.
    fn label(&self) -> String {
        let first = self.datasets.first().map_or("", |d| d.pattern.as_str());
        format!("datasets.md:{} ({first})", self.line)
    }
}

/// The registry of study datasets (parsed once from `datasets.md`).
///
/// # Panics
///
/// If the table in `datasets.md` breaks the row grammar of this module: the table is
/// part of the source, and the crate's tests parse it.
pub fn registry() -> &'static [Row] {
    static ROWS: OnceLock<Vec<Row>> = OnceLock::new();
    ROWS.get_or_init(|| match parse(DATASETS_MD) {
        Ok(rows) => rows,
        Err(e) => panic!("store::schema datasets.md: {e}"),
    })
}

/// What a file holds against what the registry documents for its study.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SchemaReport {
    /// Datasets in the file that no row of the study documents.
    pub undocumented: Vec<String>,
    /// Datasets whose type or unit is not the documented one (one line each).
    pub mismatched: Vec<String>,
    /// Documented datasets of the study that the file does not hold (a row's
    /// alternative that no dataset of the file matches), as `pattern (datasets.md:line)`.
    pub missing: Vec<String>,
}

impl SchemaReport {
    /// True when every dataset is documented with its type and unit (a file may still
    /// lack optional datasets: see [`SchemaReport::missing`]).
    pub fn is_consistent(&self) -> bool {
        self.undocumented.is_empty() && self.mismatched.is_empty()
    }
}

/// Checks every dataset of `file` against the rows of `study`.
///
/// # Errors
///
/// If the file cannot be listed or a dataset's type or attributes cannot be read.
pub fn check_file(study: &str, file: &FileReader) -> crate::Result<SchemaReport> {
    let rows: Vec<&Row> = registry()
        .iter()
        .filter(|r| r.studies.iter().any(|s| s == study))
        .collect();
    let patterns: Vec<(&Row, &DatasetPattern)> = rows
        .iter()
        .flat_map(|r| r.datasets.iter().map(move |d| (*r, d)))
        .collect();
    let mut report = SchemaReport::default();
    let mut used = vec![false; patterns.len()];
    for path in file.datasets()? {
        let matching: Vec<usize> = (0..patterns.len())
            .filter(|&k| matches(&patterns[k].1.pattern, &path))
            .collect();
        for &k in &matching {
            used[k] = true;
        }
        // The most specific row decides the type and unit: `/basins/labels` before
        // `/basins/<x>`.
        let best = matching
            .into_iter()
            .max_by_key(|&k| std::cmp::Reverse(placeholder_len(&patterns[k].1.pattern)));
        let Some(k) = best else {
            report.undocumented.push(path);
            continue;
        };
        let (row, doc) = patterns[k];
        let dtype = file.info(&path)?.dtype;
        let expected = match doc.dtype {
            ElementType::F64 => DType::Float,
            ElementType::I64 => DType::Integer,
        };
        if dtype != expected {
            report.mismatched.push(format!(
                "{path}: type {dtype:?}, documented {:?} ({})",
                doc.dtype,
                row.label()
            ));
        }
        if let Some(unit) = &doc.unit {
            let found = file
                .attrs(&path)?
                .into_iter()
                .find(|(n, _)| n == UNIT_ATTR)
                .map(|(_, v)| v);
            let ok = match &found {
                Some(AttrValue::Str(u)) => u == unit,
                None => unit == "1",
                Some(_) => false,
            };
            if !ok {
                report.mismatched.push(format!(
                    "{path}: unit {}, documented `{unit}` ({})",
                    found.map_or("absent".to_string(), |v| format!("{v:?}")),
                    row.label()
                ));
            }
        }
    }
    for ((row, doc), used) in patterns.iter().zip(used) {
        if !used {
            report
                .missing
                .push(format!("{} ({})", doc.pattern, row.label()));
        }
    }
    Ok(report)
}

/// True if `path` matches `pattern`, where `<...>` and `{...}` stand for one or more
/// characters other than `/`.
pub fn matches(pattern: &str, path: &str) -> bool {
    let (p, s) = (pattern.as_bytes(), path.as_bytes());
    match p.first() {
        None => s.is_empty(),
        Some(&open @ (b'<' | b'{')) => {
            let close = if open == b'<' { b'>' } else { b'}' };
            let Some(end) = p.iter().position(|&c| c == close) else {
                return false;
            };
            let rest = &pattern[end + 1..];
            // One or more characters of one component, then the rest.
            (1..=s.len())
                .take_while(|&n| s[n - 1] != b'/')
                .any(|n| matches(rest, &path[n..]))
        }
        Some(&c) => s.first() == Some(&c) && matches(&pattern[1..], &path[1..]),
    }
}

/// The characters of a pattern's placeholders (`<...>`, `{...}`).
fn placeholder_len(pattern: &str) -> usize {
    let mut len = 0;
    let mut inside = false;
    for c in pattern.chars() {
        match c {
            '<' | '{' => inside = true,
            '>' | '}' => inside = false,
            _ if inside => len += 1,
            _ => {}
        }
    }
    len
}

/// Parses the registry table.
fn parse(md: &str) -> Result<Vec<Row>, String> {
    let mut rows = Vec::new();
    for (i, line) in md.lines().enumerate() {
        let line_no = i + 1;
        let t = line.trim();
        if !t.starts_with("| `") {
            continue;
        }
        let cells = split_cells(t);
        let [path_cell, type_cell, _shape, unit_cell, _meaning] = cells.as_slice() else {
            return Err(format!("line {line_no}: {} cells, expected 5", cells.len()));
        };
        rows.push(parse_row(line_no, path_cell, type_cell, unit_cell)?);
    }
    if rows.is_empty() {
        return Err("no rows".to_string());
    }
    Ok(rows)
}

/// The cells of a table row, split at unescaped `|`.
fn split_cells(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cell.push('|');
                chars.next();
            }
            '|' => cells.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    // The text before the first `|` and after the last one is not a cell.
    cells.remove(0);
    cells
}

/// The spans in backticks of a cell, and the cell with them removed.
fn code_spans(cell: &str) -> (Vec<&str>, String) {
    let mut spans = Vec::new();
    let mut prose = String::new();
    for (k, part) in cell.split('`').enumerate() {
        if k % 2 == 1 {
            spans.push(part);
        } else {
            prose.push_str(part);
        }
    }
    (spans, prose)
}

fn parse_row(
    line: usize,
    path_cell: &str,
    type_cell: &str,
    unit_cell: &str,
) -> Result<Row, String> {
    let (head, tail) = path_cell
        .split_once("`: ")
        .map(|(h, t)| (format!("{h}`"), t))
        .ok_or_else(|| format!("line {line}: the path cell has no `study`: prefix"))?;
    let studies: Vec<String> = code_spans(&head).0.into_iter().map(String::from).collect();
    let paths = code_spans(tail).0;
    // A row of attributes: `root ...`, `/group` attr(s) `...`, or a type that says so.
    let after_first = tail.split('`').nth(2).unwrap_or("").trim_start();
    let attributes = tail.starts_with("root")
        || after_first.starts_with("attr")
        || type_cell.contains("attr")
        || type_cell == "string";
    if attributes {
        return Ok(Row {
            line,
            studies,
            datasets: Vec::new(),
        });
    }
    let paths: Vec<&str> = paths.into_iter().filter(|p| p.starts_with('/')).collect();
    let types: Vec<ElementType> = type_cell
        .split(',')
        .map(|t| match t.trim() {
            "f64" => Ok(ElementType::F64),
            "i64" => Ok(ElementType::I64),
            other => Err(format!("line {line}: type `{other}`")),
        })
        .collect::<Result<_, _>>()?;
    if paths.is_empty() || (types.len() != 1 && types.len() != paths.len()) {
        return Err(format!(
            "line {line}: {} paths and {} types",
            paths.len(),
            types.len()
        ));
    }
    let (units, unit_prose) = code_spans(unit_cell);
    let plain_units = unit_prose.chars().all(|c| c == ',' || c.is_whitespace());
    let mut datasets = Vec::new();
    for (k, path) in paths.iter().enumerate() {
        let dtype = types[if types.len() == 1 { 0 } else { k }];
        let alternatives = expand(path);
        for (j, pattern) in alternatives.iter().enumerate() {
            let unit = if !plain_units {
                None
            } else if units.len() == 1 {
                Some(units[0].to_string())
            } else if units.len() == alternatives.len() {
                Some(units[j].to_string())
            } else if units.len() == paths.len() {
                Some(units[k].to_string())
            } else {
                None
            };
            datasets.push(DatasetPattern {
                pattern: pattern.clone(),
                dtype,
                unit,
            });
        }
    }
    Ok(Row {
        line,
        studies,
        datasets,
    })
}

/// Expands the first `{a,b,...}` group that lists alternatives (a `{...}` placeholder
/// stays), recursively.
fn expand(pattern: &str) -> Vec<String> {
    let mut from = 0;
    while let Some(open) = pattern[from..].find('{').map(|k| k + from) {
        let Some(close) = pattern[open..].find('}').map(|k| k + open) else {
            break;
        };
        let inner = &pattern[open + 1..close];
        if inner.contains(',') {
            return inner
                .split(',')
                .flat_map(|alt| {
                    expand(&format!(
                        "{}{alt}{}",
                        &pattern[..open],
                        &pattern[close + 1..]
                    ))
                })
                .collect();
        }
        from = close + 1;
    }
    vec![pattern.to_string()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_match_one_component_and_alternatives_expand() {
        assert!(matches("/branches/<i>/state", "/branches/12/state"));
        assert!(!matches("/branches/<i>/state", "/branches/1/2/state"));
        assert!(!matches("/branches/<i>/state", "/branches//state"));
        assert!(matches("/bearing/curve_<j>", "/bearing/curve_3"));
        assert!(matches("/{...}/final_state", "/free/final_state"));
        assert!(!matches("/sweep/period", "/sweep/periods"));
        assert_eq!(
            expand("/x/{a,b}/{c,d}"),
            ["/x/a/c", "/x/a/d", "/x/b/c", "/x/b/d"]
        );
        assert_eq!(expand("/{...}/y"), ["/{...}/y"]);
    }

    #[test]
    fn the_registry_parses_with_aligned_units() {
        let rows = registry();
        assert!(rows.len() > 80, "{} rows", rows.len());
        let find = |p: &str| {
            rows.iter()
                .flat_map(|r| r.datasets.iter().map(move |d| (r, d)))
                .find(|(_, d)| d.pattern == p)
                .unwrap_or_else(|| panic!("{p} not in the registry"))
        };
        let (row, le) = find("/sweep/largest_exponent");
        assert_eq!(row.studies, ["fig3"]);
        assert_eq!(
            (le.dtype, le.unit.as_deref()),
            (ElementType::F64, Some("omega"))
        );
        assert_eq!(find("/sweep/zero_one_k").1.unit.as_deref(), Some("1"));
        // Per-path types; a unit stated in prose is not checked.
        assert_eq!(find("/basins/counts").1.dtype, ElementType::I64);
        assert_eq!(find("/basins/fractions").1.dtype, ElementType::F64);
        assert_eq!(find("/events/state").1.unit, None);
        // Rows of attributes document no dataset; a row that mentions group attributes
        // in its path cell still documents its datasets.
        assert!(
            rows.iter()
                .any(|r| r.datasets.is_empty() && r.studies == ["calibrate"])
        );
        assert_eq!(find("/basins/<y>").1.dtype, ElementType::F64);
        assert_eq!(find("/regimes/gap").1.unit.as_deref(), Some("eps"));
        // Two studies share a row.
        assert_eq!(find("/orbits/<i>/orbit").0.studies, ["fig4", "fig5"]);
    }
}
