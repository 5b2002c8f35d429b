//! `coopdyn eval --pair NAME`: the inspection interface tools outside Rust cross-check against.
//!
//! The input is read and the output written one state at a time ([`evaluate_stream`]): peak
//! memory does not depend on the number of states.

use coopdyn_runtime::kernels::ArmKernels;
use coopdyn_tools::registry::{BaseInputs, PairEntry};
use serde::de::DeserializeSeed;
use serde_json::{Map, Value, json};
use std::cell::RefCell;
use std::io::{Read, Write};

#[macro_use]
mod parse;
mod stream;
#[cfg(test)]
mod tests;

use parse::{Capture, Utf8Checked};
use stream::{BLOCK, Document, Failures, Stream};

fn rows(flat: &[f64], cols: usize) -> Value {
    Value::Array(flat.chunks(cols).map(|r| json!(r)).collect())
}

/// Reads `key` of a state as a vector of `len` finite numbers.
fn vector(state: &Value, index: usize, key: &str, len: usize) -> Result<Vec<f64>, String> {
    let v = state
        .get(key)
        .ok_or_else(|| format!("state {index}: missing \"{key}\" (a list of {len} numbers)"))?;
    let arr = v
        .as_array()
        .ok_or_else(|| format!("state {index}: \"{key}\" must be a list of {len} numbers"))?;
    if arr.len() != len {
        return Err(format!(
            "state {index}: \"{key}\" has {} entries, expected {len}",
            arr.len()
        ));
    }
    arr.iter()
        .enumerate()
        .map(|(k, x)| {
            x.as_f64()
                .filter(|f| f.is_finite())
                .ok_or_else(|| format!("state {index}: \"{key}\"[{k}] is not a finite number"))
        })
        .collect()
}

fn arm_values(arm: &dyn ArmKernels, q: &[f64], qd: &[f64]) -> Result<Value, String> {
    let n = arm.dof();
    let err = |e: coopdyn_runtime::kernels::CallError| e.to_string();
    let mut d = vec![0.0; n * n];
    let mut c = vec![0.0; n];
    let mut j = vec![0.0; 6 * n];
    let mut jdqd = vec![0.0; 6];
    let mut p = vec![0.0; 3];
    let mut r = vec![0.0; 9];
    arm.mass_matrix(q, &mut d).map_err(err)?;
    arm.bias(q, qd, &mut c).map_err(err)?;
    arm.jacobian(q, &mut j).map_err(err)?;
    arm.jacobian_dot_qd(q, qd, &mut jdqd).map_err(err)?;
    arm.tip_pose(q, &mut p, &mut r).map_err(err)?;
    Ok(json!({
        "D": rows(&d, n), "C": c, "J": rows(&j, n), "Jdot_qd": jdqd, "tip_p": p, "tip_R": rows(&r, 3),
    }))
}

/// An optional vector key of a state.
fn optional(
    state: &Value,
    index: usize,
    key: &str,
    len: usize,
) -> Result<Option<Vec<f64>>, String> {
    if state.get(key).is_some() {
        vector(state, index, key, len).map(Some)
    } else {
        Ok(None)
    }
}

/// Reads `key` as `rows` lists of `cols` finite numbers, flattened row by row.
fn matrix(
    state: &Value,
    index: usize,
    key: &str,
    rows: usize,
    cols: usize,
) -> Result<Vec<f64>, String> {
    let shape = format!("state {index}: \"{key}\" must be {rows} rows of {cols} numbers");
    let v = state.get(key).ok_or_else(|| {
        format!("state {index}: missing \"{key}\" ({rows} rows of {cols} numbers)")
    })?;
    let arr = v
        .as_array()
        .filter(|a| a.len() == rows)
        .ok_or(shape.clone())?;
    let mut out = Vec::with_capacity(rows * cols);
    for (r, row) in arr.iter().enumerate() {
        let row = row
            .as_array()
            .filter(|a| a.len() == cols)
            .ok_or(shape.clone())?;
        for (c, x) in row.iter().enumerate() {
            out.push(x.as_f64().filter(|f| f.is_finite()).ok_or_else(|| {
                format!("state {index}: \"{key}\"[{r}][{c}] is not a finite number")
            })?);
        }
    }
    Ok(out)
}

