//! pair.toml: unknown, missing and mistyped keys, every semantic check, defaults, paths.

#[path = "fixtures/util.rs"]
mod util;

use coopdyn_codegen::Errors;
use coopdyn_codegen::chain::load_pair_str;
use coopdyn_codegen::config::{PairConfig, edit_distance, parse_pair_config};
use coopdyn_codegen::model::{Distribution, Pose};
use std::path::Path;
use util::*;

const FILE: &str = "robots/x/pair.toml";

fn parse(text: &str) -> Result<PairConfig, Errors> {
    parse_pair_config(Path::new(FILE), text)
}

fn valid() -> String {
    pair_toml("arm.urdf", "")
}

#[test]
fn the_valid_file_parses_with_defaults() {
    let c = parse(&valid()).expect("valid");
    assert_eq!(c.name, "t");
    assert_eq!(c.gravity, [0.0, 0.0, -9.81]);
    assert!(!c.planar);
    assert_eq!(c.home, None);
    assert_eq!(c.arms.len(), 2);
    assert_eq!(c.arms[0].base_link, None);
    assert_eq!(c.arms[0].base_pose, Pose::IDENTITY);
    assert_eq!(c.arms[0].grasp.xyz, [0.0, 0.0, 0.1]);
    assert_eq!(c.arms[0].grasp.rot, Pose::IDENTITY.rot, "missing rpy = 0");
    assert_eq!(c.object.mass, 1.0);
    assert_eq!(c.object.inertia[0][1], 0.0, "missing inertia entries are 0");
    assert_eq!(c.distribution, Distribution::Weighted { c: vec![0.5, 0.5] });
}

#[test]
fn unknown_keys_are_all_reported_with_table_line_and_suggestion() {
    let text = valid()
        .replace("name = \"t\"", "name = \"t\"\ngravty = [0.0, 0.0, -9.8]")
        .replacen(
            "tip_link = \"tool0\"",
            "tip_lnik = \"tool0\"\ntip_link = \"tool0\"",
            1,
        )
        .replacen(
            "grasp = { xyz = [0.0, 0.0, 0.1] }",
            "grasp = { xyz = [0.0, 0.0, 0.1], rpyy = [0.0, 0.0, 0.0] }",
            2,
        )
        .replace("ixx = 0.01,", "ixx = 0.01, ixxx = 1.0,")
        .replace("kind = \"weighted\"", "kind = \"weighted\"\nsqueeze = 1");
    let e = err(parse(&text));
    let d = expect(
        &e,
        FILE,
        "top level key 'gravty'",
        "unknown key",
        "did you mean 'gravity'?",
    );
    assert!(d.element.starts_with("2:1: "), "{d}");
    let d = expect(
        &e,
        FILE,
        "[[arm]] #1 key 'tip_lnik'",
        "unknown key",
        "did you mean 'tip_link'?",
    );
    assert!(d.element.starts_with("6:1: "), "{d}");
    expect(
        &e,
        FILE,
        "[[arm]] #1 grasp key 'rpyy'",
        "unknown key",
        "did you mean 'rpy'?",
    );
    expect(
        &e,
        FILE,
        "[[arm]] #2 grasp key 'rpyy'",
        "unknown key",
        "did you mean 'rpy'?",
    );
    expect(
        &e,
        FILE,
        "[object] inertia key 'ixxx'",
        "unknown key",
        "did you mean 'ixx'?",
    );
    expect(
        &e,
        FILE,
        "[distribution] key 'squeeze'",
        "unknown key",
        "known keys here: kind, c",
    );
    assert_eq!(e.0.len(), 6, "{e}");
}

