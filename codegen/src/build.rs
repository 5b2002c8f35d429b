//! The build-script driver (`generated/build.rs` calls [`run_build_script`]) and the standalone
//! crate writer behind `coopdyn gen` ([`standalone`]).

pub mod standalone;

use crate::error::Errors;
use crate::model::Pair;
use std::path::{Path, PathBuf};

/// The environment variable naming extra pair.toml files, `:`-separated.
pub const PAIR_VAR: &str = "COOPDYN_PAIR";

/// pair.toml paths selected by the `pair-<name>` features (from `CARGO_FEATURE_PAIR_<NAME>`
/// variables, sorted by name) followed by those in `COOPDYN_PAIR`, in the order given.
pub fn selected_pairs(
    robots_dir: &Path,
    vars: impl Iterator<Item = (String, String)>,
    pair_var: Option<&str>,
) -> Vec<PathBuf> {
    let mut bundled: Vec<String> = vars
        .filter_map(|(k, _)| {
            k.strip_prefix("CARGO_FEATURE_PAIR_")
                .map(|n| n.to_ascii_lowercase())
        })
        .collect();
    bundled.sort();
    let mut paths: Vec<PathBuf> = bundled
        .iter()
        .map(|n| robots_dir.join(n).join("pair.toml"))
        .collect();
    if let Some(extra) = pair_var {
        paths.extend(
            extra
                .split(':')
                .filter(|s| !s.trim().is_empty())
                .map(|s| PathBuf::from(s.trim())),
        );
    }
    paths
}

/// The folder relative `COOPDYN_PAIR` paths are taken against: the workspace root, where a user
/// runs cargo — the parent of `generated/`, whose manifest dir (`manifest`) the build script is
/// given (cargo runs build scripts in the package's folder, not where it was started).
pub fn workspace_root(manifest: &Path) -> PathBuf {
    manifest
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| manifest.join(".."))
}

/// A `COOPDYN_PAIR` path as the build script opens it: a relative one against `root` (see
/// [`workspace_root`]), an absolute one as it is.
pub fn resolve_pair_path(root: &Path, path: &Path) -> PathBuf {
    if path.is_relative() {
        root.join(path)
    } else {
        path.to_path_buf()
    }
}

/// Loads every pair, collecting all problems; two pairs with one `name` is an error.
pub fn load_all(paths: &[PathBuf]) -> Result<Vec<Pair>, Errors> {
    let mut errors = Errors::default();
    let mut pairs: Vec<Pair> = Vec::new();
    for path in paths {
        match crate::chain::load_pair(path) {
            Ok(p) => {
                if let Some(first) = pairs.iter().find(|q| q.name == p.name) {
                    errors.push(
                        path.clone(),
                        "key 'name'",
                        format!("pair name '{}' is already used by {}", p.name, first.config_path.display()),
                        "give each pair a distinct `name`, or select only one of them (feature or COOPDYN_PAIR)",
                    );
                } else {
                    pairs.push(p);
                }
            }
            Err(e) => errors.0.extend(e.0),
        }
    }
    errors.into_result(pairs)
}

/// Writes `contents` to `path` unless it already holds exactly that (no needless rebuilds).
pub fn write_if_changed(path: &Path, contents: &str) -> std::io::Result<()> {
    if std::fs::read_to_string(path)
        .map(|old| old == contents)
        .unwrap_or(false)
    {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, contents)
}

/// Everything `generated/build.rs` does, for the process environment.
pub fn run_build_script() -> i32 {
    let vars: Vec<(String, String)> = std::env::vars().collect();
    run_build(&vars, &mut std::io::stdout(), &mut std::io::stderr())
}

/// The build script with its environment (`CARGO_MANIFEST_DIR`, `OUT_DIR`, `CARGO_FEATURE_*`,
/// `COOPDYN_PAIR`, whose relative paths are taken against [`workspace_root`]) and output streams
/// given: cargo instructions go to `out`, problems to `err`
/// as `error:` lines naming file, element and fix (no panic, no backtrace). Returns the exit code.
pub fn run_build(
    vars: &[(String, String)],
    out: &mut dyn std::io::Write,
    err: &mut dyn std::io::Write,
) -> i32 {
    let var = |k: &str| vars.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone());
    let _ = writeln!(out, "cargo::rerun-if-env-changed={PAIR_VAR}");
    let manifest = PathBuf::from(var("CARGO_MANIFEST_DIR").unwrap_or_else(|| ".".into()));
    let root = workspace_root(&manifest);
    let robots = root.join("robots");
    let Some(out_dir) = var("OUT_DIR").map(PathBuf::from) else {
        let _ = writeln!(err, "error: OUT_DIR is not set (run this through cargo)");
        return 1;
    };
    // Relative COOPDYN_PAIR paths are taken against the workspace root (the bundled ones are
    // absolute already); each is remembered as given, for the messages.
    let given = selected_pairs(&robots, vars.iter().cloned(), var(PAIR_VAR).as_deref());
    let relative: Vec<(PathBuf, &PathBuf)> = given
        .iter()
        .filter(|p| p.is_relative())
        .map(|p| (resolve_pair_path(&root, p), p))
        .collect();
    let paths: Vec<PathBuf> = given.iter().map(|p| resolve_pair_path(&root, p)).collect();
    for p in &paths {
        let _ = writeln!(out, "cargo::rerun-if-changed={}", p.display());
    }
    if paths.is_empty() {
        let _ = writeln!(
            err,
            "error: no pair selected (fix: enable a `pair-<name>` feature of coopdyn-generated, or set {PAIR_VAR}=/path/to/pair.toml)"
        );
        return 1;
    }
    let pairs = match load_all(&paths) {
        Ok(p) => p,
        Err(mut e) => {
            for d in &mut e.0 {
                if let Some((_, as_given)) = relative.iter().find(|(p, _)| *p == d.file)
                    && d.element == "file"
                {
                    d.fix = format!(
                        "{}; {PAIR_VAR}'s relative path '{}' is taken against the workspace root {}",
                        d.fix,
                        as_given.display(),
                        root.display()
                    );
                }
            }
            for d in &e.0 {
                let _ = writeln!(err, "error: {d}");
            }
            return 1;
        }
    };
    for pair in &pairs {
        for input in &pair.inputs {
            let _ = writeln!(out, "cargo::rerun-if-changed={}", input.display());
        }
    }
    let generated = crate::emit::generate(&pairs);
    let target = out_dir.join("pairs.rs");
    if let Err(e) = write_if_changed(&target, &generated.source) {
        let _ = writeln!(err, "error: cannot write {}: {e}", target.display());
        return 1;
    }
    0
}
