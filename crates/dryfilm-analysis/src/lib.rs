//! dryfilm-analysis
