//! `coopdyn gen PAIR.toml --out DIR`: one pair's kernels as a standalone crate
//! (`coopdyn_codegen::build::standalone`), with copies of the runtime and tools sources this
//! binary was built with (embedded below), unless `--runtime-dep` names published ones.

use coopdyn_codegen::build::standalone::{RuntimeSource, SourceCrate, Standalone};
use std::path::Path;

/// `(path, contents)` of the files of the workspace crate in folder `$dir`.
macro_rules! sources {
    ($dir:literal: $($file:literal),* $(,)?) => {
        &[$((
            $file,
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/", $dir, "/", $file)),
        )),*]
    };
}

/// The runtime's sources (every file of `runtime/`; a test checks the list is complete).
const RUNTIME_FILES: &[(&str, &str)] = sources!("runtime":
    "Cargo.toml",
    "src/arm.rs",
    "src/arm/jacobian_rate.rs",
    "src/closed_chain/arm_set.rs",
    "src/closed_chain/arm_state.rs",
    "src/closed_chain/bounds.rs",
    "src/closed_chain/control.rs",
    "src/closed_chain/distribution.rs",
    "src/closed_chain/dynamics.rs",
    "src/closed_chain/flat.rs",
    "src/closed_chain/impedance.rs",
    "src/closed_chain/linalg.rs",
    "src/closed_chain/linalg/lu.rs",
    "src/closed_chain/linalg/null_lu.rs",
    "src/closed_chain/matrices.rs",
    "src/closed_chain/mod.rs",
    "src/closed_chain/moving_base/control.rs",
    "src/closed_chain/moving_base/frames.rs",
    "src/closed_chain/moving_base/matrices.rs",
    "src/closed_chain/moving_base/mod.rs",
    "src/closed_chain/moving_base/state.rs",
    "src/closed_chain/moving_base/tracking.rs",
    "src/closed_chain/object.rs",
    "src/closed_chain/state.rs",
    "src/closed_chain/status.rs",
    "src/closed_chain/tick.rs",
    "src/closed_chain/tracking.rs",
    "src/formation.rs",
    "src/kernels.rs",
    "src/lanes/mod.rs",
    "src/lanes/trig.rs",
    "src/lib.rs",
    "src/model.rs",
);

/// The tools' sources (every file of `tools/` but its tests; a test checks the list).
const TOOLS_FILES: &[(&str, &str)] = sources!("tools":
    "Cargo.toml",
    "src/checks.rs",
    "src/dense.rs",
    "src/lib.rs",
    "src/reference/closure.rs",
    "src/reference/crba.rs",
    "src/reference/de_pascali.rs",
    "src/reference/distribution.rs",
    "src/reference/jacobian.rs",
    "src/reference/kinematics.rs",
    "src/reference/kkt.rs",
    "src/reference/mod.rs",
    "src/reference/moving_base/closed.rs",
    "src/reference/moving_base/mod.rs",
    "src/reference/moving_base/spatial.rs",
    "src/reference/moving_base/state.rs",
    "src/reference/moving_base/tree.rs",
    "src/reference/rnea.rs",
    "src/reference/util.rs",
    "src/registry.rs",
    "src/registry/moving.rs",
    "src/registry/timing.rs",
    "src/registry/timing/inputs.rs",
    "src/registry/timing/moving.rs",
    "src/sim/de_pascali.rs",
    "src/sim/mod.rs",
    "src/sim/moving.rs",
    "src/sim/moving_run.rs",
    "src/sim/plant.rs",
    "src/sim/projection.rs",
    "src/sim/run.rs",
    "src/sim/trajectory.rs",
);

/// The workspace's Cargo.toml (versions of the shared dependencies, edition, rust-version).
const WORKSPACE_MANIFEST: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));

fn source_crate(
    name: &'static str,
    files: &'static [(&'static str, &'static str)],
) -> SourceCrate<'static> {
    SourceCrate {
        name,
        manifest: files
            .iter()
            .find(|(p, _)| *p == "Cargo.toml")
            .map(|(_, t)| *t)
            .unwrap_or_default(),
        files,
    }
}

/// Where the crate's runtime comes from: the embedded copies, or `--runtime-dep` (and
/// `--tools-dep` for the `std` feature).
pub fn runtime_source<'a>(
    runtime_dep: Option<&'a str>,
    tools_dep: Option<&'a str>,
) -> Result<RuntimeSource<'a>, String> {
    match (runtime_dep, tools_dep) {
        (None, None) => Ok(RuntimeSource::Vendored {
            runtime: source_crate("coopdyn-runtime", RUNTIME_FILES),
            tools: source_crate("coopdyn-tools", TOOLS_FILES),
        }),
        (Some(runtime), tools) => Ok(RuntimeSource::Dependency { runtime, tools }),
        (None, Some(_)) => Err(
            "--tools-dep needs --runtime-dep (the copied tools depend on the copied runtime)"
                .into(),
        ),
    }
}

pub fn run(
    config: &Path,
    out: Option<&Path>,
    emit_model: bool,
    runtime_dep: Option<&str>,
    tools_dep: Option<&str>,
) -> Result<(), String> {
    let runtime = runtime_source(runtime_dep, tools_dep)?;
    // Each diagnostic line reads `error: ...`; main prefixes the first one itself.
    let pair = coopdyn_codegen::load_pair(config).map_err(|e| {
        let s = e.to_string();
        s.strip_prefix("error: ").map(str::to_string).unwrap_or(s)
    })?;
    if emit_model {
        print!("{}", coopdyn_codegen::emit::describe::model_dump(&pair));
    }
    match out {
        Some(dir) => {
            let how = Standalone {
                workspace_manifest: WORKSPACE_MANIFEST,
                runtime,
                generator: env!("CARGO_PKG_VERSION"),
            };
            coopdyn_codegen::build::standalone::write_standalone_crate(&pair, dir, &how)
                .map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
            println!(
                "wrote crate {} for pair '{}' to {}",
                coopdyn_codegen::build::standalone::crate_name(&pair.name),
                pair.name,
                dir.display()
            );
            Ok(())
        }
        None if emit_model => Ok(()),
        None => Err("nothing to do: give --out DIR (and/or --emit-model)".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::{RUNTIME_FILES, TOOLS_FILES};
    use std::path::Path;

    fn files_under(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                files_under(root, &path, out);
            } else {
                let rel = path.strip_prefix(root).unwrap();
                out.push(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }

    /// Every source file of `runtime/` and `tools/` (but the tools' tests) is copied into the
    /// crates `coopdyn gen` writes: a file added there must be added to the lists above.
    #[test]
    fn the_copied_sources_are_every_source_file() {
        let ws = Path::new(env!("CARGO_MANIFEST_DIR"));
        for (dir, list) in [("runtime", RUNTIME_FILES), ("tools", TOOLS_FILES)] {
            let root = ws.join(dir);
            let mut on_disk = vec!["Cargo.toml".to_string()];
            files_under(&root, &root.join("src"), &mut on_disk);
            on_disk.sort();
            let mut listed: Vec<String> = list.iter().map(|(p, _)| p.to_string()).collect();
            listed.sort();
            assert_eq!(
                listed, on_disk,
                "src/cli/gen_crate.rs: the files of {dir}/ to copy"
            );
        }
    }
}
