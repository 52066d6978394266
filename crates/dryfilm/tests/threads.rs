//! The same scene and seed give the same bits on any number of threads,
//! with every force of the paper acting: the sphere pass, the pair loop,
//! the radial kernel and the lateral capillary force (which runs beside the
//! pair and radial loops and adds into buffers of its own) all split their
//! work differently on 1, 2 and 3 threads, and the sums must not notice.
//! The independent expectation is the 1-thread run, whose loops are plain
//! serial loops.
#![cfg(feature = "io")]

mod common;

use common::{bits, lateral, scene};
use dryfilm::scenes;

#[test]
fn one_two_and_three_threads_give_the_same_bits_with_every_force_acting() {
    let n = 2500;
    let mut runs = Vec::new();
    for threads in [1, 2, 3] {
        let mut sim = scenes::build(&scene(threads)).unwrap();
        sim.run_steps(n).unwrap();
        // every part the threads could reorder has work to do
        let lat = lateral(&sim);
        assert!(lat.stats().protruding >= 2, "{threads} threads: the lateral force must act: {:?}", lat.stats());
        assert!(lat.stats().screened_pairs > 0, "{threads} threads: with visible pairs");
        assert!(lat.rebuilds() > 1 && lat.rebuilds() < lat.evaluations() / 2, "fresh searches and reused lists");
        assert!(sim.stats().contacts > 0, "{threads} threads: the scene must have contacts");
        assert!(sim.radial_pairs() > 0);
        runs.push((threads, bits(&sim)));
    }
    for (threads, b) in &runs[1..] {
        assert!(*b == runs[0].1, "{threads} threads left the 1-thread run's path");
    }
}
