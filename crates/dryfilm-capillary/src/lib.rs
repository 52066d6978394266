//! dryfilm-capillary
