//! Checkpoints: bit-exact round trip, typed errors on damaged files, atomic writes.

mod common;

use common::{random_film, temp_dir, Rng};
use dryfilm_core::{pair_key, ConstantEvaporation, Error, Particles, Vec3};
use dryfilm_io::checkpoint::StatePart;
use dryfilm_io::checkpoint::HEADER_LEN;
use dryfilm_io::{
    Checkpoint, CheckpointFile, CheckpointRef, CheckpointRefFile, ForceState, InterfaceRecord, SeqOf, CHECKPOINT_MAGIC,
    CHECKPOINT_VERSION,
};

/// Pair history: a tangential spring and a counter; wall history: a spring.
type H = (Vec3, u32);
type W = Vec3;

fn sample(n: usize) -> Checkpoint<H, W> {
    let (p, domain) = random_film(n, 11);
    let mut c: Checkpoint<H, W> = Checkpoint::new(p, domain, 123_456, 1.234_567_89e-6, 1e-11, 42);
    let ids = c.particles.ids().to_vec();
    let mut rng = Rng(5);
    for k in 0..n.saturating_sub(1) {
        let v = Vec3::new(rng.next() * 1e-9, -0.0, f64::MIN_POSITIVE / 3.0); // -0.0 and a subnormal
        c.pair_histories.push((pair_key(ids[k], ids[k + 1]), (v, k as u32)));
    }
    for (k, w) in c.wall_histories.iter_mut().enumerate() {
        *w = Vec3::new(k as f64 * 1e-10, 0.1, -1e-300);
    }
    let law = ConstantEvaporation::paper();
    c.interface = InterfaceRecord::from_law(&law, c.time, "constant-rate h0=1.5e-7 m rate=0.01 m/s");
    c.integrator = "explicit-euler".into();
    c.forces = (0..n).map(|k| Vec3::new(k as f64, 1e-12, -3e-15)).collect();
    c.torques = vec![Vec3::new(0.0, 1e-20, 0.0); n];
    c.extra.insert("scene".into(), vec![1, 2, 3, 255]);
    c.list_reference = c.particles.pos().iter().map(|x| *x + Vec3::new(1e-10, -0.0, 3e-300)).collect();
    c.dt_epoch = (500, 1.000_000_1e-6);
    c.many_state = ForceState {
        parts: vec![
            StatePart { path: vec![], law: "a".into(), version: 3, data: vec![0, 255, 7] },
            StatePart { path: vec![1, 0], law: "b".into(), version: 1, data: Vec::new() },
        ],
    };
    c
}

fn f64_bits(c: &Checkpoint<H, W>) -> Vec<u64> {
    let p = &c.particles;
    let mut v: Vec<u64> = Vec::new();
    let mut push3 = |x: &Vec3| v.extend([x.x.to_bits(), x.y.to_bits(), x.z.to_bits()]);
    p.pos()
        .iter()
        .chain(p.vel())
        .chain(p.omega())
        .chain(&c.forces)
        .chain(&c.torques)
        .chain(&c.wall_histories)
        .chain(&c.list_reference)
        .for_each(&mut push3);
    c.pair_histories.iter().for_each(|(_, (x, _))| push3(x));
    v.extend(p.radius().iter().chain(p.mass()).chain(p.inertia()).map(|x| x.to_bits()));
    v.extend([c.time.to_bits(), c.dt.to_bits(), c.interface.height.to_bits(), c.interface.velocity.to_bits()]);
    v.extend([c.dt_epoch.0, c.dt_epoch.1.to_bits()]);
    v
}

