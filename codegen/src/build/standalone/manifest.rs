//! The generated crate's Cargo.toml, and those of the vendored copies of the runtime and the
//! tools (their `workspace = true` entries resolved against the coopdyn workspace's manifest).

use super::{Info, RuntimeSource, SourceCrate, invalid};
use toml::{Table, Value};

/// `key = value` for a TOML value written inline (tables as `{ k = v, … }`, `version` first).
fn inline(v: &Value) -> String {
    match v {
        Value::Table(t) if t.len() == 1 && t.get("version").is_some_and(Value::is_str) => {
            inline(&t["version"])
        }
        Value::Table(t) => {
            let order = [
                "version",
                "path",
                "default-features",
                "features",
                "optional",
            ];
            let mut keys: Vec<&String> = t.keys().collect();
            keys.sort_by_key(|k| order.iter().position(|o| o == k).unwrap_or(order.len()));
            let items: Vec<String> = keys
                .iter()
                .map(|k| format!("{k} = {}", inline(&t[k.as_str()])))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(inline).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// `[workspace.dependencies]` entry `name` of the coopdyn workspace, as a table.
fn workspace_dependency(ws: &Table, name: &str) -> std::io::Result<Table> {
    let dep = ws
        .get("workspace")
        .and_then(|w| w.get("dependencies"))
        .and_then(|d| d.get(name))
        .ok_or_else(|| {
            invalid(format!(
                "the workspace Cargo.toml has no dependency '{name}'"
            ))
        })?;
    Ok(match dep {
        Value::String(v) => Table::from_iter([("version".to_string(), Value::String(v.clone()))]),
        Value::Table(t) => t.clone(),
        other => return Err(invalid(format!("dependency '{name}': {other}"))),
    })
}

/// `[workspace.package]` key `key` of the coopdyn workspace.
fn workspace_package<'t>(ws: &'t Table, key: &str) -> Option<&'t Value> {
    ws.get("workspace")
        .and_then(|w| w.get("package"))
        .and_then(|p| p.get(key))
}

/// The Cargo.toml of a vendored crate: its own, with `x.workspace = true` taken from the coopdyn
/// workspace, the coopdyn crates it depends on as `path = "../<name>"` (they are vendored next to
/// it), its dev-dependencies left out (its tests are not copied).
pub(super) fn vendored_manifest(ws: &Table, c: &SourceCrate) -> std::io::Result<String> {
    let own: Table = c
        .manifest
        .parse()
        .map_err(|e| invalid(format!("{}'s Cargo.toml: {e}", c.name)))?;
    let mut text = format!(
        "# Copied by coopdyn gen from the {} sources the generator was built with. Do not edit:\n\
         # regenerate the crate instead.\n[package]\n",
        c.name
    );
    let package = own
        .get("package")
        .and_then(Value::as_table)
        .ok_or_else(|| invalid(format!("{}'s Cargo.toml has no [package]", c.name)))?;
    // The usual order: name and version first.
    let first = [
        "name",
        "version",
        "edition",
        "rust-version",
        "license",
        "description",
    ];
    let mut keys: Vec<&String> = package.keys().collect();
    keys.sort_by_key(|k| first.iter().position(|f| f == k).unwrap_or(first.len()));
    for key in keys {
        let value = &package[key.as_str()];
        let inherited = value
            .as_table()
            .and_then(|t| t.get("workspace"))
            .and_then(Value::as_bool)
            == Some(true);
        let value = if inherited {
            workspace_package(ws, key)
                .ok_or_else(|| invalid(format!("{}: the workspace has no package.{key}", c.name)))?
        } else {
            value
        };
        text.push_str(&format!("{key} = {}\n", inline(value)));
    }
    if let Some(features) = own.get("features").and_then(Value::as_table) {
        text.push_str("\n[features]\n");
        for (k, v) in features {
            text.push_str(&format!("{k} = {}\n", inline(v)));
        }
    }
    text.push_str("\n[dependencies]\n");
    if let Some(deps) = own.get("dependencies").and_then(Value::as_table) {
        for (name, spec) in deps {
            let resolved = resolve_dependency(ws, name, spec)?;
            text.push_str(&format!("{name} = {}\n", inline(&Value::Table(resolved))));
        }
    }
    Ok(text)
}

/// A dependency of a vendored crate: `{ workspace = true, … }` merged into the workspace's entry
/// (features added, `optional` kept); a coopdyn crate becomes `path = "../<name>"`.
fn resolve_dependency(ws: &Table, name: &str, spec: &Value) -> std::io::Result<Table> {
    let own = match spec {
        Value::String(v) => {
            return Ok(Table::from_iter([(
                "version".to_string(),
                Value::String(v.clone()),
            )]));
        }
        Value::Table(t) => t,
        other => return Err(invalid(format!("dependency '{name}': {other}"))),
    };
    if own.get("workspace").and_then(Value::as_bool) != Some(true) {
        return Ok(own.clone());
    }
    let mut dep = workspace_dependency(ws, name)?;
    if dep.contains_key("path") {
        dep = Table::from_iter([("path".to_string(), Value::String(format!("../{name}")))]);
    }
    for (k, v) in own {
        match k.as_str() {
            "workspace" => {}
            "features" => {
                let mut all: Vec<Value> = dep
                    .get("features")
                    .and_then(Value::as_array)
                    .cloned()
                    .unwrap_or_default();
                for f in v.as_array().into_iter().flatten() {
                    if !all.contains(f) {
                        all.push(f.clone());
                    }
                }
                dep.insert("features".into(), Value::Array(all));
            }
            _ => {
                dep.insert(k.clone(), v.clone());
            }
        }
    }
    Ok(dep)
}

/// The crate's Cargo.toml.
pub(super) fn manifest(
    info: &Info,
    ws: &Table,
    runtime: &RuntimeSource,
) -> std::io::Result<String> {
    let pair = info.pair;
    let (runtime_dep, tools_dep) = match runtime {
        RuntimeSource::Vendored { .. } => (
            "{ path = \"vendor/coopdyn-runtime\" }".to_string(),
            Some("{ path = \"vendor/coopdyn-tools\", optional = true }".to_string()),
        ),
        RuntimeSource::Dependency { runtime, tools } => (
            runtime.to_string(),
            tools.map(|t| {
                let t = t.trim();
                match t.strip_suffix('}') {
                    Some(open) if t.starts_with('{') => {
                        format!("{}, optional = true }}", open.trim_end())
                    }
                    _ => format!("{{ version = {t}, optional = true }}"),
                }
            }),
        ),
    };
    let field = |key: &str| {
        workspace_package(ws, key)
            .map(|v| format!("{key} = {}\n", inline(v)))
            .unwrap_or_default()
    };
    let mut text = format!(
        "# @generated by coopdyn {gen} (`coopdyn gen`) from {cfg} (inputs hash {hash:016x}).\n\
         # Do not edit: change pair.toml or the URDFs and regenerate (see README.md).\n\
         [package]\n\
         name = \"{package}\"\n\
         version = \"0.1.0\"\n\
         {edition}{rust}description = \"coopdyn kernels for the pair `{name}`, generated\"\n\
         readme = \"README.md\"\n\
         \n\
         # Its own workspace: the crate builds where it is written, also inside another workspace's\n\
         # folder (to make it a member of yours instead, delete this table; see README.md).\n\
         [workspace]\n",
        gen = info.generator,
        cfg = pair.config_path.display(),
        hash = info.hash,
        package = info.package,
        edition = field("edition"),
        rust = field("rust-version"),
        name = pair.name,
    );
    text.push_str("\n[features]\n");
    match &tools_dep {
        Some(_) => text.push_str(&format!(
            "# `{m}::ENTRY` (the pair's registry entry: eval, timing) and `{m}::Simulator` (the\n\
             # closed-loop simulator), from coopdyn-tools; std.\n\
             std = [\"dep:coopdyn-tools\"]\n",
            m = info.module
        )),
        None => text.push_str(
            "# No `std` feature: the items the generated code gates by it (registry entry, simulator)\n\
             # need coopdyn-tools (`coopdyn gen --tools-dep`).\n",
        ),
    }
    text.push_str(&format!(
        "\n[dependencies]\ncoopdyn-runtime = {runtime_dep}\n"
    ));
    if let Some(t) = &tools_dep {
        text.push_str(&format!("coopdyn-tools = {t}\n"));
    }
    for name in ["libm", "nalgebra"] {
        let dep = workspace_dependency(ws, name)?;
        text.push_str(&format!("{name} = {}\n", inline(&Value::Table(dep))));
    }
    if tools_dep.is_none() {
        text.push_str(
            "\n[lints.rust]\nunexpected_cfgs = { level = \"warn\", check-cfg = ['cfg(feature, values(\"std\"))'] }\n",
        );
    }
    Ok(text)
}