#[test]
fn missing_keys_are_all_reported() {
    let text = valid()
        .replace("name = \"t\"\n", "")
        .replacen("tip_link = \"tool0\"\n", "", 1)
        .replace("mass = 1.0\n", "")
        .replace("kind = \"weighted\"\n", "");
    let e = err(parse(&text));
    expect(
        &e,
        FILE,
        "top level key 'name'",
        "required key is missing",
        "add name = \"my_pair\"",
    );
    expect(
        &e,
        FILE,
        "[[arm]] #1 key 'tip_link'",
        "required key is missing",
        "tip_link = \"tool0\"",
    );
    expect(
        &e,
        FILE,
        "[object] key 'mass'",
        "required key is missing",
        "mass = 1.0",
    );
    expect(
        &e,
        FILE,
        "[distribution] key 'kind'",
        "required key is missing",
        "kind = \"weighted\"",
    );
    assert_eq!(e.0.len(), 4, "{e}");
    // Whole tables and the grasp.
    let text = "name = \"t\"\n[[arm]]\nurdf = \"a\"\ntip_link = \"b\"\n";
    let e = err(parse(text));
    expect(
        &e,
        FILE,
        "[[arm]] #1 key 'grasp'",
        "required key is missing",
        "grasp = {",
    );
    expect(
        &e,
        FILE,
        "top level key 'object'",
        "required key is missing",
        "[object]",
    );
    expect(
        &e,
        FILE,
        "top level key 'distribution'",
        "required key is missing",
        "[distribution]",
    );
}

#[test]
fn wrong_types_name_the_key_and_the_position() {
    let cases = [
        (
            "mass = 1.0",
            "mass = \"2 kg\"",
            "[object] key 'mass'",
            "invalid type",
        ),
        (
            "name = \"t\"",
            "name = \"t\"\ngravity = [0.0, -9.81]",
            "top level key 'gravity'",
            "invalid length 2",
        ),
        (
            "name = \"t\"",
            "name = \"t\"\nplanar = \"yes\"",
            "top level key 'planar'",
            "expected a boolean",
        ),
        (
            "name = \"t\"",
            "name = \"t\"\nhome = 1.5",
            "top level key 'home'",
            "expected a sequence",
        ),
        (
            "name = \"t\"",
            "name = 5",
            "top level key 'name'",
            "expected a string",
        ),
        (
            "c = [0.5, 0.5]",
            "c = 0.5",
            "[distribution] key 'c'",
            "expected a sequence",
        ),
        (
            "mass = 1.0",
            "mass = 1979-05-27",
            "[object] key 'mass'",
            "invalid type",
        ),
    ];
    for (from, to, element, message) in cases {
        let text = valid().replacen(from, to, 1);
        let e = err(parse(&text));
        let d = expect(&e, FILE, element, message, "give the value the type");
        let (line, col) = d.element.split(':').take(2).fold((0, 0), |(l, _), x| {
            if l == 0 {
                (x.parse::<u32>().unwrap(), 0)
            } else {
                (l, x.parse::<u32>().unwrap())
            }
        });
        assert!(line >= 1 && col >= 1, "line:col prefix in {d}");
    }
    // [[arm]] written as a single table.
    let text = valid()
        .replacen("[[arm]]", "[arm]", 1)
        .replacen("[[arm]]", "[arm2]", 1);
    let e = err(parse(&text));
    assert!(e.to_string().contains("arm"), "{e}");
}

#[test]
fn syntax_errors_give_line_and_column() {
    let text = valid().replace("mass = 1.0", "mass = = 1.0");
    let e = err(parse(&text));
    let line = text.lines().position(|l| l.contains("mass = =")).unwrap() + 1;
    let d = expect(
        &e,
        FILE,
        &format!("{line}:"),
        "is not valid TOML",
        "fix the TOML syntax",
    );
    assert!(d.element.starts_with(&format!("{line}:8: ")), "{d}");
}

#[test]
fn name_must_be_lowercase_identifier() {
    for bad in ["UR5-pair", "", "my pair", "é"] {
        let e = err(parse(
            &valid().replace("name = \"t\"", &format!("name = \"{bad}\"")),
        ));
        expect(
            &e,
            FILE,
            "key 'name'",
            "is not made of [a-z0-9_]+",
            "lower-case letters",
        );
    }
    assert!(parse(&valid().replace("name = \"t\"", "name = \"ur5_pair_2\"")).is_ok());
}

