//! dryfilm-io
