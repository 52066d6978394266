//! Bit-identical results for serial runs, rayon pools of 1 and 2 threads
//! and permuted storage, for every scheme with noise, rotation and
//! state-dependent forces (3000 particles: > PAR_MIN_LEN, so the pools
//! really split the loop).

use dryfilm_core::{Material, ParticleId, Particles, Vec3};
use dryfilm_integrate::noise::{gaussian3, STREAM_USER};
use dryfilm_integrate::{AnyIntegrator, Integrator, Langevin, Scheme, StepContext, PAR_MIN_LEN};

const N: usize = 3000;
const STEPS: u64 = 40;

fn make() -> Particles {
    let mut p = Particles::with_capacity(N);
    for i in 0..N as u32 {
        let g = gaussian3(99, i, 0, STREAM_USER);
        let r = 25e-9 * (1.0 + 0.1 * (i % 3) as f64); // polydisperse
        p.push_sphere(1e-7 * g, r, &Material::silica(), 0).unwrap();
        p.vel_mut()[i as usize] = 0.2 * gaussian3(99, i, 1, STREAM_USER);
        p.omega_mut()[i as usize] = 1e7 * gaussian3(99, i, 2, STREAM_USER);
    }
    p
}

/// Systematic force and torque of one particle: a spring to an anchor that
/// depends on its id, a velocity-dependent damper and an id-dependent push.
fn force_of(id: ParticleId, x: Vec3, v: Vec3, w: Vec3) -> (Vec3, Vec3) {
    let anchor = 1e-7 * gaussian3(7, id, 0, STREAM_USER);
    let push = 1e-11 * gaussian3(7, id, 1, STREAM_USER);
    (-5.0 * (x - anchor) - 1e-10 * v + push, -1e-25 * w + 1e-18 * gaussian3(7, id, 2, STREAM_USER))
}

fn forces(p: &Particles, f: &mut [Vec3], t: &mut [Vec3]) {
    for i in 0..p.len() {
        let (a, b) = force_of(p.ids()[i], p.pos()[i], p.vel()[i], p.omega()[i]);
        f[i] = a;
        t[i] = b;
    }
}

fn run(scheme: Scheme, mut p: Particles, parallel: bool) -> Particles {
    let mut integ = AnyIntegrator::try_new(scheme, Langevin::recommended()).unwrap();
    let mut f = vec![Vec3::ZERO; p.len()];
    let mut t = vec![Vec3::ZERO; p.len()];
    forces(&p, &mut f, &mut t);
    for n in 0..STEPS {
        let ctx = StepContext::new(5e-12, n, 2024, parallel).unwrap();
        integ.advance(p.kinematics_mut(), &f, &t, &ctx);
        forces(&p, &mut f, &mut t);
        integ.finish(p.kinematics_mut(), &f, &t, &ctx);
    }
    p
}

fn bits(p: &Particles, i: usize) -> [u64; 9] {
    let (x, v, w) = (p.pos()[i], p.vel()[i], p.omega()[i]);
    [x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z].map(f64::to_bits)
}

#[test]
fn same_bits_for_any_thread_count() {
    const { assert!(N > 2 * PAR_MIN_LEN) };
    for scheme in Scheme::ALL {
        let serial = run(scheme, make(), false);
        assert!(serial.pos().iter().all(|x| x.is_finite()));
        assert_ne!(serial.pos(), make().pos(), "{scheme}: nothing moved");
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let par = pool.install(|| run(scheme, make(), true));
            for i in 0..N {
                assert_eq!(bits(&serial, i), bits(&par, i), "{scheme}, {threads} threads, particle {i}");
            }
        }
    }
}

#[test]
fn same_bits_for_permuted_storage() {
    // a fixed permutation: reverse, then interleave halves
    let order: Vec<usize> = (0..N).rev().collect();
    let order: Vec<usize> = (0..N).map(|k| if k % 2 == 0 { order[k / 2] } else { order[N / 2 + k / 2] }).collect();
    for scheme in Scheme::ALL {
        let a = run(scheme, make(), true);
        let mut p = make();
        p.permute(&order).unwrap();
        let b = run(scheme, p, true);
        let mut moved = 0;
        for i in 0..N {
            let j = b.index_of(a.ids()[i]).unwrap();
            moved += usize::from(i != j);
            assert_eq!(bits(&a, i), bits(&b, j), "{scheme}: particle id {}", a.ids()[i]);
        }
        assert!(moved > N - 10, "the permutation should move (almost) every particle");
    }
}
