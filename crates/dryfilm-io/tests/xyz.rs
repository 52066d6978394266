//! Extended XYZ: round trips, header syntax against the extxyz spec, reader errors.

mod common;

use common::{random_film, temp_dir};
use dryfilm_core::{Domain, Particles, Vec3};
use dryfilm_io::xyz::{format_frame, matches_particles, parse_comment_line, parse_xyz};
use dryfilm_io::{read_xyz, LengthUnit, Snapshot, XyzOptions, XyzWriter};
use proptest::prelude::*;

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    a == b || (a - b).abs() <= tol * a.abs().max(b.abs())
}

fn assert_round_trip(p: &Particles, frame: &dryfilm_io::XyzFrame, vel: bool) {
    assert_eq!(frame.len(), p.len());
    assert_eq!(frame.id.as_deref(), Some(p.ids()), "ids exact");
    assert_eq!(frame.species, p.species(), "species exact");
    for i in 0..p.len() {
        let (a, b) = (frame.pos[i], p.pos()[i]);
        for (x, y) in [(a.x, b.x), (a.y, b.y), (a.z, b.z)] {
            assert!(rel_close(x, y, 1e-12), "position {i}: {x} vs {y}");
        }
        assert!(rel_close(frame.radius.as_ref().unwrap()[i], p.radius()[i], 1e-12));
        if vel {
            let (u, v) = (frame.vel.as_ref().unwrap()[i], p.vel()[i]);
            for (x, y) in [(u.x, v.x), (u.y, v.y), (u.z, v.z)] {
                assert!(rel_close(x, y, 1e-12), "velocity {i}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn write_read_round_trip_every_unit() {
    let (p, domain) = random_film(200, 3);
    for unit in [LengthUnit::Angstrom, LengthUnit::Nanometre, LengthUnit::Metre] {
        let dir = temp_dir(&format!("xyz-rt-{}", unit.symbol()));
        let path = dir.join("t.xyz");
        let opts = XyzOptions { unit, angular_velocities: true, ..Default::default() };
        let mut w = XyzWriter::create(&path, opts).unwrap();
        let s = Snapshot::new(42, 1.25e-6, 137.5e-9, &p, &domain).with_dt(1e-11);
        w.write(&s).unwrap();
        w.write_frame(43, 1.26e-6, 137.4e-9, &p, &domain).unwrap();
        assert_eq!(w.frames_written(), 2);
        let frames = read_xyz(&path).unwrap();
        assert_eq!(frames.len(), 2);
        let f = &frames[0];
        assert_round_trip(&p, f, true);
        matches_particles(f, &p, 1e-12).unwrap();
        assert_eq!(f.unit, unit);
        assert_eq!(f.step, Some(42));
        assert_eq!(f.time, Some(1.25e-6));
        assert_eq!(f.dt, Some(1e-11));
        assert!(rel_close(f.height.unwrap(), 137.5e-9, 1e-15));
        assert_eq!(f.pbc, [true, true, false]);
        let d = f.domain().unwrap();
        assert!(rel_close(d.lx(), domain.lx(), 1e-15) && rel_close(d.ly(), domain.ly(), 1e-15));
        assert!(d.has_substrate());
        let om = f.omega.as_ref().unwrap();
        assert_eq!(om.as_slice(), p.omega(), "omega is written in rad/s, exactly");
        assert_eq!(frames[1].step, Some(43));
    }
}

#[test]
fn positions_in_the_file_are_in_angstrom_by_default() {
    let mut p = Particles::new();
    p.push_sphere(Vec3::new(100e-9, 200e-9, 25e-9), 25e-9, &dryfilm_core::Material::silica(), 0).unwrap();
    let d = Domain::film(1e-6, 1e-6).unwrap();
    let text = format_frame(&Snapshot::new(0, 0.0, 150e-9, &p, &d), &XyzOptions::default()).unwrap();
    let line = text.lines().nth(2).unwrap();
    assert_eq!(line, "Si 1000 2000 250 250 0 0 0 0");
    let header = text.lines().nth(1).unwrap();
    assert!(header.starts_with("Lattice=\"10000.0 0 0 0 10000.0 0 0 0 1500.0\" "), "{header}");
    assert!(header.contains("length_unit=\"A\""), "{header}");
    assert!(header.contains(" h=1500.0 "), "{header}");
}

/// The header follows the extxyz grammar: `key=value` pairs with keys
/// `[A-Za-z_][A-Za-z0-9_-]*`, strings quoted, `Properties` a list of
/// name:type:count triplets whose counts add up to the number of columns,
/// `Lattice` 9 numbers, `pbc` three logicals.
#[test]
fn header_is_valid_extxyz() {
    let (p, domain) = random_film(30, 5);
    for opts in [
        XyzOptions::default(),
        XyzOptions { velocities: false, ..Default::default() },
        XyzOptions { angular_velocities: true, ..Default::default() },
    ] {
        let text = format_frame(&Snapshot::new(7, 3.5e-7, f64::INFINITY, &p, &domain), &opts).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "30");
        assert_eq!(lines.len(), 32);
        let kv = parse_comment_line(lines[1]).unwrap();
        let key_ok = |k: &str| {
            let mut c = k.chars();
            c.next().is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
                && c.all(|x| x.is_ascii_alphanumeric() || x == '_' || x == '-')
        };
        for (k, _) in &kv {
            assert!(key_ok(k), "key {k:?}");
        }
        let get = |k: &str| kv.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str());
        // no h (infinite) in the header
        assert!(get("h").is_none() && get("h_over_d").is_none());
        let lattice: Vec<f64> = get("Lattice").unwrap().split_whitespace().map(|t| t.parse().unwrap()).collect();
        assert_eq!(lattice.len(), 9);
        assert_eq!(get("pbc"), Some("T T F"));
        let props = get("Properties").unwrap();
        let t: Vec<&str> = props.split(':').collect();
        assert_eq!(t.len() % 3, 0);
        let mut ncols = 0;
        for tr in t.chunks(3) {
            assert!(["S", "R", "I", "L"].contains(&tr[1]), "{props}");
            ncols += tr[2].parse::<usize>().unwrap();
        }
        assert_eq!(&t[..12], &["species", "S", "1", "pos", "R", "3", "radius", "R", "1", "id", "I", "1"]);
        assert_eq!(t.contains(&"velo"), opts.velocities);
        for row in &lines[2..] {
            let cols: Vec<&str> = row.split_whitespace().collect();
            assert_eq!(cols.len(), ncols, "{row}");
            for c in &cols[1..] {
                assert!(c.parse::<f64>().is_ok(), "{c}");
            }
        }
        // strings are quoted, numbers are not
        assert!(lines[1].contains("length_unit=\"A\"") && lines[1].contains("species_names=\"Si P\""));
        assert!(lines[1].contains(" step=7 "));
    }
}

#[test]
fn comment_line_parser_follows_the_spec() {
    let kv = parse_comment_line(
        r#"Lattice="1 0 0 0 2 0 0 0 3" Properties=species:S:1:pos:R:3 energy = -1.5 flag "quoted key"="a \"b\" c" arr=[1, 2, 3] old={4 5 6}"#,
    )
    .unwrap();
    let get = |k: &str| kv.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
    assert_eq!(get("Lattice").unwrap(), "1 0 0 0 2 0 0 0 3");
    assert_eq!(get("energy").unwrap(), "-1.5", "spaces around = are allowed");
    assert_eq!(get("flag").unwrap(), "T", "a bare key is a true flag");
    assert_eq!(get("quoted key").unwrap(), "a \"b\" c");
    assert_eq!(get("arr").unwrap(), "[1, 2, 3]");
    assert_eq!(get("old").unwrap(), "4 5 6");
    assert!(parse_comment_line(r#"a="unterminated"#).is_err());
    assert!(parse_comment_line("a=").is_err());
    assert!(parse_comment_line("a=[1, 2").is_err());
}

#[test]
fn reads_files_of_other_programs() {
    // ASE-style header, Fortran exponent, `vel` instead of `velo`, an extra column, trailing blank lines
    let text = "2\nLattice=\"10.0 0.0 0.0 0.0 10.0 0.0 0.0 0.0 10.0\" Properties=species:S:1:pos:R:3:vel:R:3:charge:R:1 pbc=\"T T T\" energy=-3.0\n\
                Cu 1.0 2.0 3.0d0 0 0 1 0.5\nAu 4.0 5.0 6.0 1 0 0 -0.5\n\n\n";
    let f = &parse_xyz(text, "ase.xyz").unwrap()[0];
    assert_eq!(f.species, vec![0, 1], "without species_names: order of appearance");
    assert_eq!(f.species_names, vec!["Cu", "Au"]);
    assert_eq!(f.pos[0], Vec3::new(1e-10, 2e-10, 3e-10));
    assert_eq!(f.vel.as_ref().unwrap()[0], Vec3::new(0.0, 0.0, 1e-10));
    assert_eq!(f.extra.len(), 1);
    assert_eq!(f.extra[0].name, "charge");
    assert_eq!(f.extra[0].values, vec!["0.5", "-0.5"]);
    assert_eq!(f.info("energy"), Some("-3.0"));
    assert!(f.domain().unwrap().lz().is_some());
    assert!(f.radius.is_none() && f.id.is_none());
    // plain XYZ
    let plain = "1\nsome comment\nSi 1 2 3\n";
    let f = &parse_xyz(plain, "plain.xyz").unwrap()[0];
    assert_eq!(f.pos[0], Vec3::new(1e-10, 2e-10, 3e-10));
}

#[test]
fn malformed_files_give_errors_naming_file_and_line() {
    let good = "1\nProperties=species:S:1:pos:R:3\nSi 1 2 3\n";
    assert!(parse_xyz(good, "f").is_ok());
    let cases = [
        ("x\nProperties=species:S:1:pos:R:3\nSi 1 2 3\n", "number of particles"),
        ("2\nProperties=species:S:1:pos:R:3\nSi 1 2 3\n", "truncated"),
        ("1\nProperties=species:S:1:pos:R:3\nSi 1 2\n", "columns"),
        ("1\nProperties=species:S:1:pos:R:3\nSi 1 2 3 4\n", "columns"),
        ("1\nProperties=species:S:1:pos:R:3\nSi 1 two 3\n", "not a number"),
        ("1\nProperties=species:S:1:pos:Q:3\nSi 1 2 3\n", "type"),
        ("1\nProperties=species:S:1:pos:R\nSi 1 2 3\n", "triplets"),
        ("1\nProperties=species:S:1:pos:R:3 length_unit=\"furlong\"\nSi 1 2 3\n", "length_unit"),
        ("1\nLattice=\"1 2\" Properties=species:S:1:pos:R:3\nSi 1 2 3\n", "Lattice"),
        ("1\nProperties=species:S:1:pos:R:3 pbc=\"T T\"\nSi 1 2 3\n", "pbc"),
        ("1\nProperties=species:S:1:pos:R:3:id:I:1\nSi 1 2 3 -4\n", "id"),
        ("1\nProperties=species:S:1:pos:R:3 species_names=\"Ti\"\nSi 1 2 3\n", "species_names"),
        ("1\n", "truncated"),
    ];
    for (text, what) in cases {
        let e = parse_xyz(text, "bad.xyz").unwrap_err().to_string();
        assert!(e.contains("bad.xyz") && e.contains(what), "{text:?}: {e}");
        assert!(e.contains("line"), "{e}");
    }
    let e = read_xyz("/nonexistent/dir/x.xyz").unwrap_err();
    assert!(matches!(e, dryfilm_core::Error::Io { .. }), "{e}");
}

#[test]
fn empty_frame_and_append_mode() {
    let dir = temp_dir("xyz-append");
    let path = dir.join("t.xyz");
    let empty = Particles::new();
    let d = Domain::film(1e-6, 2e-6).unwrap();
    {
        let mut w = XyzWriter::create(&path, XyzOptions::default()).unwrap();
        w.write_frame(0, 0.0, 1e-7, &empty, &d).unwrap();
    }
    let (p, domain) = random_film(5, 1);
    {
        let mut w = XyzWriter::append(&path, XyzOptions::default()).unwrap();
        w.write_frame(1, 1e-9, 1e-7, &p, &domain).unwrap();
        // flushed per frame: readable while the writer is open
        assert_eq!(read_xyz(&path).unwrap().len(), 2);
    }
    let frames = read_xyz(&path).unwrap();
    assert_eq!(frames[0].len(), 0);
    assert_eq!(frames[0].lattice.unwrap()[8], 1e-7, "Lz = h when there are no spheres");
    assert_round_trip(&p, &frames[1], true);
}

#[test]
fn species_names_are_validated_and_used() {
    let (p, domain) = random_film(4, 9);
    let bad = XyzOptions { species_names: vec!["a b".into()], ..Default::default() };
    assert!(format_frame(&Snapshot::new(0, 0.0, 1e-7, &p, &domain), &bad).is_err());
    let too_few = XyzOptions { species_names: vec!["Si".into()], ..Default::default() };
    assert!(format_frame(&Snapshot::new(0, 0.0, 1e-7, &p, &domain), &too_few).is_err(), "species 1 has no name");
    let ok = XyzOptions { species_names: vec!["Au".into(), "Ag".into()], ..Default::default() };
    let text = format_frame(&Snapshot::new(0, 0.0, 1e-7, &p, &domain), &ok).unwrap();
    let f = &parse_xyz(&text, "t").unwrap()[0];
    assert_eq!(f.species, p.species());
    assert!(f.species_names.iter().all(|n| n == "Au" || n == "Ag"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn round_trip_any_positions(xs in proptest::collection::vec((-1e-5f64..1e-5, -1e-5f64..1e-5, 0.0f64..1e-5, 1e-9f64..1e-7, -10.0f64..10.0), 1..20)) {
        let mut p = Particles::new();
        for &(x, y, z, r, v) in &xs {
            p.push(Vec3::new(x, y, z), Vec3::new(v, -v, 1e-3 * v), r, 1e-18, 1e-33, 0).unwrap();
        }
        let d = Domain::film(2e-5, 2e-5).unwrap();
        for unit in [LengthUnit::Angstrom, LengthUnit::Nanometre] {
            let text = format_frame(&Snapshot::new(0, 0.0, 1e-6, &p, &d), &XyzOptions { unit, ..Default::default() }).unwrap();
            let f = &parse_xyz(&text, "p").unwrap()[0];
            for i in 0..p.len() {
                let (a, b) = (f.pos[i], p.pos()[i]);
                prop_assert!(rel_close(a.x, b.x, 1e-12) && rel_close(a.y, b.y, 1e-12) && rel_close(a.z, b.z, 1e-12));
                let (u, v) = (f.vel.as_ref().unwrap()[i], p.vel()[i]);
                prop_assert!(rel_close(u.x, v.x, 1e-12) && rel_close(u.z, v.z, 1e-12));
            }
        }
    }
}
