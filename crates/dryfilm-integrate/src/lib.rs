//! dryfilm-integrate