#[test]
fn round_trip_is_bit_for_bit() {
    let dir = temp_dir("ckpt-rt");
    let path = dir.join("state.ckpt");
    let c = sample(300);
    c.write_atomic(&path).unwrap();
    let back: Checkpoint<H, W> = Checkpoint::read(&path).unwrap();
    assert_eq!(back, c);
    assert_eq!(f64_bits(&back), f64_bits(&c), "every f64 bit for bit (incl. -0.0 and subnormals)");
    assert_eq!(back.particles.ids(), c.particles.ids());
    assert_eq!(back.to_bytes().unwrap(), std::fs::read(&path).unwrap(), "re-encoding gives the same file");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], &CHECKPOINT_MAGIC);
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), CHECKPOINT_VERSION);
    // next id survives: a particle added after the restart gets a fresh id
    let mut p = back.particles.clone();
    let id = p.push_sphere(Vec3::new(1e-7, 1e-7, 3e-8), 25e-9, &dryfilm_core::Material::silica(), 0).unwrap();
    assert_eq!(id, 300);
    back.check_interface(&ConstantEvaporation::paper()).unwrap();
    let other = ConstantEvaporation::new(150e-9, 5e-3).unwrap();
    let e = back.check_interface(&other).unwrap_err().to_string();
    assert!(e.contains("interface law differs"), "{e}");
}

/// The layout the module docs give, built here independently: magic,
/// version, flags 0, payload length (u64), CRC-32 of the payload, then the
/// postcard encoding of (the two history type names, the checkpoint); in
/// memory (`to_bytes`) and streamed to a file (`write_atomic`).
#[test]
fn the_file_is_the_documented_header_and_the_postcard_payload() {
    for n in [0, 1, 300] {
        let c = sample(n);
        let bytes = c.to_bytes().unwrap();
        let types = (std::any::type_name::<H>(), std::any::type_name::<W>());
        let payload = postcard::to_stdvec(&(types, &c)).unwrap();
        let mut want = Vec::new();
        want.extend_from_slice(&CHECKPOINT_MAGIC);
        want.extend_from_slice(&CHECKPOINT_VERSION.to_le_bytes());
        want.extend_from_slice(&0u32.to_le_bytes());
        want.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        want.extend_from_slice(&dryfilm_io::checkpoint::crc32(&payload).to_le_bytes());
        want.extend_from_slice(&payload);
        assert_eq!(want.len(), HEADER_LEN + payload.len());
        assert!(bytes == want, "{n} spheres: the bytes differ from the documented layout");
        // the streamed file holds the same bytes
        let dir = temp_dir("ckpt-layout");
        let path = dir.join("state.ckpt");
        c.write_atomic(&path).unwrap();
        assert!(std::fs::read(&path).unwrap() == want, "{n} spheres: the written file differs");
    }
}

#[test]
fn empty_state_round_trips() {
    let c: Checkpoint<(), ()> =
        Checkpoint::new(Particles::new(), dryfilm_core::Domain::film(1e-6, 1e-6).unwrap(), 0, 0.0, 0.0, 0);
    let b = c.to_bytes().unwrap();
    let back = Checkpoint::<(), ()>::from_bytes(&b, "mem").unwrap();
    assert_eq!(back.to_bytes().unwrap(), b);
    assert!(back.diameter.is_nan() && back.particles.is_empty());
}

#[test]
fn every_truncation_is_a_typed_error() {
    let c = sample(6);
    let bytes = c.to_bytes().unwrap();
    for len in 0..bytes.len() {
        let e = Checkpoint::<H, W>::from_bytes(&bytes[..len], "cut.ckpt").unwrap_err();
        match &e {
            Error::Malformed { file, .. } => assert!(file.contains("cut.ckpt"), "{file}"),
            other => panic!("length {len}: unexpected error {other:?}"),
        }
        if len >= 8 {
            assert!(e.to_string().contains("truncated"), "length {len}: {e}");
        }
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(Checkpoint::<H, W>::from_bytes(&longer, "x").unwrap_err().to_string().contains("unexpected bytes"));
}

#[test]
fn every_single_bit_flip_is_detected() {
    let c = sample(4);
    let bytes = c.to_bytes().unwrap();
    for k in 0..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[k] ^= 1 << bit;
            let e = Checkpoint::<H, W>::from_bytes(&b, "flip.ckpt");
            assert!(matches!(e, Err(Error::Malformed { .. })), "byte {k} bit {bit}: {e:?}");
        }
    }
}

