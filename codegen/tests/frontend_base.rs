//! pair.toml `[base]` (SPEC.md §6): the bundled moving pairs, the lumped base against a hand
//! computation, a `fixed` base folded into the mounts, and the diagnostics for bad bases.

#[path = "fixtures/util.rs"]
mod util;

use coopdyn_codegen::load_pair;
use coopdyn_codegen::model::BaseKind;
use std::path::Path;
use util::*;

fn robots() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// The straight pair fixture with a `[base]` table appended (and the pair.toml edited first).
fn straight_with_base(base: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let toml = std::fs::read_to_string(fixtures().join("straight_pair/pair.toml")).unwrap();
    let urdf = std::fs::read_to_string(fixtures().join("straight6.urdf")).unwrap();
    let text = format!("{toml}\n{base}\n");
    let dir = dir_with(&[("p/pair.toml", &text), ("straight6.urdf", &urdf)]);
    let p = dir.path().join("p/pair.toml");
    (dir, p)
}

#[test]
fn space_ur5_lumps_both_base_links_into_the_platform() {
    let pair = load_pair(&robots().join("space_ur5/pair.toml")).expect("space_ur5 loads");
    let base = pair.base.as_ref().expect("a moving base");
    assert_eq!(base.kind, BaseKind::FreeFloating);
    assert_eq!(base.body.mass, 300.0);
    assert_eq!(base.pose.xyz, [0.0, 0.0, -0.5]);
    // UR5 base_link: 4 kg at (0, 0, 0.045) in base_link, ixx = iyy = 0.008325, izz = 0.01125; the
    // arms' base_links at (∓0.5, 0, 0.5) in the base frame (arm 2 turned about z: same tensor).
    let l = &base.lumped;
    assert!((l.mass - 308.0).abs() < 1e-12, "{}", l.mass);
    let zc = 2.0 * 4.0 * 0.545 / 308.0;
    let want_com = [0.0, 0.0, zc];
    for k in 0..3 {
        assert!((l.com[k] - want_com[k]).abs() < 1e-14, "{:?}", l.com);
    }
    // About the lumped CM: the cube (50 I) moved by zc, the two links by their offsets.
    let ixx = 50.0 + 300.0 * zc * zc + 2.0 * (0.008325 + 4.0 * (0.545 - zc).powi(2));
    let iyy = 50.0 + 300.0 * zc * zc + 2.0 * (0.008325 + 4.0 * (0.25 + (0.545 - zc).powi(2)));
    let izz = 50.0 + 2.0 * (0.01125 + 4.0 * 0.25);
    for (got, want) in [
        (l.inertia[0][0], ixx),
        (l.inertia[1][1], iyy),
        (l.inertia[2][2], izz),
    ] {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    assert!(l.inertia[0][1].abs() < 1e-12 && l.inertia[1][2].abs() < 1e-12);
    // Mounts stay relative to the base.
    assert_eq!(pair.arms[0].base_pose.xyz, [-0.5, 0.0, 0.5]);
}

#[test]
fn swain_morris_is_planar_on_a_floating_base() {
    let pair = load_pair(&robots().join("swain_morris/pair.toml")).expect("swain_morris loads");
    assert!(pair.planar);
    let base = pair.base.as_ref().expect("a moving base");
    assert_eq!(base.kind, BaseKind::FreeFloating);
    // The planar arms' base_links are massless: the platform is the [base] body alone.
    assert_eq!(base.lumped.mass, 200.0);
    assert_eq!(base.lumped.inertia[2][2], 40.0);
    assert_eq!(pair.gravity, [0.0; 3]);
}

#[test]
fn fixed_base_is_folded_into_the_mounts() {
    let (_d, p) = straight_with_base(
        "[base]\nkind = \"fixed\"\npose = { xyz = [1.0, 2.0, 3.0], rpy = [0.0, 0.0, 1.5707963267948966] }",
    );
    let pair = load_pair(&p).expect("loads");
    assert!(
        pair.base.is_none(),
        "a fixed base is an ordinary fixed pair"
    );
    // Arm 1's base_pose (-0.4, 0, 0) turned a quarter turn about z and moved by (1, 2, 3).
    let m = pair.arms[0].base_pose;
    let want = [1.0, 2.0 - 0.4, 3.0];
    for k in 0..3 {
        assert!((m.xyz[k] - want[k]).abs() < 1e-15, "{:?}", m.xyz);
    }
    assert!((m.rot[0][1] + 1.0).abs() < 1e-15 && (m.rot[1][0] - 1.0).abs() < 1e-15);
}

#[test]
fn moving_base_needs_mass_and_inertia() {
    let (_d, p) = straight_with_base("[base]\nkind = \"free_floating\"");
    let e = err(load_pair(&p));
    expect(&e, "pair.toml", "[base]", "needs its mass", "add mass");
    expect(
        &e,
        "pair.toml",
        "[base]",
        "needs its inertia",
        "add inertia",
    );
}

#[test]
fn bad_base_values_are_named() {
    let (_d, p) = straight_with_base(
        "[base]\nkind = \"free_flying\"\nmass = -3.0\ninertia = { ixx = 1.0, iyy = 1.0, izz = 5.0 }",
    );
    let e = err(load_pair(&p));
    expect(
        &e,
        "pair.toml",
        "[base] key 'mass'",
        "-3 is not positive",
        "> 0",
    );
    expect(
        &e,
        "pair.toml",
        "[base] key 'inertia'",
        "",
        "ixx + iyy >= izz",
    );
}

#[test]
fn base_kind_typo_suggests_the_kind() {
    let (_d, p) = straight_with_base("[base]\nkind = \"free_floting\"\nmass = 10.0");
    let e = err(load_pair(&p));
    expect(
        &e,
        "pair.toml",
        "[base] key 'kind'",
        "unknown base kind 'free_floting'",
        "did you mean 'free_floating'",
    );
}

#[test]
fn base_key_typo_is_not_a_silent_default() {
    let (_d, p) = straight_with_base("[base]\nkind = \"fixed\"\nposes = { xyz = [1.0, 0.0, 0.0] }");
    let e = err(load_pair(&p));
    expect(
        &e,
        "pair.toml",
        "[base] key 'poses'",
        "unknown key",
        "did you mean 'pose'",
    );
}

#[test]
fn planar_base_moves_in_the_plane() {
    let text = std::fs::read_to_string(robots().join("swain_morris/pair.toml")).unwrap();
    let text = text.replace(
        "pose = { xyz = [0.0, 0.0, 0.0], rpy = [0.0, 0.0, 0.0] }",
        "pose = { xyz = [0.0, 0.0, 0.2], rpy = [0.1, 0.0, 0.0] }",
    );
    let urdf = std::fs::read_to_string(robots().join("planar_pair/planar3.urdf")).unwrap();
    let dir = dir_with(&[
        ("swain_morris/pair.toml", &text),
        ("planar_pair/planar3.urdf", &urdf),
    ]);
    let e = err(load_pair(&dir.path().join("swain_morris/pair.toml")));
    expect(
        &e,
        "pair.toml",
        "[base] key 'pose'",
        "moves in the plane",
        "xyz = [x, y, 0]",
    );
}

#[test]
fn one_urdf_cannot_serve_two_arms_on_a_moving_base() {
    let toml = std::fs::read_to_string(fixtures().join("dual_pair/pair.toml")).unwrap();
    let urdf = std::fs::read_to_string(fixtures().join("dual.urdf")).unwrap();
    let text = format!(
        "{toml}\n[base]\nkind = \"free_floating\"\nmass = 50.0\ninertia = {{ ixx = 2.0, iyy = 2.0, izz = 2.0 }}\n"
    );
    let dir = dir_with(&[("p/pair.toml", &text), ("dual.urdf", &urdf)]);
    let e = err(load_pair(&dir.path().join("p/pair.toml")));
    expect(
        &e,
        "pair.toml",
        "[[arm]] #2 key 'urdf'",
        "one URDF cannot serve two arms",
        "give each arm its own URDF",
    );
}
