//! Shared plumbing of the study binaries.
