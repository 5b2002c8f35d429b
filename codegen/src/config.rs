//! Reading `robots/<pair>/pair.toml` (schema: README "pair.toml reference").
//!
//! Three passes, each reporting everything it finds:
//! 1. TOML syntax (toml's error span becomes `line:column`);
//! 2. the schema walk over a spanned view of the document (`spans`): every unknown key (with a
//!    "did you mean" by edit distance) and every missing required key, with its table;
//! 3. serde into `#[serde(deny_unknown_fields)]` structs for the types, then the semantic checks:
//!    `name` is `[a-z0-9_]+`, at least two `[[arm]]` (N arms, in order: SPEC.md §5), all numbers
//!    finite, object mass > 0, inertia positive semi-definite and satisfying the triangle
//!    inequality, distribution kind one of `master_slave | weighted | orthogonal | no_squeeze`, `c`
//!    given for `weighted` only, with one entry per arm, `c_i >= 0` (0 allowed: that arm carries
//!    no share) and `|c1 + … + cN - 1| <= 1e-9`.
//!
//! Defaults: `gravity = [0, 0, -9.81]`, `planar = false`, `base_pose` = identity, `base_link` =
//! the URDF root (resolved in `chain`), missing `xyz`/`rpy` in a pose = zeros, missing inertia
//! entries = 0. `grasp`, `[object]` (with `mass` and `inertia`) and `[distribution]` are
//! required. `home`'s length and closure are checked once the URDFs are read (`chain`).

mod base;
mod distribution;
pub(crate) mod spans;

pub use base::BaseConfig;
use distribution::distribution;

use crate::chain::frames::{inertia_problem, pose_xyz_rpy};
use crate::error::Errors;
use crate::model::{Distribution, Inertia, Pose};
use crate::urdf::Lines;
use serde::Deserialize;
use spans::Sv;
use std::path::{Path, PathBuf};

/// Closest candidate to `name` by edit distance (at most 2, or a third of the length).
pub fn did_you_mean<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    let limit = (name.chars().count() / 3).clamp(1, 3);
    candidates
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c.to_string())
}

