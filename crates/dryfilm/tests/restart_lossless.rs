//! Checkpoint → restore is lossless: a run of N steps and the same run
//! checkpointed at step k, rebuilt from the checkpoint (through its file
//! bytes) and continued for N − k steps end in the same state, bit for
//! bit. The independent expectation is the uninterrupted run itself, which
//! never takes a checkpoint.
//!
//! The scene is the small late-phase film of `common` (the paper's
//! physics, every force acting). Checkpoint steps off and on the storage-sort
//! grid (every 1000 steps) and between neighbour-list rebuilds test that
//! the restored simulation rebuilds neither list where the uninterrupted
//! one does not.
#![cfg(feature = "io")]

mod common;

use common::{bits, lateral, scene};
use dryfilm::io::{CheckpointFile, CheckpointRefFile};
use dryfilm::scenes::{self, FilmCheckpoint};

/// Runs `n` steps uninterrupted, and the same scene checkpointed at `k`,
/// restored from the checkpoint's bytes and run to `n`.
fn check(k: u64, n: u64, threads: usize) {
    let s = scene(threads);
    let mut a = scenes::build(&s).unwrap();
    a.run_steps(n).unwrap();

    let mut b = scenes::build(&s).unwrap();
    b.run_steps(k).unwrap();
    let lat = lateral(&b);
    assert!(lat.stats().protruding >= 2, "step {k}: the lateral force must act: {:?}", lat.stats());
    assert!(lat.rebuilds() < lat.evaluations() / 2, "step {k}: most steps must reuse the visibility list");
    assert!(b.stats().contacts > 0, "step {k}: the scene must have contacts: {:?}", b.stats());
    assert!(b.radial_pairs() > 0);
    let c = b.checkpoint();
    assert!(!c.many_state.is_empty(), "the checkpoint carries the visibility list");
    assert_eq!(c.list_reference.len(), c.particles.len(), "and the positions of the last list build");
    assert!(!c.pair_histories.is_empty(), "step {k}: the checkpoint must carry pair histories");
    let bytes = c.to_bytes().unwrap();
    // the borrowed checkpoint, streamed to a file as `dryfilm run` writes
    // one, gives the owned checkpoint's bytes (serde's derived encoding of
    // the plain struct is the independent expectation)
    assert!(b.checkpoint_ref().to_bytes().unwrap() == bytes, "step {k}: the borrowed checkpoint encodes differently");
    let path = std::env::temp_dir().join(format!("dryfilm-lossless-{}-{k}-{threads}.ckpt", std::process::id()));
    b.write_checkpoint(&path).unwrap();
    let file = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(file == bytes, "step {k}: the streamed file differs from the encoding");
    let back = FilmCheckpoint::from_bytes(&file, "state.ckpt").unwrap();
    assert_eq!(back, c, "the file carries every field");
    // taking a checkpoint does not change the run
    b.run_steps(n - k).unwrap();
    assert!(bits(&a) == bits(&b), "checkpoint at {k}: the run that took it left the uninterrupted path");

    let mut r = scenes::restore(&s, &back).unwrap();
    assert_eq!(r.step_count(), k);
    // restored, before any step (histories of unlisted pairs still pending):
    // its checkpoint is the one it was restored from
    assert!(r.checkpoint_ref().to_bytes().unwrap() == bytes, "step {k}: the restored state's checkpoint differs");
    r.run_steps(n - k).unwrap();
    assert_eq!(r.step_count(), n);
    assert!(bits(&a) == bits(&r), "checkpoint at {k}: the restored run left the uninterrupted path");
    // the same decisions of the lateral force (fresh searches, list age)
    let (la, lr) = (lateral(&a), lateral(&r));
    assert_eq!(la.stats(), lr.stats());
    assert_eq!(la.screened_pairs().len(), lr.screened_pairs().len());
}

#[test]
fn restored_runs_follow_the_uninterrupted_path_bit_for_bit() {
    // off the sort grid, on it (the sort at 2000 invalidates every list)
    // and just after it
    for k in [1234, 2000, 2001] {
        check(k, 3000, 1);
    }
}

#[test]
fn restored_runs_follow_the_uninterrupted_path_on_two_threads() {
    check(1500, 2500, 2);
}

/// A checkpoint without the list reference and the many-body state (what
/// a file of format 1 reads back as) still restores: the lateral force
/// then searches afresh at the first step, where the lossless restore
/// reuses the list as the uninterrupted run does.
#[test]
fn a_checkpoint_without_the_saved_state_restores_with_a_fresh_search() {
    let s = scene(1);
    let mut a = scenes::build(&s).unwrap();
    a.run_steps(1234).unwrap();
    let mut old = a.checkpoint();
    old.list_reference.clear();
    old.many_state = dryfilm::core::ForceState::empty();
    let searches = lateral(&a).rebuilds();
    a.step().unwrap();
    assert!(!lateral(&a).stats().rebuilt, "the uninterrupted run reuses its list at step 1235");
    let mut r = scenes::restore(&s, &old).unwrap();
    r.step().unwrap();
    assert!(lateral(&r).stats().rebuilt, "the restored run searches afresh");
    // its counters start from the rebuilt simulation's, not the saved ones
    assert!(lateral(&r).rebuilds() < searches);
    r.run_steps(200).unwrap();
    assert_eq!(r.step_count(), 1435);
}