/// The keys of a pair on a moving base.
const BASE_KEYS: [&str; 5] = ["base_p", "base_R", "base_v", "f_b", "base_acc_d"];

/// The base's state and commands of a state, for a pair on a moving base (`None` for a fixed
/// pair, whose states must not have base keys).
fn base_inputs(
    cc: &dyn PairEntry,
    state: &Value,
    index: usize,
) -> Result<Option<BaseInputs>, String> {
    let m = cc.task_dim();
    if cc.base_kind().is_none() {
        if let Some(k) = BASE_KEYS.iter().find(|k| state.get(**k).is_some()) {
            return Err(format!(
                "state {index}: \"{k}\": pair {} has a fixed base (no [base] table, or kind \"fixed\"); the base keys {} are only for pairs with a moving base",
                cc.kernels().name(),
                BASE_KEYS.join(", ")
            ));
        }
        return Ok(None);
    }
    Ok(Some(BaseInputs {
        p: vector(state, index, "base_p", 3)?,
        rot: matrix(state, index, "base_R", 3, 3)?,
        v: vector(state, index, "base_v", m)?,
        f_b: optional(state, index, "f_b", m)?,
        acc_d: optional(state, index, "base_acc_d", m)?,
    }))
}

/// The closed-chain keys of one state: `r`, `L`, `Psi`, `M`, `Phi`, `A`, `Gamma`, `Upsilon`, `D`,
/// `nu`, De Pascali's `G`, `Abar`, `bbar`; `control_tau` when the state has `nu_dot` and `eps`;
/// `fd_qdd`, `fd_eps` when it has `tau`. With N arms and task dimension M, `eps` has M(N − 1)
/// entries and `nu_dot` Σ N_i − M(N − 1).
fn closed_chain_values(
    cc: &dyn PairEntry,
    state: &Value,
    index: usize,
    q: &[f64],
    qd: &[f64],
) -> Result<Map<String, Value>, String> {
    let total = q.len();
    let m = cc.task_dim();
    let eps_len = m * (cc.dofs().len() - 1);
    let nu_dot = optional(state, index, "nu_dot", total - eps_len)?;
    let eps = optional(state, index, "eps", eps_len)?;
    let tau = optional(state, index, "tau", total)?;
    let mut out = Map::new();
    let e = match base_inputs(cc, state, index)? {
        None => cc
            .evaluate(q, qd, nu_dot.as_deref(), eps.as_deref(), tau.as_deref())
            .map_err(|e| format!("state {index}: {e}"))?,
        Some(base) => {
            let mv = cc
                .evaluate_moving(
                    q,
                    qd,
                    &base,
                    nu_dot.as_deref(),
                    eps.as_deref(),
                    tau.as_deref(),
                )
                .map_err(|e| format!("state {index}: {e}"))?;
            if let Some(a) = mv.fd_base_acc {
                out.insert("fd_base_acc".into(), json!(a));
            }
            if let Some(f) = mv.control_f_b {
                out.insert("control_f_b".into(), json!(f));
            }
            let world: Vec<Value> = mv
                .arms
                .iter()
                .map(|a| {
                    json!({"tip_p": a.tip_p, "tip_R": rows(&a.tip_r, 3), "J": a.j, "Jdot_qd": a.jdot_qd, "C": a.c})
                })
                .collect();
            out.insert("arms_world".into(), Value::Array(world));
            mv.chain
        }
    };
    for (k, v) in [
        ("r", json!(e.r)),
        ("L", json!(e.l)),
        ("Psi", json!(e.psi)),
        ("M", json!(e.m)),
        ("Phi", json!(e.phi)),
        ("A", json!(e.a)),
        ("Gamma", json!(e.gamma)),
        ("Upsilon", json!(e.upsilon)),
        ("D", json!(e.d)),
        ("nu", json!(e.nu)),
        ("G", json!(e.g)),
        ("Abar", json!(e.a_bar)),
        ("bbar", json!(e.b_bar)),
        ("status", json!(e.status)),
    ] {
        out.insert(k.to_string(), v);
    }
    if let Some(t) = e.control_tau {
        out.insert("control_tau".into(), json!(t));
    }
    if let (Some(qdd), Some(eps)) = (e.fd_qdd, e.fd_eps) {
        out.insert("fd_qdd".into(), json!(qdd));
        out.insert("fd_eps".into(), json!(eps));
    }
    // De Pascali's quantities (P's conventions, M entries per end effector, M_i = Λ_i(q_i)).
    let ee = m * cc.dofs().len();
    let h_sigma = optional(state, index, "h_sigma", ee)?;
    let h_x = optional(state, index, "h_x", ee)?;
    let h_int_d = optional(state, index, "h_int_d", ee)?;
    let pair_of = match (&h_x, &h_int_d) {
        (Some(x), Some(d)) => Some((x.as_slice(), d.as_slice())),
        (None, None) => None,
        _ => {
            return Err(format!(
                "state {index}: \"h_x\" and \"h_int_d\" go together (the allocator needs both)"
            ));
        }
    };
    if h_sigma.is_some() || pair_of.is_some() {
        let f = cc
            .evaluate_formation(q, qd, h_sigma.as_deref(), pair_of)
            .map_err(|e| format!("state {index}: {e}"))?;
        if let Some(h) = f.h_int {
            out.insert("h_int".into(), json!(h));
        }
        if let Some(h) = f.h_w {
            out.insert("h_w".into(), json!(h));
        }
    }
    Ok(out)
}

