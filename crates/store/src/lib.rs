//! store (in construction).
