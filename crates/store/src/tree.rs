//! In-memory image of a file under construction, handed to an engine at commit.

use std::collections::BTreeMap;

use crate::error::{Result, StoreError};
use crate::value::{Array, AttrValue};

/// Split an object path (`/a/b`, `a/b`; `/` or empty for the root) into components.
pub(crate) fn split_path(path: &str) -> Result<Vec<&str>> {
    let trimmed = path.strip_prefix('/').unwrap_or(path);
    if trimmed.is_empty() {
        return Ok(Vec::new());
    }
    let trimmed = trimmed.strip_suffix('/').unwrap_or(trimmed);
    let parts: Vec<&str> = trimmed.split('/').collect();
    for p in &parts {
        check_name(p, path)?;
    }
    Ok(parts)
}

/// Canonical form `/a/b` of a path given as components.
pub(crate) fn join_path(parts: &[&str]) -> String {
    if parts.is_empty() {
        "/".to_owned()
    } else {
        let mut s = String::new();
        for p in parts {
            s.push('/');
            s.push_str(p);
        }
        s
    }
}

/// Validate a single object or attribute name.
pub(crate) fn check_name(name: &str, context: &str) -> Result<()> {
    let reason = if name.is_empty() {
        "empty name component"
    } else if name == "." || name == ".." {
        "`.` and `..` are not allowed"
    } else if name.contains('/') {
        "`/` is not allowed in a name"
    } else if name.contains('\0') {
        "NUL is not allowed in a name"
    } else {
        return Ok(());
    };
    Err(StoreError::InvalidPath {
        path: context.to_owned(),
        reason,
    })
}

/// Data of a dataset, with its shape.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Data {
    F64(Array<f64>),
    I64(Array<i64>),
}

impl Data {
    /// Shape, slowest-varying dimension first.
    pub fn shape(&self) -> &[usize] {
        match self {
            Data::F64(a) => &a.shape,
            Data::I64(a) => &a.shape,
        }
    }
}

/// A dataset under construction.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DatasetNode {
    pub data: Data,
    pub attrs: BTreeMap<String, AttrValue>,
}

/// A group under construction.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct GroupNode {
    pub attrs: BTreeMap<String, AttrValue>,
    pub groups: BTreeMap<String, GroupNode>,
    pub datasets: BTreeMap<String, DatasetNode>,
}

impl GroupNode {
    /// The group at `parts`, created with its parents if missing.
    pub fn group_mut(&mut self, parts: &[&str]) -> Result<&mut GroupNode> {
        let mut node = self;
        for (i, p) in parts.iter().enumerate() {
            if node.datasets.contains_key(*p) {
                return Err(StoreError::WrongKind {
                    path: join_path(&parts[..=i]),
                    found: "dataset",
                    expected: "group",
                });
            }
            node = node.groups.entry((*p).to_owned()).or_default();
        }
        Ok(node)
    }

    /// Insert a dataset at `parts` (parents created as needed).
    pub fn insert_dataset(&mut self, parts: &[&str], ds: DatasetNode) -> Result<()> {
        let (name, parents) = parts.split_last().ok_or_else(|| StoreError::InvalidPath {
            path: "/".to_owned(),
            reason: "the root group cannot be a dataset",
        })?;
        let parent = self.group_mut(parents)?;
        if parent.datasets.contains_key(*name) || parent.groups.contains_key(*name) {
            return Err(StoreError::AlreadyExists {
                path: join_path(parts),
            });
        }
        parent.datasets.insert((*name).to_owned(), ds);
        Ok(())
    }

    /// Attribute map of the existing group or dataset at `parts`.
    pub fn attrs_mut(&mut self, parts: &[&str]) -> Result<&mut BTreeMap<String, AttrValue>> {
        let Some((last, parents)) = parts.split_last() else {
            return Ok(&mut self.attrs);
        };
        let mut node = self;
        for p in parents {
            node = node
                .groups
                .get_mut(*p)
                .ok_or_else(|| StoreError::NotFound {
                    path: join_path(parts),
                })?;
        }
        if let Some(ds) = node.datasets.get_mut(*last) {
            return Ok(&mut ds.attrs);
        }
        match node.groups.get_mut(*last) {
            Some(g) => Ok(&mut g.attrs),
            None => Err(StoreError::NotFound {
                path: join_path(parts),
            }),
        }
    }
}