/// The keys a state may have.
const STATE_KEYS: [&str; 13] = [
    "q",
    "qd",
    "nu_dot",
    "eps",
    "tau",
    "h_sigma",
    "h_x",
    "h_int_d",
    "base_p",
    "base_R",
    "base_v",
    "f_b",
    "base_acc_d",
];

/// Unknown keys are errors (a typo such as `"tua"` must not silently drop an output).
fn check_keys(obj: &Map<String, Value>, known: &[&str], what: &str) -> Result<(), String> {
    match obj.keys().find(|k| !known.contains(&k.as_str())) {
        Some(k) => Err(format!(
            "{what}: unknown key \"{k}\" (known keys: {})",
            known.join(", ")
        )),
        None => Ok(()),
    }
}

/// Whether an output holds a non-finite number: `serde_json` writes NaN and ±∞ as `null`, which
/// would pass silently. (No allocation: [`first_non_finite`] builds the path only on failure.)
fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(items) => items.iter().any(has_null),
        Value::Object(map) => map.values().any(has_null),
        _ => false,
    }
}

/// The path of the first non-finite number of an output (`.arms[0].C[0]`), in the order
/// [`has_null`] visits them.
fn first_non_finite(v: &Value, path: &mut String) -> bool {
    match v {
        Value::Null => true,
        Value::Array(items) => items.iter().enumerate().any(|(i, x)| {
            let len = path.len();
            path.push_str(&format!("[{i}]"));
            let found = first_non_finite(x, path);
            if !found {
                path.truncate(len);
            }
            found
        }),
        Value::Object(map) => map.iter().any(|(k, x)| {
            let len = path.len();
            path.push_str(&format!(".{k}"));
            let found = first_non_finite(x, path);
            if !found {
                path.truncate(len);
            }
            found
        }),
        _ => false,
    }
}

/// The pair's arms and their sizes, looked up once.
struct Layout {
    arms: Vec<&'static dyn ArmKernels>,
    dofs: Vec<usize>,
    total: usize,
}

impl Layout {
    fn of(cc: &dyn PairEntry) -> Layout {
        let pair = cc.kernels();
        let arms: Vec<&'static dyn ArmKernels> = (0..pair.model().arms.len())
            .filter_map(|i| pair.arm(i))
            .collect();
        let dofs: Vec<usize> = arms.iter().map(|a| a.dof()).collect();
        let total = dofs.iter().sum();
        Layout { arms, dofs, total }
    }
}

