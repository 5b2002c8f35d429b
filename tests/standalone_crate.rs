//! Issue 15: `coopdyn gen PAIR.toml --out DIR` writes a crate that builds where it is written,
//! with nothing but the toolchain and crates.io. For each bundled pair in
//! `COOPDYN_STANDALONE_PAIRS` (comma-separated names or `all`; default `ur5_pair`; each must be
//! compiled in): generate it into a fresh temporary folder, then there `cargo build --release`,
//! `cargo test --release` (its tests and its README's example), `cargo doc` with
//! `RUSTDOCFLAGS=-D warnings` (every arm kernel's page shows its equation and operation count),
//! and `cargo run --release --example tick`, whose torques must be those of the same ticks in
//! this workspace's build, bit for bit (the example and this test run one shared text,
//! `codegen/templates/tick_report.rs`). `COOPDYN_STANDALONE_STD=1` also builds the crate's `std`
//! feature (the copied coopdyn-tools).
//!
//! Needs network access to crates.io and minutes, so it is ignored by default; `.ci/run` runs it:
//! `cargo test --release --features all-pairs --test standalone_crate -- --ignored --nocapture`.
//! The nested builds share one target folder under this build's `CARGO_TARGET_TMPDIR` (the
//! dependencies are compiled once), the generated crates do not.

#[macro_use]
mod support;

mod report {
    include!("../codegen/templates/tick_report.rs");
}

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

/// The two ticks of bundled pair `name` in this build, or `None` when it is not compiled in.
fn workspace_ticks(name: &str) -> Option<String> {
    macro_rules! pair {
        ($feature:literal, $pair:ident) => {
            #[cfg(feature = $feature)]
            if name == stringify!($pair) {
                use coopdyn_generated::$pair as g;
                return Some(report::tick_report::<
                    g::Kernels,
                    { support::task_dim(&g::MODEL) },
                    { g::DOFS.len() },
                >());
            }
        };
    }
    bundled_pairs!(pair);
    // The pairs on a moving base: their crates' example runs the fixed layer's ticks (the base
    // held still) too.
    pair!("pair-swain_morris", swain_morris);
    pair!("pair-planar_tri_base", planar_tri_base);
    pair!("pair-space_ur5", space_ur5);
    pair!("pair-space_tri", space_tri);
    pair!("pair-space_ur5_panda", space_ur5_panda);
    None
}

/// `cargo ARGS` in `dir`, with this test's cargo and none of the variables cargo set for this
/// test (the package, its target folder); the nested builds use `target`.
fn cargo(dir: &Path, target: &Path, args: &[&str], envs: &[(&str, &str)]) -> Output {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    let keep = [
        "CARGO_HOME",
        "CARGO_NET_",
        "CARGO_HTTP_",
        "CARGO_REGISTRIES_",
        "CARGO_REGISTRY_",
        "CARGO_TERM_",
    ];
    for (k, _) in std::env::vars() {
        if (k.starts_with("CARGO_") && !keep.iter().any(|p| k.starts_with(p)))
            || k.starts_with("RUSTDOC")
            || k == "COOPDYN_PAIR"
        {
            c.env_remove(&k);
        }
    }
    c.env("CARGO_TARGET_DIR", target)
        .envs(envs.iter().copied())
        .args(args)
        .current_dir(dir);
    let t = Instant::now();
    let out = c.output().expect("run cargo");
    eprintln!(
        "  cargo {}: {:.1} s",
        args.join(" "),
        t.elapsed().as_secs_f64()
    );
    assert!(
        out.status.success(),
        "cargo {args:?} in {}:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn check_pair(name: &str, target: &Path) {
    let want = workspace_ticks(name)
        .unwrap_or_else(|| panic!("pair {name} is not compiled in (--features all-pairs)"));
    let ws = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir =
        std::env::temp_dir().join(format!("coopdyn-standalone-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("{name}: coopdyn gen into {}", dir.display());
    let out = Command::new(env!("CARGO_BIN_EXE_coopdyn"))
        .arg("gen")
        .arg(ws.join("robots").join(name).join("pair.toml"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    cargo(&dir, target, &["build", "--release"], &[]);
    let tests = cargo(&dir, target, &["test", "--release"], &[]);
    let text = String::from_utf8_lossy(&tests.stdout);
    assert!(
        text.contains("test one_tick_at_home ... ok") && text.contains("README.md - (line"),
        "the crate's tests and its README's example ran:\n{text}"
    );
    let ticks = cargo(
        &dir,
        target,
        &["run", "--release", "--example", "tick"],
        &[],
    );
    let got = String::from_utf8(ticks.stdout).unwrap();
    assert_eq!(
        got, want,
        "{name}: the standalone crate's ticks differ from the workspace's"
    );
    cargo(
        &dir,
        target,
        &["doc", "--no-deps"],
        &[("RUSTDOCFLAGS", "-D warnings")],
    );
    check_kernel_pages(
        &target
            .join("doc")
            .join(format!("{name}_kernels"))
            .join(name),
    );
    if std::env::var("COOPDYN_STANDALONE_STD").is_ok_and(|v| v == "1") {
        cargo(
            &dir,
            target,
            &["build", "--release", "--features", "std"],
            &[],
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every kernel's rustdoc page (each `fn.*.html` of the arm, chain and object modules) shows its
/// operation count, and the dynamics kernels their equation.
fn check_kernel_pages(module: &Path) {
    let mut pages = 0;
    for entry in std::fs::read_dir(module).unwrap_or_else(|e| panic!("{}: {e}", module.display())) {
        let dir = entry.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        if !dir.is_dir()
            || !["arm", "chain", "object"]
                .iter()
                .any(|p| name.starts_with(p))
        {
            continue;
        }
        for page in std::fs::read_dir(&dir).unwrap() {
            let page = page.unwrap().path();
            let file = page.file_name().unwrap().to_string_lossy().into_owned();
            if !(file.starts_with("fn.") && file.ends_with(".html")) {
                continue;
            }
            let html = std::fs::read_to_string(&page).unwrap();
            assert!(
                html.contains("Operation count"),
                "{}: no operation count",
                page.display()
            );
            if ["fn.mass_matrix.html", "fn.bias.html"].contains(&file.as_str()) {
                assert!(html.contains("U eq. 2"), "{}: no equation", page.display());
            }
            pages += 1;
        }
    }
    assert!(pages >= 20, "{}: {pages} kernel pages", module.display());
}

#[test]
#[ignore = "builds generated crates from crates.io (network, minutes): run by .ci/run"]
fn a_generated_crate_builds_tests_and_ticks_as_the_workspace() {
    let target = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("standalone-target");
    let pairs = std::env::var("COOPDYN_STANDALONE_PAIRS").unwrap_or_else(|_| "ur5_pair".into());
    let names: Vec<String> = if pairs == "all" {
        coopdyn_generated::PAIRS
            .iter()
            .map(|p| p.model().name.to_string())
            .collect()
    } else {
        pairs.split(',').map(|s| s.trim().to_string()).collect()
    };
    for name in &names {
        let t = Instant::now();
        check_pair(name, &target);
        eprintln!("{name}: ok in {:.1} s", t.elapsed().as_secs_f64());
    }
}