#[test]
fn wrong_magic_version_flags_and_types() {
    let c = sample(3);
    let bytes = c.to_bytes().unwrap();
    let mut b = bytes.clone();
    b[..8].copy_from_slice(b"NOTACKPT");
    assert!(Checkpoint::<H, W>::from_bytes(&b, "m").unwrap_err().to_string().contains("magic"));
    let e = Checkpoint::<H, W>::from_bytes(b"hello", "m").unwrap_err().to_string();
    assert!(e.contains("truncated"), "{e}");
    let e = Checkpoint::<H, W>::from_bytes(b"some text file, not a checkpoint at all", "m").unwrap_err().to_string();
    assert!(e.contains("magic"), "{e}");
    let mut b = bytes.clone();
    b[8..12].copy_from_slice(&3u32.to_le_bytes());
    let e = Checkpoint::<H, W>::from_bytes(&b, "v").unwrap_err().to_string();
    assert!(e.contains("version 3") && e.contains("newer"), "{e}");
    // a version-2 payload announced as version 1 does not decode as one (and says which version it tried)
    let mut b = bytes.clone();
    b[8..12].copy_from_slice(&1u32.to_le_bytes());
    let e = Checkpoint::<H, W>::from_bytes(&b, "v").unwrap_err().to_string();
    assert!(e.contains("format version 1"), "{e}");
    let mut b = bytes.clone();
    b[8..12].copy_from_slice(&0u32.to_le_bytes());
    assert!(Checkpoint::<H, W>::from_bytes(&b, "v").unwrap_err().to_string().contains("version 0"));
    let mut b = bytes.clone();
    b[12] = 1;
    assert!(Checkpoint::<H, W>::from_bytes(&b, "f").unwrap_err().to_string().contains("flags"));
    // a different force set (other history types) is refused
    let e = Checkpoint::<(Vec3, u64), W>::from_bytes(&bytes, "t").unwrap_err().to_string();
    assert!(e.contains("history types differ"), "{e}");
    let e = Checkpoint::<H, ()>::from_bytes(&bytes, "t").unwrap_err().to_string();
    assert!(e.contains("history types differ"), "{e}");
    assert_eq!(HEADER_LEN, 28);
}

#[test]
fn read_errors_name_the_file() {
    let e = Checkpoint::<H, W>::read("/nonexistent/state.ckpt").unwrap_err();
    assert!(matches!(&e, Error::Io { path, .. } if path.contains("state.ckpt")), "{e}");
    let dir = temp_dir("ckpt-bad");
    let path = dir.join("junk.ckpt");
    std::fs::write(&path, b"DRYFCKPT\x01\x00\x00\x00").unwrap();
    let e = Checkpoint::<H, W>::read(&path).unwrap_err().to_string();
    assert!(e.contains("junk.ckpt") && e.contains("truncated"), "{e}");
}

fn temp_files(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

#[test]
fn atomic_write_leaves_no_temp_file_and_never_a_partial_target() {
    let dir = temp_dir("ckpt-atomic");
    let path = dir.join("state.ckpt");
    let a = sample(50);
    a.write_atomic(&path).unwrap();
    assert!(temp_files(&dir).is_empty());
    // overwrite with a different state: the file is the complete new one
    let mut b = sample(80);
    b.step = 999;
    b.write_atomic(&path).unwrap();
    assert_eq!(Checkpoint::<H, W>::read(&path).unwrap().step, 999);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    // a failing write (the target is a folder) is an Io error, leaves no temp file, target untouched
    let blocked = dir.join("blocked");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("keep"), b"x").unwrap();
    let e = a.write_atomic(&blocked).unwrap_err();
    assert!(matches!(&e, Error::Io { path, .. } if path.contains("blocked")), "{e}");
    assert!(temp_files(&dir).is_empty());
    assert!(blocked.join("keep").exists());
    // the old checkpoint is still intact after the failed write
    assert_eq!(Checkpoint::<H, W>::read(&path).unwrap().step, 999);
    // parent folders are created
    a.write_atomic(dir.join("deep/er/state.ckpt")).unwrap();
}