/// The output entry of state `i` (its input `s`), or the message naming the state.
fn state_entry(cc: &dyn PairEntry, layout: &Layout, i: usize, s: &Value) -> Result<Value, String> {
    let obj = s
        .as_object()
        .ok_or_else(|| format!("state {i} must be an object {{\"q\": [...], \"qd\": [...]}}"))?;
    check_keys(obj, &STATE_KEYS, &format!("state {i}"))?;
    let q = vector(s, i, "q", layout.total)?;
    let qd = vector(s, i, "qd", layout.total)?;
    let mut at = 0;
    let mut arm_out = Vec::with_capacity(layout.arms.len());
    for (arm, &n) in layout.arms.iter().zip(&layout.dofs) {
        arm_out.push(
            arm_values(*arm, &q[at..at + n], &qd[at..at + n])
                .map_err(|e| format!("state {i}: {e}"))?,
        );
        at += n;
    }
    let mut entry = closed_chain_values(cc, s, i, &q, &qd)?;
    // On a moving base the arms' tip pose, J, J̇q̇ and C are the world's at the base state.
    if let Some(Value::Array(world)) = entry.remove("arms_world") {
        for (arm, w) in arm_out.iter_mut().zip(world) {
            if let (Value::Object(a), Value::Object(w)) = (arm, w) {
                a.extend(w);
            }
        }
    }
    entry.insert("arms".into(), Value::Array(arm_out));
    let entry = Value::Object(entry);
    if has_null(&entry) {
        let mut path = String::new();
        first_non_finite(&entry, &mut path);
        return Err(format!(
            "state {i}: the output {} is not a finite number (inputs too large?)",
            path.trim_start_matches('.')
        ));
    }
    Ok(entry)
}

/// Evaluates the JSON states read from `input` for `cc` and writes the output document to
/// `out`, one state at a time: memory does not grow with the number of states. On an error the
/// message is returned (the one a whole-document reading gave, see [`Failures`]) and `out` holds
/// the blocks written before it (nothing for an error within the first [`BLOCK`] bytes of
/// output), never the closing `]}`.
pub fn evaluate_stream(
    cc: &dyn PairEntry,
    input: &mut dyn Read,
    out: &mut dyn Write,
) -> Result<(), String> {
    let capture = RefCell::new(Capture::new());
    let mut reader = Utf8Checked::new(input, Some(&capture));
    let mut stream = Stream {
        cc,
        layout: Layout::of(cc),
        out,
        buf: Vec::with_capacity(2 * BLOCK),
        capture: &capture,
        failures: Failures::default(),
    };
    let parsed = {
        let mut de = serde_json::Deserializer::from_reader(&mut reader);
        Document(&mut stream)
            .deserialize(&mut de)
            .and_then(|()| de.end())
    };
    if let Err(e) = parsed
        && !e.is_io()
    {
        let e = capture.borrow().reparse().unwrap_or(e);
        stream.failures.syntax = Some(format!("stdin is not valid JSON: {e}"));
        // Invalid UTF-8 after the syntax error is still reported as such.
        reader.capture = None;
        let _ = std::io::copy(&mut reader, &mut std::io::sink());
    }
    // The reader's own error (serde_json may add a position to it, or not pass it on).
    if let Some((_, message)) = &reader.failed {
        stream.failures.read = Some(format!("cannot read stdin: {message}"));
    }
    if !stream.failures.any() {
        stream.buf.extend_from_slice(b"]}\n");
        stream.flush();
    }
    match stream.failures.message() {
        Some(message) => Err(message),
        None => Ok(()),
    }
}

/// `coopdyn eval --pair NAME`: JSON states on stdin, the values on stdout.
pub fn run(name: &str) -> Result<(), String> {
    let cc = super::find_pair(name)?;
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    evaluate_stream(cc, &mut stdin.lock(), &mut stdout.lock())
}
