//! A spanned view of a TOML document (keys and values with byte ranges), used for the schema check
//! (unknown and missing keys, all reported, with line:column) and to place serde's errors.

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// A TOML value with spans, holding only the structure (scalars are not kept).
#[derive(Debug)]
pub(crate) enum Sv {
    Table(Vec<(Spanned<String>, Spanned<Sv>)>),
    Array(Vec<Spanned<Sv>>),
    Scalar,
}

impl<'de> Deserialize<'de> for Sv {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Sv;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_bool<E>(self, _: bool) -> Result<Sv, E> {
                Ok(Sv::Scalar)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Sv, E> {
                Ok(Sv::Scalar)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Sv, E> {
                Ok(Sv::Scalar)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Sv, E> {
                Ok(Sv::Scalar)
            }
            fn visit_str<E>(self, _: &str) -> Result<Sv, E> {
                Ok(Sv::Scalar)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Sv, A::Error> {
                let mut v = Vec::new();
                while let Some(k) = m.next_key::<Spanned<String>>()? {
                    let val = m.next_value::<Spanned<Sv>>()?;
                    v.push((k, val));
                }
                Ok(Sv::Table(v))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<Sv, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = s.next_element::<Spanned<Sv>>()? {
                    v.push(x);
                }
                Ok(Sv::Array(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// What a key holds in the schema.
#[derive(Clone, Copy)]
pub(crate) enum Kind {
    Value,
    Table(&'static [Key]),
    /// An array of tables (`[[arm]]`).
    Tables(&'static [Key]),
}

/// One key of a table in the schema.
pub(crate) struct Key {
    pub name: &'static str,
    pub required: bool,
    pub kind: Kind,
}

const fn k(name: &'static str, required: bool, kind: Kind) -> Key {
    Key {
        name,
        required,
        kind,
    }
}

const POSE: &[Key] = &[k("xyz", false, Kind::Value), k("rpy", false, Kind::Value)];
const INERTIA: &[Key] = &[
    k("ixx", false, Kind::Value),
    k("iyy", false, Kind::Value),
    k("izz", false, Kind::Value),
    k("ixy", false, Kind::Value),
    k("ixz", false, Kind::Value),
    k("iyz", false, Kind::Value),
];
const ARM: &[Key] = &[
    k("urdf", true, Kind::Value),
    k("base_link", false, Kind::Value),
    k("tip_link", true, Kind::Value),
    k("base_pose", false, Kind::Table(POSE)),
    k("grasp", true, Kind::Table(POSE)),
];
const OBJECT: &[Key] = &[
    k("mass", true, Kind::Value),
    k("inertia", true, Kind::Table(INERTIA)),
];
const DISTRIBUTION: &[Key] = &[k("kind", true, Kind::Value), k("c", false, Kind::Value)];
const BASE: &[Key] = &[
    k("kind", true, Kind::Value),
    k("mass", false, Kind::Value),
    k("inertia", false, Kind::Table(INERTIA)),
    k("pose", false, Kind::Table(POSE)),
];

/// The pair.toml schema (issue 2).
pub(crate) const TOP: &[Key] = &[
    k("name", true, Kind::Value),
    k("gravity", false, Kind::Value),
    k("home", false, Kind::Value),
    k("planar", false, Kind::Value),
    k("arm", true, Kind::Tables(ARM)),
    k("object", true, Kind::Table(OBJECT)),
    k("distribution", true, Kind::Table(DISTRIBUTION)),
    k("base", false, Kind::Table(BASE)),
];

/// A problem found by the schema walk: byte position, table, key, message, fix.
pub(crate) struct SchemaProblem {
    pub pos: usize,
    pub table: String,
    pub key: String,
    pub message: String,
    pub fix: String,
}

/// How a table path reads in messages: `top level`, `[[arm]] #2`, `[[arm]] #2 grasp`, `[object]`.
pub(crate) fn table_name(path: &[String]) -> String {
    if path.is_empty() {
        return "top level".into();
    }
    let mut s = String::new();
    for (i, p) in path.iter().enumerate() {
        if i == 0 {
            match p.split_once('#') {
                Some((name, idx)) => s.push_str(&format!("[[{name}]] #{idx}")),
                None => s.push_str(&format!("[{p}]")),
            }
        } else {
            s.push(' ');
            s.push_str(p);
        }
    }
    s
}

/// Checks the keys of `table` against `schema`, recursively: every unknown key and every missing
/// required key is reported (with a "did you mean" for typos).
pub(crate) fn walk(
    table: &[(Spanned<String>, Spanned<Sv>)],
    table_pos: usize,
    schema: &'static [Key],
    path: &mut Vec<String>,
    out: &mut Vec<SchemaProblem>,
) {
    for (key, val) in table {
        let name = key.get_ref().as_str();
        let Some(entry) = schema.iter().find(|e| e.name == name) else {
            let known: Vec<&str> = schema.iter().map(|e| e.name).collect();
            let fix = match super::did_you_mean(name, known.iter().copied()) {
                Some(s) => format!("did you mean '{s}'? (known keys: {})", known.join(", ")),
                None => format!("remove it; known keys here: {}", known.join(", ")),
            };
            out.push(SchemaProblem {
                pos: key.span().start,
                table: table_name(path),
                key: name.to_string(),
                message: "unknown key".into(),
                fix,
            });
            continue;
        };
        match (entry.kind, val.get_ref()) {
            (Kind::Table(sub), Sv::Table(t)) => {
                path.push(name.to_string());
                walk(t, val.span().start, sub, path, out);
                path.pop();
            }
            (Kind::Tables(sub), Sv::Array(items)) => {
                for (i, item) in items.iter().enumerate() {
                    if let Sv::Table(t) = item.get_ref() {
                        path.push(format!("{name}#{}", i + 1));
                        walk(t, item.span().start, sub, path, out);
                        path.pop();
                    }
                }
            }
            _ => {} // wrong types: serde reports them
        }
    }
    for entry in schema.iter().filter(|e| e.required) {
        if !table.iter().any(|(key, _)| key.get_ref() == entry.name) {
            let example = match entry.name {
                "name" => "name = \"my_pair\"",
                "arm" => "at least two [[arm]] tables",
                "urdf" => "urdf = \"arm.urdf\"",
                "tip_link" => "tip_link = \"tool0\"",
                "grasp" => "grasp = { xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0] }",
                "object" => "[object] with mass and inertia",
                "mass" => "mass = 1.0",
                "inertia" => "inertia = { ixx = 0.01, iyy = 0.01, izz = 0.01 }",
                "distribution" => "[distribution] with kind = \"weighted\", c = [0.5, 0.5]",
                "kind" => "kind = \"weighted\"",
                _ => entry.name,
            };
            out.push(SchemaProblem {
                pos: table_pos,
                table: table_name(path),
                key: entry.name.to_string(),
                message: "required key is missing".into(),
                fix: format!("add {example}"),
            });
        }
    }
}

/// The deepest key path whose value span contains `pos` (for placing serde's errors), e.g.
/// `("[[arm]] #1", "grasp")`.
pub(crate) fn locate(root: &Sv, pos: Range<usize>) -> Option<(String, String)> {
    fn rec(
        t: &[(Spanned<String>, Spanned<Sv>)],
        pos: &Range<usize>,
        path: &mut Vec<String>,
    ) -> Option<(String, String)> {
        for (key, val) in t {
            let sp = val.span();
            let ks = key.span();
            let inside = (sp.start <= pos.start && pos.start < sp.end.max(sp.start + 1))
                || (ks.start <= pos.start && pos.start < ks.end);
            if !inside {
                continue;
            }
            let name = key.get_ref().clone();
            match val.get_ref() {
                Sv::Table(sub) => {
                    path.push(name.clone());
                    let r = rec(sub, pos, path);
                    path.pop();
                    if r.is_some() {
                        return r;
                    }
                }
                Sv::Array(items) => {
                    for (i, item) in items.iter().enumerate() {
                        let s = item.span();
                        if let (Sv::Table(sub), true) =
                            (item.get_ref(), s.start <= pos.start && pos.start < s.end)
                        {
                            path.push(format!("{name}#{}", i + 1));
                            let r = rec(sub, pos, path);
                            path.pop();
                            return r.or_else(|| {
                                Some((table_name(&[format!("{name}#{}", i + 1)]), String::new()))
                            });
                        }
                    }
                }
                Sv::Scalar => {}
            }
            return Some((table_name(path), name));
        }
        None
    }
    match root {
        Sv::Table(t) => rec(t, &pos, &mut Vec::new()),
        _ => None,
    }
}

/// Byte span of the value at a key path such as `["arm#2", "tip_link"]` (key span if the value
/// has none).
pub(crate) fn span_of(root: &Sv, path: &[&str]) -> Option<Range<usize>> {
    let mut cur = root;
    let mut span = None;
    for p in path {
        let (name, idx) = match p.split_once('#') {
            Some((n, i)) => (n, i.parse::<usize>().ok()),
            None => (*p, None),
        };
        let Sv::Table(t) = cur else { return span };
        let (key, val) = t.iter().find(|(k, _)| k.get_ref() == name)?;
        span = Some(key.span());
        cur = val.get_ref();
        if let (Some(i), Sv::Array(items)) = (idx, cur) {
            let item = items.get(i.checked_sub(1)?)?;
            span = Some(item.span());
            cur = item.get_ref();
        }
    }
    span
}

/// Fallback for placing an error when no spanned view exists: the table of the last header
/// before `pos` and the key at the start of `pos`'s line.
pub(crate) fn locate_in_text(text: &str, pos: usize) -> (String, String) {
    let mut table: Vec<String> = Vec::new();
    let mut arms = 0;
    let mut key = String::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim();
        if let Some(h) = t.strip_prefix("[[").and_then(|r| r.split_once("]]")) {
            let name = h.0.trim().to_string();
            if name == "arm" {
                arms += 1;
            }
            table = vec![format!("{name}#{arms}")];
        } else if let Some(h) = t.strip_prefix('[').and_then(|r| r.split_once(']')) {
            table =
                h.0.trim()
                    .split('.')
                    .map(|s| s.trim().to_string())
                    .collect();
        }
        if pos >= start && pos < start + line.len() {
            key = t.split('=').next().unwrap_or("").trim().to_string();
            if key.starts_with('[') {
                key.clear();
            }
            break;
        }
        start += line.len();
    }
    (table_name(&table), key)
}
