//! Test kit for force-law authors (feature `testkit`): proptest strategies
//! for pair geometries and kinematics, and one-line conformance checks.