#[test]
fn at_least_two_arms() {
    let one = valid();
    let cut = one.rfind("[[arm]]").unwrap();
    let end = one.find("[object]").unwrap();
    let single = format!("{}{}", &one[..cut], &one[end..]);
    let e = err(parse(&single));
    expect(
        &e,
        FILE,
        "[[arm]] #1",
        "there is 1 [[arm]] table; at least 2 are needed",
        "at least two arms",
    );
    // No [[arm]] at all: the schema walk reports the missing key.
    let none = format!("{}{}", &one[..one.find("[[arm]]").unwrap()], &one[end..]);
    let e = err(parse(&none));
    expect(
        &e,
        FILE,
        "top level key 'arm'",
        "required key is missing",
        "at least two [[arm]] tables",
    );
}

/// `valid()` with `extra` more copies of its second arm and `c` as the weights.
fn with_arms(extra: usize, c: &str) -> String {
    let text = valid();
    let cut = text.rfind("[[arm]]").unwrap();
    let end = text.find("[object]").unwrap();
    let arms = text[cut..end].repeat(extra);
    format!("{}{arms}{}", &text[..end], &text[end..]).replace("c = [0.5, 0.5]", c)
}

#[test]
fn three_and_four_arms_parse_with_one_weight_per_arm() {
    let c = parse(&with_arms(1, "c = [0.5, 0.25, 0.25]")).expect("three arms");
    assert_eq!(c.arms.len(), 3);
    assert_eq!(
        c.distribution,
        Distribution::Weighted {
            c: vec![0.5, 0.25, 0.25]
        }
    );
    let c = parse(&with_arms(2, "c = [0.25, 0.25, 0.25, 0.25]")).expect("four arms");
    assert_eq!(c.arms.len(), 4);
    assert_eq!(c.arms[3].grasp.xyz, [0.0, 0.0, 0.1]);
    let c = parse(&with_arms(2, "c = [0.0, 0.0, 0.0, 1.0]")).expect("zero shares");
    assert_eq!(
        c.distribution,
        Distribution::Weighted {
            c: vec![0.0, 0.0, 0.0, 1.0]
        }
    );
    for kind in ["master_slave", "orthogonal", "no_squeeze"] {
        let text = with_arms(2, "").replace("kind = \"weighted\"", &format!("kind = \"{kind}\""));
        assert_eq!(parse(&text).expect(kind).arms.len(), 4);
    }
    // An unknown key in the fourth arm is reported there, with the suggestion.
    let text = with_arms(2, "c = [0.25, 0.25, 0.25, 0.25]");
    let at = text.rfind("tip_link").unwrap();
    let text = format!("{}tip_lnik{}", &text[..at], &text[at + "tip_link".len()..]);
    let e = err(parse(&text));
    expect(
        &e,
        FILE,
        "[[arm]] #4 key 'tip_lnik'",
        "unknown key",
        "did you mean 'tip_link'?",
    );
}

#[test]
fn weights_of_n_arms() {
    // Wrong length: both numbers.
    let e = err(parse(&with_arms(2, "c = [0.5, 0.25, 0.25]")));
    expect(
        &e,
        FILE,
        "[distribution] key 'c'",
        "c has 3 entries; the pair has 4 arms (one weight per arm)",
        "c = [c1, c2, c3, c4]",
    );
    let e = err(parse(&with_arms(1, "c = [0.5, 0.5]")));
    expect(
        &e,
        FILE,
        "key 'c'",
        "c has 2 entries; the pair has 3 arms",
        "c1 + c2 + c3 = 1",
    );
    // The sum, entry by entry.
    let e = err(parse(&with_arms(1, "c = [0.5, 0.25, 0.5]")));
    let d = expect(
        &e,
        FILE,
        "[distribution] key 'c'",
        "c1 + c2 + c3 = 0.5 + 0.25 + 0.5 = 1.25, not 1",
        "every c_i >= 0",
    );
    assert!(
        d.fix
            .contains("e.g. c = [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]"),
        "{d}"
    );
    assert!(
        parse(&with_arms(
            1,
            "c = [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]"
        ))
        .is_ok()
    );
    let e = err(parse(&with_arms(1, "c = [0.5, -0.25, 0.75]")));
    expect(
        &e,
        FILE,
        "key 'c'",
        "c = [0.5, -0.25, 0.75] has an entry that is negative or not finite",
        "every c_i >= 0",
    );
    let e = err(parse(&with_arms(1, "")));
    expect(
        &e,
        FILE,
        "[distribution]",
        "kind = \"weighted\" needs c",
        "add c = [c1, c2, c3]",
    );
}