/// Edit distance in characters: insertions, deletions, substitutions and transpositions of two
/// adjacent characters (optimal string alignment), so `bsae` is 1 from `base`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            d[i * w + j] = if i == 0 || j == 0 {
                i + j
            } else {
                let cost = usize::from(a[i - 1] != b[j - 1]);
                let mut v = (d[(i - 1) * w + j] + 1)
                    .min(d[i * w + j - 1] + 1)
                    .min(d[(i - 1) * w + j - 1] + cost);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    v = v.min(d[(i - 2) * w + j - 2] + 1);
                }
                v
            };
        }
    }
    d[a.len() * w + b.len()]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PairToml {
    name: String,
    gravity: Option<[f64; 3]>,
    home: Option<Vec<f64>>,
    planar: Option<bool>,
    arm: Vec<ArmToml>,
    object: ObjectToml,
    distribution: DistributionToml,
    base: Option<base::BaseToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmToml {
    urdf: String,
    base_link: Option<String>,
    tip_link: String,
    base_pose: Option<PoseToml>,
    grasp: PoseToml,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseToml {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectToml {
    mass: f64,
    inertia: InertiaToml,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InertiaToml {
    #[serde(default)]
    ixx: f64,
    #[serde(default)]
    iyy: f64,
    #[serde(default)]
    izz: f64,
    #[serde(default)]
    ixy: f64,
    #[serde(default)]
    ixz: f64,
    #[serde(default)]
    iyz: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DistributionToml {
    kind: String,
    c: Option<Vec<f64>>,
}

/// One `[[arm]]` as written (URDF path not yet resolved or read).
#[derive(Clone, Debug, PartialEq)]
pub struct ArmConfig {
    /// As given, relative to the pair.toml folder.
    pub urdf: String,
    pub base_link: Option<String>,
    pub tip_link: String,
    /// World `<-` base_link (identity by default).
    pub base_pose: Pose,
    /// Tip frame `<-` object CM frame.
    pub grasp: Pose,
}

/// pair.toml, parsed and checked (everything that does not need the URDFs).
#[derive(Clone, Debug, PartialEq)]
pub struct PairConfig {
    pub path: PathBuf,
    pub name: String,
    pub gravity: [f64; 3],
    pub planar: bool,
    pub home: Option<Vec<f64>>,
    pub arms: Vec<ArmConfig>,
    pub object: Inertia,
    pub distribution: Distribution,
    /// A moving `[base]` (`None`: no `[base]`, or a `fixed` one, already folded into the arms'
    /// `base_pose`, which are then `world <- base_link`; `Some`: they are `base <- base_link`).
    pub base: Option<BaseConfig>,
    /// `line:col: ` prefixes of some keys, for later diagnostics: `home`, `arm#K.urdf`,
    /// `arm#K.tip_link`, `arm#K.base_link`, `arm#K` (K 1-based).
    locations: Vec<(String, String)>,
}

impl PairConfig {
    /// `12:1: [[arm]] #2 key 'tip_link'`-style element for a key path such as `arm#2.tip_link`
    /// (`home`, `arm#1`); the line:column prefix is left out when unknown.
    pub fn element(&self, key_path: &str) -> String {
        let loc = self
            .locations
            .iter()
            .find(|(k, _)| k == key_path)
            .map(|(_, v)| v.as_str())
            .unwrap_or("");
        let parts: Vec<String> = key_path.split('.').map(str::to_string).collect();
        let desc = match parts.as_slice() {
            [t] if t.contains('#') || ["object", "distribution", "base"].contains(&t.as_str()) => {
                spans::table_name(&parts)
            }
            [key] => format!("key '{key}'"),
            [table @ .., key] => format!("{} key '{key}'", spans::table_name(table)),
            [] => "pair.toml".into(),
        };
        format!("{loc}{desc}")
    }
}

fn loc(lines: &Lines, pos: usize) -> String {
    let (l, c) = lines.line_col(pos);
    format!("{l}:{c}: ")
}

/// Reads and checks the pair.toml at `path`.
pub fn read_pair_config(path: &Path) -> Result<PairConfig, Errors> {
    match std::fs::read_to_string(path) {
        Ok(text) => parse_pair_config(path, &text),
        Err(e) => {
            let mut errs = Errors::default();
            let msg = format!("cannot be read: {e}");
            errs.push(path, "file", msg, "check the path to pair.toml");
            Err(errs)
        }
    }
}

/// Checks pair.toml text; `path` is used for diagnostics only.
pub fn parse_pair_config(path: &Path, text: &str) -> Result<PairConfig, Errors> {
    let lines = Lines::new(text);
    let mut errs = Errors::default();
    let at = |pos: usize| loc(&lines, pos);

    // 1. syntax (and the spanned structure).
    let sv: Option<Sv> = match toml::from_str::<toml::Spanned<Sv>>(text) {
        Ok(v) => Some(v.into_inner()),
        Err(_) => match toml::from_str::<toml::Table>(text) {
            Err(e) => {
                let p = e.span().map(|s| s.start).unwrap_or(0);
                let msg = format!(
                    "is not valid TOML: {}",
                    e.message().trim_end().replace('\n', "; ")
                );
                let fix = "fix the TOML syntax at this line and column".to_string();
                errs.push(path, format!("{}document", at(p)), msg, fix);
                return Err(errs);
            }
            // Valid TOML that the spanned view cannot hold (a datetime value): no schema walk;
            // serde's typed pass below reports the value.
            Ok(_) => None,
        },
    };

    // 2. schema: unknown and missing keys.
    if let Some(Sv::Table(t)) = &sv {
        let mut problems = Vec::new();
        spans::walk(t, 0, spans::TOP, &mut Vec::new(), &mut problems);
        for p in problems {
            let el = format!("{}{} key '{}'", at(p.pos), p.table, p.key);
            errs.push(path, el, p.message, p.fix);
        }
        if !errs.is_empty() {
            return Err(errs);
        }
    }
    let sv = sv.unwrap_or(Sv::Table(Vec::new()));

    // 3. types.
    let raw: PairToml = match toml::from_str(text) {
        Ok(r) => r,
        Err(e) => {
            let span = e.span().unwrap_or(0..0);
            let (table, key) = spans::locate(&sv, span.clone())
                .unwrap_or_else(|| spans::locate_in_text(text, span.start));
            let key = if key.is_empty() {
                String::new()
            } else {
                format!(" key '{key}'")
            };
            let el = format!("{}{table}{key}", at(span.start));
            let mut msg = e.message().trim_end().replace('`', "'");
            let value = text.get(span.clone()).unwrap_or("");
            if msg.contains("invalid type: map") && value.starts_with(|c: char| c.is_ascii_digit())
            {
                msg = msg.replace("invalid type: map", "invalid type: date/time");
            }
            let fix = "give the value the type the pair.toml reference shows \
                       (numbers, [x, y, z] arrays, \"strings\", true/false)";
            errs.push(path, el, msg, fix);
            return Err(errs);
        }
    };

    // Key positions for this and later diagnostics.
    let pos_of = |keys: &[&str]| spans::span_of(&sv, keys).map(|s| s.start).unwrap_or(0);
    let mut locations = vec![("home".to_string(), at(pos_of(&["home"])))];
    for i in 1..=raw.arm.len() {
        let t = format!("arm#{i}");
        locations.push((t.clone(), at(pos_of(&[&t]))));
        for key in ["urdf", "tip_link", "base_link", "base_pose", "grasp"] {
            locations.push((format!("{t}.{key}"), at(pos_of(&[&t, key]))));
        }
    }
    for key in ["name", "gravity", "object", "distribution", "base"] {
        locations.push((key.to_string(), at(pos_of(&[key]))));
    }
    for key in [
        "object.mass",
        "object.inertia",
        "distribution.kind",
        "distribution.c",
        "base.kind",
        "base.mass",
        "base.inertia",
        "base.pose",
    ] {
        let parts: Vec<&str> = key.split('.').collect();
        locations.push((key.to_string(), at(pos_of(&parts))));
    }
    let mut cfg = PairConfig {
        path: path.to_path_buf(),
        name: raw.name.clone(),
        gravity: raw.gravity.unwrap_or([0.0, 0.0, -9.81]),
        planar: raw.planar.unwrap_or(false),
        home: raw.home.clone(),
        arms: Vec::new(),
        object: Inertia {
            mass: raw.object.mass,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        },
        distribution: Distribution::MasterSlave,
        base: None,
        locations,
    };

    // 4. meaning.
    let mut bad = |cfg: &PairConfig, key: &str, msg: String, fix: &str| {
        errs.push(path, cfg.element(key), msg, fix);
    };
    let name_ok = !raw.name.is_empty()
        && raw
            .name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_');
    if !name_ok {
        let msg = format!("name '{}' is not made of [a-z0-9_]+", raw.name);
        bad(
            &cfg,
            "name",
            msg,
            "use lower-case letters, digits and '_' only, e.g. name = \"ur5_pair\"",
        );
    }
    if raw.arm.len() < 2 {
        let msg = match raw.arm.len() {
            1 => "there is 1 [[arm]] table; at least 2 are needed".to_string(),
            k => format!("there are {k} [[arm]] tables; at least 2 are needed"),
        };
        bad(
            &cfg,
            "arm#1",
            msg,
            "describe at least two arms, each in its own [[arm]] table",
        );
    }
    if raw
        .gravity
        .is_some_and(|g| g.iter().any(|v| !v.is_finite()))
    {
        bad(
            &cfg,
            "gravity",
            "gravity has a non-finite entry".into(),
            "give three finite numbers (m/s²)",
        );
    }
    if let Some(h) = &raw.home
        && let Some(i) = h.iter().position(|v| !v.is_finite())
    {
        let msg = format!("home[{i}] is not a finite number");
        bad(&cfg, "home", msg, "give finite joint positions (rad or m)");
    }
    for (i, a) in raw.arm.iter().enumerate() {
        let t = format!("arm#{}", i + 1);
        for (key, v) in [
            ("urdf", Some(&a.urdf)),
            ("tip_link", Some(&a.tip_link)),
            ("base_link", a.base_link.as_ref()),
        ] {
            if v.is_some_and(|s| s.trim().is_empty()) {
                let msg = format!("{key} is empty");
                bad(
                    &cfg,
                    &format!("{t}.{key}"),
                    msg,
                    "give a file name / link name",
                );
            }
        }
        let mut pose = |key: &str, p: Option<&PoseToml>| -> Pose {
            let Some(p) = p else { return Pose::IDENTITY };
            if p.xyz.iter().chain(&p.rpy).any(|v| !v.is_finite()) {
                let msg = format!("{key} has a non-finite entry");
                bad(
                    &cfg,
                    &format!("{t}.{key}"),
                    msg,
                    "give finite numbers (m, rad)",
                );
            }
            pose_xyz_rpy(p.xyz, p.rpy)
        };
        let base_pose = pose("base_pose", a.base_pose.as_ref());
        let grasp = pose("grasp", Some(&a.grasp));
        cfg.arms.push(ArmConfig {
            urdf: a.urdf.clone(),
            base_link: a.base_link.clone(),
            tip_link: a.tip_link.clone(),
            base_pose,
            grasp,
        });
    }
    let m = raw.object.mass;
    if !(m.is_finite() && m > 0.0) {
        let msg = format!("object mass {m} is not positive");
        bad(
            &cfg,
            "object.mass",
            msg,
            "give the held object's mass in kg (> 0)",
        );
    }
    let i = &raw.object.inertia;
    let inertia = [
        [i.ixx, i.ixy, i.ixz],
        [i.ixy, i.iyy, i.iyz],
        [i.ixz, i.iyz, i.izz],
    ];
    if inertia.iter().flatten().any(|v| !v.is_finite()) {
        bad(
            &cfg,
            "object.inertia",
            "inertia has a non-finite entry".into(),
            "give finite numbers (kg·m²)",
        );
    } else if let Some(problem) = inertia_problem(&inertia) {
        bad(
            &cfg,
            "object.inertia",
            problem,
            "give the object's inertia about its CM, object frame (ixx + iyy >= izz etc.)",
        );
    }
    cfg.object.inertia = inertia;
    let arms = raw.arm.len();
    let dist = distribution(&raw.distribution, arms, &mut |k, msg, fix| {
        bad(&cfg, k, msg, fix)
    });
    cfg.distribution = dist;
    if let Some(b) = &raw.base {
        let planar = cfg.planar;
        let checked = base::base(b, planar, &mut |k, msg, fix| bad(&cfg, k, msg, fix));
        if let Ok((pose, moving)) = checked {
            for arm in &mut cfg.arms {
                arm.base_pose = base::welded(&pose, &arm.base_pose);
            }
            cfg.base = moving;
        }
    }
    errs.into_result(cfg)
}
