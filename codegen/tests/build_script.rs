//! The build-script driver: pair selection by features and COOPDYN_PAIR, errors reported as
//! `error:` lines with a non-zero exit (never a panic), duplicate names refused.

use coopdyn_codegen::build::{run_build, selected_pairs};
use std::path::{Path, PathBuf};

fn manifest() -> String {
    // Stands in for generated/'s manifest dir: robots/ is its sibling.
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("generated")
        .display()
        .to_string()
}

fn run(vars: &[(&str, &str)]) -> (i32, String, String) {
    let vars: Vec<(String, String)> = vars
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = run_build(&vars, &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

#[test]
fn features_and_the_variable_select_pairs_in_a_stable_order() {
    let vars = vec![
        ("CARGO_FEATURE_PAIR_UR5_PAIR".to_string(), "1".to_string()),
        ("CARGO_FEATURE_PAIR_DUAL_PANDA".to_string(), "1".to_string()),
        ("CARGO_FEATURE_STD".to_string(), "1".to_string()),
    ];
    let p = selected_pairs(
        Path::new("/r"),
        vars.into_iter(),
        Some("/a/x.toml: /b/y.toml"),
    );
    let want: Vec<PathBuf> = [
        "/r/dual_panda/pair.toml",
        "/r/ur5_pair/pair.toml",
        "/a/x.toml",
        "/b/y.toml",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    assert_eq!(p, want);
}

#[test]
fn a_bad_pair_stops_the_build_with_error_lines_and_a_non_zero_exit() {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("pair.toml");
    std::fs::write(&toml, "name = \"x\"\nmystery = 1\n").unwrap();
    let out_dir = dir.path().join("out");
    let (code, out, err) = run(&[
        ("CARGO_MANIFEST_DIR", &manifest()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("COOPDYN_PAIR", toml.to_str().unwrap()),
    ]);
    assert_eq!(code, 1);
    assert!(
        out.contains("cargo::rerun-if-env-changed=COOPDYN_PAIR"),
        "{out}"
    );
    assert!(err.lines().all(|l| l.starts_with("error: ")), "{err}");
    assert!(
        err.contains("pair.toml") && err.contains("mystery") && err.contains("unknown key"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out_dir.join("pairs.rs").exists());
}

#[test]
fn no_selected_pair_is_an_error_that_says_how_to_select_one() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = run(&[
        ("CARGO_MANIFEST_DIR", &manifest()),
        ("OUT_DIR", dir.path().to_str().unwrap()),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("no pair selected") && err.contains("COOPDYN_PAIR"),
        "{err}"
    );
}

#[test]
fn two_pairs_with_one_name_are_refused_and_a_good_pair_generates() {
    let robots = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("robots")
        .join("ur5_pair")
        .join("pair.toml");
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let both = format!("{}:{}", robots.display(), robots.display());
    let (code, _, err) = run(&[
        ("CARGO_MANIFEST_DIR", &manifest()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("COOPDYN_PAIR", &both),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("already used"), "{err}");
    let (code, out, err) = run(&[
        ("CARGO_MANIFEST_DIR", &manifest()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("CARGO_FEATURE_PAIR_UR5_PAIR", "1"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("ur5.urdf"),
        "rerun-if-changed for the URDF: {out}"
    );
    let first = std::fs::read(out_dir.join("pairs.rs")).unwrap();
    let mtime = std::fs::metadata(out_dir.join("pairs.rs"))
        .unwrap()
        .modified()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    let (code, _, _) = run(&[
        ("CARGO_MANIFEST_DIR", &manifest()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("CARGO_FEATURE_PAIR_UR5_PAIR", "1"),
    ]);
    assert_eq!(code, 0);
    assert_eq!(first, std::fs::read(out_dir.join("pairs.rs")).unwrap());
    assert_eq!(
        mtime,
        std::fs::metadata(out_dir.join("pairs.rs"))
            .unwrap()
            .modified()
            .unwrap(),
        "unchanged output is not rewritten"
    );
}

/// A folder holding a copy of the planar pair as `name` (pair.toml and its URDF).
fn user_pair(dir: &Path, name: &str) {
    let robots = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("robots")
        .join("planar_pair");
    std::fs::create_dir_all(dir).unwrap();
    std::fs::copy(robots.join("planar3.urdf"), dir.join("planar3.urdf")).unwrap();
    let toml = std::fs::read_to_string(robots.join("pair.toml")).unwrap();
    let toml = toml.replace("name = \"planar_pair\"", &format!("name = \"{name}\""));
    assert!(toml.contains(name));
    std::fs::write(dir.join("pair.toml"), toml).unwrap();
}

/// Issue 15: `COOPDYN_PAIR=../mine/pair.toml cargo build` from the workspace root reads the file
/// next to the workspace, not next to `generated/` (where cargo runs the build script).
#[test]
fn a_relative_pair_path_is_taken_against_the_workspace_root() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("ws");
    let generated = root.join("generated");
    std::fs::create_dir_all(&generated).unwrap();
    user_pair(&dir.path().join("mine"), "mine");
    let out_dir = dir.path().join("out");
    let (code, out, err) = run(&[
        ("CARGO_MANIFEST_DIR", generated.to_str().unwrap()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("COOPDYN_PAIR", "../mine/pair.toml"),
    ]);
    assert_eq!(code, 0, "{err}");
    let resolved = root.join("../mine/pair.toml");
    assert!(
        out.contains(&format!("cargo::rerun-if-changed={}", resolved.display())),
        "rerun-if-changed names the resolved path: {out}"
    );
    assert!(
        out.contains(&format!(
            "cargo::rerun-if-changed={}",
            root.join("../mine/planar3.urdf").display()
        )),
        "{out}"
    );
    let pairs = std::fs::read_to_string(out_dir.join("pairs.rs")).unwrap();
    assert!(pairs.contains("pub mod mine"), "the pair is generated");
    // Absolute paths are unchanged, and mix with relative ones.
    user_pair(&dir.path().join("other"), "other");
    let both = format!(
        "{}:mine/pair.toml",
        dir.path().join("other").join("pair.toml").display()
    );
    std::fs::rename(dir.path().join("mine"), root.join("mine")).unwrap();
    let (code, _, err) = run(&[
        ("CARGO_MANIFEST_DIR", generated.to_str().unwrap()),
        ("OUT_DIR", out_dir.to_str().unwrap()),
        ("COOPDYN_PAIR", &both),
    ]);
    assert_eq!(code, 0, "{err}");
    let pairs = std::fs::read_to_string(out_dir.join("pairs.rs")).unwrap();
    assert!(pairs.contains("pub mod other") && pairs.contains("pub mod mine"));
}

#[test]
fn a_relative_pair_path_that_is_missing_names_the_folder_it_was_taken_against() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("ws");
    let generated = root.join("generated");
    std::fs::create_dir_all(&generated).unwrap();
    let (code, _, err) = run(&[
        ("CARGO_MANIFEST_DIR", generated.to_str().unwrap()),
        ("OUT_DIR", dir.path().join("out").to_str().unwrap()),
        ("COOPDYN_PAIR", "../mine/pair.toml"),
    ]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert_eq!(
        lines[0],
        format!(
            "error: {}: file: cannot be read: No such file or directory (os error 2) (fix: check \
             the path to pair.toml; COOPDYN_PAIR's relative path '../mine/pair.toml' is taken \
             against the workspace root {})",
            root.join("../mine/pair.toml").display(),
            root.display()
        )
    );
    // An absolute path that is missing keeps the message it had.
    let missing = dir.path().join("nope.toml");
    let (code, _, err) = run(&[
        ("CARGO_MANIFEST_DIR", generated.to_str().unwrap()),
        ("OUT_DIR", dir.path().join("out").to_str().unwrap()),
        ("COOPDYN_PAIR", missing.to_str().unwrap()),
    ]);
    assert_eq!(code, 1);
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {}: file: cannot be read: No such file or directory (os error 2) (fix: check the path to pair.toml)",
            missing.display()
        )
    );
}
