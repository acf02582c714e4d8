//! Basins of attraction (not implemented yet).
