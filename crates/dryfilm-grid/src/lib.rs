//! dryfilm-grid
