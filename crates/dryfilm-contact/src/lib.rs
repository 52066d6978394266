//! dryfilm-contact
