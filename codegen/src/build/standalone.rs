//! The crate `coopdyn gen PAIR.toml --out DIR` writes: one pair's kernels as a `#![no_std]`
//! library that builds where it is written, with nothing but the Rust toolchain and crates.io.
//!
//! ```text
//! DIR/Cargo.toml          [package], its own [workspace], the `std` feature, the dependencies
//! DIR/README.md           pair, inputs hash, generator version, how to regenerate, the API; also
//!                         the crate's documentation (its example is a doc test)
//! DIR/src/lib.rs          the generated module of the pair
//! DIR/tests/kernels.rs    one tick at the pair's home pose, the kernels' symmetries
//! DIR/examples/tick.rs    one control tick and one tracking tick at home, bit for bit
//! DIR/vendor/coopdyn-runtime, DIR/vendor/coopdyn-tools
//!                         the sources of the runtime (and, for `std`, the tools) the generator
//!                         was built with, when they are vendored (the default)
//! ```
//!
//! The runtime is copied, not referred to by path: the generated code and the runtime it plugs
//! into must match exactly, and a copy is checked in with the kernels, builds on another machine,
//! in CI and for a firmware target, and does not change when the coopdyn checkout does.

mod code;
mod manifest;
mod readme;

pub use code::TICK_REPORT;

use crate::model::Pair;
use std::path::{Path, PathBuf};
use toml::Table;

/// The source files of one crate to copy into the generated crate's `vendor/` folder.
#[derive(Clone, Copy, Debug)]
pub struct SourceCrate<'a> {
    /// The package name (and the folder under `vendor/`), e.g. `coopdyn-runtime`.
    pub name: &'a str,
    /// Its Cargo.toml as in the coopdyn workspace (`workspace = true` entries are resolved).
    pub manifest: &'a str,
    /// `(path in the crate, contents)`, e.g. `("src/lib.rs", …)`.
    pub files: &'a [(&'a str, &'a str)],
}

/// Where the generated crate's `coopdyn-runtime` (and, for its `std` feature, `coopdyn-tools`)
/// come from.
#[derive(Clone, Copy, Debug)]
pub enum RuntimeSource<'a> {
    /// Copies of `coopdyn-runtime` and `coopdyn-tools` written under `vendor/`: the crate is
    /// self-contained.
    Vendored {
        runtime: SourceCrate<'a>,
        tools: SourceCrate<'a>,
    },
    /// Dependency specifications (`--runtime-dep`, `--tools-dep`), for users who publish the
    /// crates themselves, e.g. `{ version = "0.1", registry = "ours" }`. Without `tools` the crate
    /// has no `std` feature (the items it gates are left out).
    Dependency {
        runtime: &'a str,
        tools: Option<&'a str>,
    },
}

/// What [`write_standalone_crate`] needs besides the pair.
#[derive(Clone, Copy, Debug)]
pub struct Standalone<'a> {
    /// The coopdyn workspace's Cargo.toml: `[workspace.package]` (edition, rust-version, license)
    /// and `[workspace.dependencies]` (the versions of nalgebra and libm) are taken from it.
    pub workspace_manifest: &'a str,
    pub runtime: RuntimeSource<'a>,
    /// The `coopdyn` version that writes the crate (for the README).
    pub generator: &'a str,
}

/// The generated crate's package name for pair `name`: `ur5_pair` → `ur5-pair-kernels` (library
/// `ur5_pair_kernels`).
pub fn crate_name(name: &str) -> String {
    format!("{}-kernels", name.replace('_', "-"))
}

fn invalid(message: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

/// Writes `pair` as a standalone crate into `out` (see the module documentation). Files that
/// already hold what would be written are not touched (no needless rebuilds); files under
/// `vendor/<crate>/` that are no longer part of the copy are removed.
pub fn write_standalone_crate(pair: &Pair, out: &Path, how: &Standalone) -> std::io::Result<()> {
    let ws: Table = how
        .workspace_manifest
        .parse()
        .map_err(|e| invalid(format!("the workspace Cargo.toml: {e}")))?;
    let generated = crate::emit::generate(std::slice::from_ref(pair));
    let info = Info::new(pair, how);
    let mut files: Vec<(PathBuf, String)> = vec![
        (
            "Cargo.toml".into(),
            manifest::manifest(&info, &ws, &how.runtime)?,
        ),
        (
            "README.md".into(),
            readme::readme(&info, &generated, &how.runtime),
        ),
        ("src/lib.rs".into(), code::lib(&info, &generated)),
        ("tests/kernels.rs".into(), code::kernel_tests(&info)),
        ("examples/tick.rs".into(), code::tick_example(&info)),
        (".gitignore".into(), "/target\n".into()),
    ];
    let mut vendored = Vec::new();
    if let RuntimeSource::Vendored { runtime, tools } = how.runtime {
        for c in [runtime, tools] {
            let dir = Path::new("vendor").join(c.name);
            files.push((
                dir.join("Cargo.toml"),
                manifest::vendored_manifest(&ws, &c)?,
            ));
            for (path, text) in c.files {
                if *path != "Cargo.toml" {
                    files.push((dir.join(path), (*text).to_string()));
                }
            }
            vendored.push(dir);
        }
    }
    for (path, text) in &files {
        super::write_if_changed(&out.join(path), text)?;
    }
    for dir in vendored {
        remove_stale(&out.join(&dir), &files, out)?;
    }
    Ok(())
}

/// Removes the files under `dir` (the copy of one crate inside `out`) that `files` does not list.
fn remove_stale(dir: &Path, files: &[(PathBuf, String)], out: &Path) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            remove_stale(&path, files, out)?;
            if std::fs::read_dir(&path)?.next().is_none() {
                std::fs::remove_dir(&path)?;
            }
        } else if !files.iter().any(|(p, _)| out.join(p) == path) {
            std::fs::remove_file(&path)?;
        }
    }
    Ok(())
}

/// What the crate's files say about the pair.
struct Info<'a> {
    pair: &'a Pair,
    /// Package and library names, the pair's module.
    package: String,
    lib: String,
    module: String,
    dofs: Vec<usize>,
    total: usize,
    task: usize,
    eps: usize,
    hash: u64,
    generator: &'a str,
}

impl<'a> Info<'a> {
    fn new(pair: &'a Pair, how: &Standalone<'a>) -> Self {
        let package = crate_name(&pair.name);
        let dofs: Vec<usize> = pair.arms.iter().map(|a| a.joints.len()).collect();
        let total = dofs.iter().sum();
        let task = pair.task_dim();
        Info {
            pair,
            lib: package.replace('-', "_"),
            package,
            module: crate::emit::ident::snake(&pair.name).to_string(),
            eps: task * (dofs.len() - 1),
            dofs,
            total,
            task,
            hash: crate::emit::input_hash(pair),
            generator: how.generator,
        }
    }

    fn file_names(&self) -> Vec<String> {
        self.pair
            .inputs
            .iter()
            .map(|p| {
                p.file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default()
            })
            .collect()
    }

    fn distribution(&self) -> &'static str {
        match self.pair.distribution {
            crate::model::Distribution::MasterSlave => "master_slave",
            crate::model::Distribution::Weighted { .. } => "weighted",
            crate::model::Distribution::Orthogonal => "orthogonal",
            crate::model::Distribution::NoSqueeze => "no_squeeze",
        }
    }
}
