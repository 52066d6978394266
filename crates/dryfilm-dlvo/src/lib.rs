//! dryfilm-dlvo