#[test]
fn inconsistent_states_are_refused_on_write_and_read() {
    let dir = temp_dir("ckpt-invalid");
    let base = sample(5);
    let ids = base.particles.ids().to_vec();
    type Case = (&'static str, Box<dyn Fn(&mut Checkpoint<H, W>)>);
    let cases: Vec<Case> = vec![
        ("wall histories", Box::new(|c| c.wall_histories.pop().map(|_| ()).unwrap_or(()))),
        (
            "appears twice",
            Box::new(|c| {
                let d = c.pair_histories[0];
                c.pair_histories.push(d);
            }),
        ),
        ("does not name two existing particles", {
            let id = ids[0];
            Box::new(move |c| c.pair_histories.push((pair_key(id, 4000), Default::default())))
        }),
        ("forces", Box::new(|c| c.forces.truncate(2))),
        ("torques", Box::new(|c| c.torques.push(Vec3::ZERO))),
        ("dt", Box::new(|c| c.dt = -1.0)),
        (
            "time",
            Box::new(|c| {
                c.time = f64::NAN;
                c.interface.time = f64::NAN;
            }),
        ),
        ("interface record time", Box::new(|c| c.interface.time = 0.0)),
        ("diameter", Box::new(|c| c.diameter = 0.0)),
        ("not finite", Box::new(|c| c.particles.pos_mut()[1] = Vec3::new(f64::INFINITY, 0.0, 0.0))),
        ("list reference positions", Box::new(|c| c.list_reference.truncate(3))),
        ("list reference position", Box::new(|c| c.list_reference[2].y = f64::NAN)),
        ("dt epoch", Box::new(|c| c.dt_epoch.0 = c.step + 1)),
        ("dt epoch", Box::new(|c| c.dt_epoch.1 = 2.0 * c.time)),
        ("dt epoch", Box::new(|c| c.dt_epoch.1 = f64::NAN)),
    ];
    for (what, f) in cases {
        let mut c = base.clone();
        f(&mut c);
        let e = c.write_atomic(dir.join("x.ckpt")).unwrap_err().to_string();
        assert!(e.contains(what), "{what}: {e}");
        // the borrowed form of the same state is refused alike
        let r = CheckpointRefFile::write_atomic(&c.borrowed(), dir.join("x.ckpt")).unwrap_err().to_string();
        assert_eq!(r, e, "{what}");
        let bytes = c.to_bytes().unwrap();
        let e = Checkpoint::<H, W>::from_bytes(&bytes, "inv.ckpt").unwrap_err().to_string();
        assert!(e.contains(what) && e.contains("inv.ckpt"), "{what}: {e}");
    }
    assert!(!dir.join("x.ckpt").exists(), "nothing written for an invalid state");
}

#[test]
fn particle_arrays_of_different_lengths_are_refused() {
    // Particles deserialised from foreign data can have arrays of different lengths.
    let mut v = serde_json::to_value(sample(3).particles).unwrap();
    v["mass"].as_array_mut().unwrap().pop();
    let bad: Particles = serde_json::from_value(v).unwrap();
    let mut c = sample(3);
    c.particles = bad;
    let e = Checkpoint::<H, W>::from_bytes(&c.to_bytes().unwrap(), "len.ckpt").unwrap_err().to_string();
    assert!(e.contains("`mass` has 2 entries but `pos` has 3"), "{e}");
    // duplicate ids and ids at or beyond next_id
    let mut v = serde_json::to_value(sample(3).particles).unwrap();
    v["id"][1] = v["id"][0].clone();
    c.particles = serde_json::from_value(v).unwrap();
    assert!(c.validate().unwrap_err().to_string().contains("appears twice"));
    let mut v = serde_json::to_value(sample(3).particles).unwrap();
    v["next_id"] = serde_json::json!(1);
    c = sample(3);
    c.particles = serde_json::from_value(v).unwrap();
    assert!(c.validate().unwrap_err().to_string().contains("next id"));
}

/// A file of format version 1 (before the list reference and the
/// many-body state were added), encoded here independently: the header
/// with version 1, then the postcard encoding of the type names and the
/// checkpoint's first 15 fields in order. It reads back with the new
/// fields empty (the dt epoch at the start) and every other field bit for bit.
#[test]
fn files_of_format_version_1_are_read_without_the_new_fields() {
    assert_eq!(CHECKPOINT_VERSION, 2);
    assert_eq!(dryfilm_io::CHECKPOINT_OLDEST_VERSION, 1);
    let c = sample(40);
    let types = (std::any::type_name::<H>(), std::any::type_name::<W>());
    let v1 = (
        &c.particles,
        &c.pair_histories,
        &c.wall_histories,
        c.step,
        c.time,
        c.dt,
        c.seed,
        &c.interface,
        &c.integrator,
        &c.domain,
        c.diameter,
        &c.forces,
        &c.torques,
        &c.extra,
        &c.created_by,
    );
    let payload = postcard::to_stdvec(&(types, v1)).unwrap();
    let mut bytes = Vec::new();
    bytes.extend_from_slice(&CHECKPOINT_MAGIC);
    bytes.extend_from_slice(&1u32.to_le_bytes());
    bytes.extend_from_slice(&0u32.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&dryfilm_io::checkpoint::crc32(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let back = Checkpoint::<H, W>::from_bytes(&bytes, "v1.ckpt").unwrap();
    let mut want = c.clone();
    want.list_reference.clear();
    want.many_state = ForceState::empty();
    want.dt_epoch = (0, 0.0);
    assert_eq!(back, want);
    assert_eq!(f64_bits(&back), f64_bits(&want));
    // written again, it is a version-2 file of the same state
    let again = back.to_bytes().unwrap();
    assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), 2);
    assert_eq!(Checkpoint::<H, W>::from_bytes(&again, "v2").unwrap(), want);
    // a truncated version-1 file is a typed error too
    for len in [HEADER_LEN + 1, bytes.len() - 1] {
        assert!(matches!(Checkpoint::<H, W>::from_bytes(&bytes[..len], "v1"), Err(Error::Malformed { .. })));
    }
}

/// A borrowed checkpoint (what `dryfilm run` streams to its file) gives
/// the owned checkpoint's bytes, in memory and in the file, and is checked
/// as the owned one is before anything is written.
#[test]
fn a_borrowed_checkpoint_writes_the_bytes_of_the_owned_one() {
    let dir = temp_dir("ckpt-ref");
    let c = sample(40);
    let r = c.borrowed();
    let bytes = c.to_bytes().unwrap();
    assert!(CheckpointRefFile::to_bytes(&r).unwrap() == bytes);
    assert_eq!(r.to_checkpoint(), c);
    let path = dir.join("ref.ckpt");
    CheckpointRefFile::write_atomic(&r, &path).unwrap();
    assert!(std::fs::read(&path).unwrap() == bytes);
    assert_eq!(Checkpoint::<H, W>::read(&path).unwrap(), c);

    // an invalid state: refused before anything is written
    let mut bad = sample(40);
    bad.pair_histories.push(bad.pair_histories[0]);
    let r = bad.borrowed();
    let e = CheckpointRefFile::write_atomic(&r, dir.join("bad.ckpt")).unwrap_err().to_string();
    assert!(e.contains("appears twice"), "{e}");
    assert!(!dir.join("bad.ckpt").exists(), "nothing written for an invalid state");

    // a sequence that yields another count than it announced is an
    // encoding error, not a panic and not a short file
    let c = sample(5);
    let r = CheckpointRef::new(
        &c.particles,
        SeqOf::new(c.pair_histories.len() + 1, c.pair_histories.iter().copied()),
        SeqOf::new(c.wall_histories.len(), c.wall_histories.iter().copied()),
        (c.domain, c.step, c.time, c.dt, c.seed),
    );
    let e = CheckpointRefFile::to_bytes(&r).unwrap_err().to_string();
    assert!(e.contains("encoding the checkpoint"), "{e}");
    let e = CheckpointRefFile::write_atomic(&r, dir.join("short.ckpt")).unwrap_err().to_string();
    assert!(e.contains("encoding the checkpoint"), "{e}");
    assert!(!dir.join("short.ckpt").exists(), "no file for a failed encoding");
}
