//! dryfilm