#[test]
fn object_mass_and_inertia() {
    for m in ["0.0", "-2.0", "nan", "inf"] {
        let e = err(parse(
            &valid().replace("mass = 1.0", &format!("mass = {m}")),
        ));
        expect(
            &e,
            FILE,
            "[object] key 'mass'",
            "is not positive",
            "mass in kg (> 0)",
        );
    }
    let e = err(parse(&valid().replace(
        "ixx = 0.01, iyy = 0.01, izz = 0.01",
        "ixx = 0.01, iyy = 0.01, izz = 0.05",
    )));
    expect(
        &e,
        FILE,
        "[object] key 'inertia'",
        "triangle inequality",
        "about its CM",
    );
    let e = err(parse(
        &valid().replace("ixx = 0.01,", "ixx = 0.01, ixy = 0.05,"),
    ));
    expect(
        &e,
        FILE,
        "[object] key 'inertia'",
        "not positive semi-definite",
        "about its CM",
    );
    let e = err(parse(&valid().replace("ixx = 0.01,", "ixx = nan,")));
    expect(
        &e,
        FILE,
        "[object] key 'inertia'",
        "non-finite",
        "finite numbers",
    );
}

#[test]
fn non_finite_vectors() {
    let e = err(parse(
        &valid().replace("name = \"t\"", "name = \"t\"\ngravity = [0.0, 0.0, nan]"),
    ));
    expect(
        &e,
        FILE,
        "key 'gravity'",
        "non-finite",
        "three finite numbers",
    );
    let e = err(parse(&valid().replacen(
        "xyz = [0.0, 0.0, 0.1]",
        "xyz = [0.0, inf, 0.1]",
        1,
    )));
    expect(
        &e,
        FILE,
        "[[arm]] #1 key 'grasp'",
        "grasp has a non-finite entry",
        "finite numbers",
    );
    let e = err(parse(
        &valid().replace("name = \"t\"", "name = \"t\"\nhome = [0.0, -inf]"),
    ));
    expect(
        &e,
        FILE,
        "key 'home'",
        "home[1] is not a finite number",
        "finite joint positions",
    );
}

#[test]
fn distribution_kinds_and_weights() {
    let with = |d: &str| valid().replace("kind = \"weighted\"\nc = [0.5, 0.5]", d);
    let e = err(parse(&with("kind = \"weigthed\"\nc = [0.5, 0.5]")));
    expect(
        &e,
        FILE,
        "[distribution] key 'kind'",
        "unknown distribution kind 'weigthed'",
        "did you mean 'weighted'?",
    );
    let e = err(parse(&with("kind = \"pseudo_inverse\"")));
    expect(
        &e,
        FILE,
        "key 'kind'",
        "unknown distribution kind",
        "master_slave | weighted | orthogonal | no_squeeze",
    );
    let e = err(parse(&with("kind = \"weighted\"")));
    expect(
        &e,
        FILE,
        "[distribution]",
        "kind = \"weighted\" needs c",
        "c = [0.5, 0.5]",
    );
    let e = err(parse(&with("kind = \"master_slave\"\nc = [0.5, 0.5]")));
    expect(
        &e,
        FILE,
        "[distribution] key 'c'",
        "used by kind = \"weighted\" only, not by 'master_slave'",
        "remove c",
    );
    let e = err(parse(&with("kind = \"weighted\"\nc = [0.5, 0.6]")));
    expect(
        &e,
        FILE,
        "[distribution] key 'c'",
        "c1 + c2 = 0.5 + 0.6 = 1.1, not 1",
        "c1 + c2 = 1",
    );
    let e = err(parse(&with("kind = \"weighted\"\nc = [1.0]")));
    expect(
        &e,
        FILE,
        "key 'c'",
        "c has 1 entry; the pair has 2 arms (one weight per arm)",
        "c = [c1, c2]",
    );
    let e = err(parse(&with("kind = \"weighted\"\nc = [-0.5, 1.5]")));
    expect(&e, FILE, "key 'c'", "negative or not finite", "c1, c2 >= 0");
    // Accepted: a zero share, and sums within 1e-9 of 1.
    let ok = parse(&with("kind = \"weighted\"\nc = [0.0, 1.0]")).expect("c_i = 0 allowed");
    assert_eq!(
        ok.distribution,
        Distribution::Weighted { c: vec![0.0, 1.0] }
    );
    assert!(parse(&with("kind = \"weighted\"\nc = [0.3, 0.7000000005]")).is_ok());
    assert!(parse(&with("kind = \"weighted\"\nc = [0.3, 0.700000002]")).is_err());
    for (k, want) in [
        ("master_slave", Distribution::MasterSlave),
        ("orthogonal", Distribution::Orthogonal),
        ("no_squeeze", Distribution::NoSqueeze),
    ] {
        let c = parse(&with(&format!("kind = \"{k}\""))).expect("valid kind");
        assert_eq!(c.distribution, want);
    }
}

