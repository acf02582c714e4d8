//! Appending (to be written).