#[test]
fn planar_home_base_pose_and_base_link() {
    let text = valid()
        .replace("name = \"t\"", "name = \"t\"\nplanar = true\nhome = [0.1, 0.2]")
        .replacen(
            "tip_link = \"tool0\"",
            "tip_link = \"tool0\"\nbase_link = \"base\"\nbase_pose = { xyz = [1.5, 0.0, 0.0], rpy = [0.0, 0.0, 1.5707963267948966] }",
            1,
        );
    let c = parse(&text).expect("valid");
    assert!(c.planar);
    assert_eq!(c.home, Some(vec![0.1, 0.2]));
    assert_eq!(c.arms[0].base_link.as_deref(), Some("base"));
    assert_eq!(c.arms[0].base_pose.xyz, [1.5, 0.0, 0.0]);
    assert_eq!(
        c.arms[0].base_pose.rot,
        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    );
    assert_eq!(c.arms[1].base_pose, Pose::IDENTITY);
}

#[test]
fn urdf_paths_that_do_not_exist() {
    let dir = dir_with(&[("real.urdf", &chain_urdf(6))]);
    let text = pair_toml("real.urdf", "").replacen(
        "urdf = \"real.urdf\"",
        "urdf = \"missing/arm.urdf\"",
        1,
    );
    let p = dir.path().join("pair.toml");
    let e = err(load_pair_str(&p, &text));
    let d = expect(
        &e,
        "pair.toml",
        "[[arm]] #1 key 'urdf'",
        "missing/arm.urdf' does not exist",
        "relative to the folder of pair.toml",
    );
    assert!(d.element.starts_with("4:1: "), "{d}");
    assert_eq!(e.0.len(), 1, "arm 2 is fine: {e}");
    // And with the real file both arms load, reading the URDF once.
    let pair = load_pair_str(&p, &pair_toml("real.urdf", "")).expect("loads");
    assert_eq!(pair.inputs, vec![p.clone(), dir.path().join("real.urdf")]);
    assert_eq!(pair.arms[1].urdf, dir.path().join("real.urdf"));
    // A missing pair.toml.
    let e = err(coopdyn_codegen::load_pair(&dir.path().join("nope.toml")));
    expect(&e, "nope.toml", "file", "cannot be read", "check the path");
}

#[test]
fn urdf_errors_surface_through_load_pair() {
    let broken = chain_urdf(6).replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1 abc\"/>");
    let dir = dir_with(&[("arm.urdf", &broken)]);
    let e = err(load_pair_str(
        &dir.path().join("pair.toml"),
        &pair_toml("arm.urdf", ""),
    ));
    expect(
        &e,
        "arm.urdf",
        "joint 'j1' <axis xyz=\"0 0 1 abc\">",
        "'abc' is not a number",
        "e.g. xyz=\"0 0 1\"",
    );
    // Six broken axes, each reported once although both arms use the file.
    assert_eq!(e.0.len(), 6, "{e}");
}

#[test]
fn edit_distance_counts_transpositions_once() {
    assert_eq!(edit_distance("bsae", "base"), 1);
    assert_eq!(edit_distance("tip_lnik", "tip_link"), 1);
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    assert_eq!(edit_distance("", "abc"), 3);
}
