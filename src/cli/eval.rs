//! `coopdyn eval --pair NAME`: the inspection interface tools outside Rust cross-check against.
//!
//! The input is read and the output written one state at a time ([`evaluate_stream`]): peak
//! memory does not depend on the number of states.

use coopdyn_runtime::kernels::ArmKernels;
use coopdyn_tools::registry::{BaseInputs, PairEntry};
use serde::Deserialize;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value, json};
use std::cell::RefCell;
use std::fmt;
use std::io::{Read, Write};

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

/// Output is handed to stdout in blocks of at least this many bytes, each ending after a
/// complete state: an error within the first block leaves stdout empty.
const BLOCK: usize = 1 << 20;

/// What went wrong, kept until the whole input has been read, so that an input gives the message
/// it gave when the whole document was parsed before any state was evaluated: a read error
/// (invalid UTF-8 anywhere) before a JSON syntax error anywhere, before a wrong shape, before an
/// unknown top-level key (the alphabetically first, as the sorted map listed them), before the
/// first failing state, before a failed write. After the first failure nothing more is evaluated
/// or written; the rest of the input is only parsed.
#[derive(Default)]
struct Failures {
    read: Option<String>,
    syntax: Option<String>,
    shape: bool,
    unknown_key: Option<String>,
    duplicate_states: bool,
    state: Option<String>,
    write: Option<String>,
}

impl Failures {
    /// Whether evaluation and output have stopped.
    fn any(&self) -> bool {
        self.read.is_some()
            || self.syntax.is_some()
            || self.shape
            || self.unknown_key.is_some()
            || self.duplicate_states
            || self.state.is_some()
            || self.write.is_some()
    }

    /// The message to report, by the precedence above.
    fn message(self) -> Option<String> {
        let shape =
            "the input must be an object {\"states\": [{\"q\": [...], \"qd\": [...]}, ...]}";
        self.read
            .or(self.syntax)
            .or(self.shape.then(|| shape.to_string()))
            .or(self
                .unknown_key
                .map(|k| format!("the input: unknown key \"{k}\" (known keys: states)")))
            .or(self
                .duplicate_states
                .then(|| "the input: duplicate key \"states\"".to_string()))
            .or(self.state)
            .or(self.write)
    }
}

/// The evaluation in progress: the pair, the output and what went wrong so far.
struct Stream<'a> {
    cc: &'a dyn PairEntry,
    layout: Layout,
    out: &'a mut dyn Write,
    buf: Vec<u8>,
    capture: &'a RefCell<Capture>,
    failures: Failures,
}

impl Stream<'_> {
    /// Starts the output document (`{"n": …, "pair": …, "states": [`).
    fn begin(&mut self) {
        let head = format!(
            "{{\"n\":{},\"pair\":{},\"states\":[",
            json!(self.layout.dofs),
            json!(self.cc.kernels().name())
        );
        self.buf.extend_from_slice(head.as_bytes());
    }

    /// Evaluates and writes state `i`, or records why it cannot be.
    fn state(&mut self, i: usize, s: &Value) {
        match state_entry(self.cc, &self.layout, i, s) {
            Ok(entry) => {
                if i > 0 {
                    self.buf.push(b',');
                }
                if let Err(e) = serde_json::to_writer(&mut self.buf, &entry) {
                    self.failures.state = Some(format!("state {i}: {e}"));
                    return;
                }
                if self.buf.len() >= BLOCK {
                    self.flush();
                }
            }
            Err(message) => self.failures.state = Some(message),
        }
    }

    /// Hands the buffered output to stdout.
    fn flush(&mut self) {
        if let Err(e) = self
            .out
            .write_all(&self.buf)
            .and_then(|()| self.out.flush())
        {
            self.failures.write = Some(format!("cannot write to stdout: {e}"));
        }
        self.buf.clear();
    }
}

/// The bytes the parser has taken since the start of the value it is in, where that value starts
/// (line and column) and the containers around it: on a JSON syntax error, [`Capture::reparse`]
/// parses the same bytes at the same place from a slice, for the message (and column) a reading of
/// the whole text from memory gives. (Reading from a stream, `serde_json` counts in the column a
/// byte it has only looked at: "number out of range" came one column later.)
struct Capture {
    bytes: Vec<u8>,
    /// False when the bytes since the mark are not all kept (more than [`CAPTURE_LIMIT`], or a
    /// mark where the parser's position was not recognised): the streamed message is reported.
    valid: bool,
    /// Line (from 1) and column (bytes before it on its line) of the next byte.
    line: usize,
    col: usize,
    /// The last byte taken and its position.
    last: Option<(u8, usize, usize)>,
    /// Position of `bytes[0]`.
    start: (usize, usize),
    /// The open containers (`[` or `{`) around the parser, and those around the value at the
    /// mark.
    stack: Vec<u8>,
    marked: Vec<u8>,
}

/// At most this many bytes of one value are kept for [`Capture::reparse`].
const CAPTURE_LIMIT: usize = 64 << 20;

impl Capture {
    fn new() -> Self {
        Capture {
            bytes: Vec::new(),
            valid: true,
            line: 1,
            col: 0,
            last: None,
            start: (1, 0),
            stack: Vec::new(),
            marked: Vec::new(),
        }
    }

    /// The parser took byte `b`.
    fn took(&mut self, b: u8) {
        self.last = Some((b, self.line, self.col));
        if b == b'\n' {
            (self.line, self.col) = (self.line + 1, 0);
        } else {
            self.col += 1;
        }
        if self.valid {
            if self.bytes.len() < CAPTURE_LIMIT {
                self.bytes.push(b);
            } else {
                self.valid = false;
                self.bytes = Vec::new();
            }
        }
    }

    /// A value starts: `element` when it is an element of a list (the parser has looked at its
    /// first byte already), else the value of a key (the last byte taken is the `:`) or the
    /// document (no byte taken).
    fn mark(&mut self, element: bool) {
        self.bytes.clear();
        self.marked.clear();
        self.marked.extend_from_slice(&self.stack);
        self.valid = true;
        match (element, self.last) {
            (true, Some((b, line, col))) => {
                self.bytes.push(b);
                self.start = (line, col);
            }
            (false, None | Some((b':', ..))) => self.start = (self.line, self.col),
            _ => self.valid = false,
        }
    }

    fn enter(&mut self, container: u8) {
        self.stack.push(container);
    }

    fn leave(&mut self) {
        self.stack.pop();
    }

    /// The error a parse of the whole text from memory gives: the bytes since the mark, after
    /// the same containers and at the same line and column. `None` when that cannot be told.
    fn reparse(&self) -> Option<serde_json::Error> {
        if !self.valid {
            return None;
        }
        let containers = &self.marked[..];
        let mut text: Vec<u8> = Vec::with_capacity(self.bytes.len() + self.start.1 + 64);
        for &c in containers {
            text.extend_from_slice(if c == b'[' { b"[" } else { b"{\"\":" });
        }
        let (line, col) = self.start;
        if line == 1 {
            let used = text.len();
            if col < used {
                return None;
            }
            text.resize(col, b' ');
        } else {
            text.resize(text.len() + line - 1, b'\n');
            text.resize(text.len() + col, b' ');
        }
        text.extend_from_slice(&self.bytes);
        let mut de = serde_json::Deserializer::from_slice(&text);
        Nested(containers)
            .deserialize(&mut de)
            .and_then(|()| de.end())
            .err()
    }
}

/// Parses a JSON value and discards it, through `deserialize_any` all the way down: the same
/// checks as parsing it into a `Value` (recursion limit, numbers out of range), without keeping
/// it (`serde::de::IgnoredAny` skips numbers unchecked and has no recursion limit). With a
/// capture, every value inside is marked (what is kept for a message stays small).
#[derive(Clone, Copy)]
struct Drain<'c>(Option<&'c RefCell<Capture>>);

/// [`Drain`] of an element of a list (see [`Capture::mark`]).
struct DrainElement<'c>(&'c RefCell<Capture>);

impl<'de> DeserializeSeed<'de> for DrainElement<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.0.borrow_mut().mark(true);
        d.deserialize_any(Drain(Some(self.0)))
    }
}

/// `visit_*` for the JSON scalars, each calling the visitor's `scalar` method.
macro_rules! scalars {
    () => {
        fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
        fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
        fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
        fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
        fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
        fn visit_unit<E: de::Error>(self) -> Result<(), E> {
            self.scalar();
            Ok(())
        }
    };
}

impl Drain<'_> {
    fn scalar(self) {}
}

impl<'de> DeserializeSeed<'de> for Drain<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if let Some(c) = self.0 {
            c.borrow_mut().mark(false);
        }
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Drain<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    scalars!();
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        match self.0 {
            Some(c) => {
                c.borrow_mut().enter(b'[');
                while seq.next_element_seed(DrainElement(c))?.is_some() {}
                c.borrow_mut().leave();
            }
            None => while seq.next_element_seed(self)?.is_some() {},
        }
        Ok(())
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        if let Some(c) = self.0 {
            c.borrow_mut().enter(b'{');
        }
        while map.next_key_seed(Drain(None))?.is_some() {
            map.next_value_seed(self)?;
        }
        if let Some(c) = self.0 {
            c.borrow_mut().leave();
        }
        Ok(())
    }
}

/// [`Capture::reparse`]'s document: the containers (each `[` or `{"":`) around a value.
struct Nested<'a>(&'a [u8]);

impl<'de> DeserializeSeed<'de> for Nested<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if self.0.is_empty() {
            Drain(None).deserialize(d)
        } else {
            d.deserialize_any(self)
        }
    }
}

impl Nested<'_> {
    fn scalar(self) {}
}

impl<'de> Visitor<'de> for Nested<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("the containers of a value")
    }
    scalars!();
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        seq.next_element_seed(Nested(&self.0[1..]))?;
        Drain(None).visit_seq(seq)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        if map.next_key_seed(Drain(None))?.is_some() {
            map.next_value_seed(Nested(&self.0[1..]))?;
        }
        Drain(None).visit_map(map)
    }
}

/// The input document: `{"states": [...]}`.
struct Document<'s, 'a>(&'s mut Stream<'a>);

impl<'de> DeserializeSeed<'de> for Document<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.0.capture.borrow_mut().mark(false);
        d.deserialize_any(self)
    }
}

impl Document<'_, '_> {
    fn scalar(self) {
        self.0.failures.shape = true;
    }
}

impl<'de> Visitor<'de> for Document<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object {\"states\": [...]}")
    }
    scalars!();
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<(), A::Error> {
        self.0.failures.shape = true;
        Drain(Some(self.0.capture)).visit_seq(seq)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let drain = Drain(Some(self.0.capture));
        self.0.capture.borrow_mut().enter(b'{');
        let mut states = false;
        while let Some(key) = map.next_key::<String>()? {
            if key != "states" {
                let failures = &mut self.0.failures;
                if failures.unknown_key.as_ref().is_none_or(|k| key < *k) {
                    failures.unknown_key = Some(key);
                }
                map.next_value_seed(drain)?;
            } else if states {
                self.0.failures.duplicate_states = true;
                map.next_value_seed(drain)?;
            } else {
                states = true;
                map.next_value_seed(States(&mut *self.0))?;
            }
        }
        self.0.capture.borrow_mut().leave();
        if !states {
            self.0.failures.shape = true;
        }
        Ok(())
    }
}

/// The `states` list: each state is parsed (into a `Value`: one state at a time), evaluated and
/// written before the next is read.
struct States<'s, 'a>(&'s mut Stream<'a>);

impl<'de> DeserializeSeed<'de> for States<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.0.capture.borrow_mut().mark(false);
        d.deserialize_any(self)
    }
}

impl States<'_, '_> {
    fn scalar(self) {
        self.0.failures.shape = true;
    }
}

impl<'de> Visitor<'de> for States<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of states")
    }
    scalars!();
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<(), A::Error> {
        self.0.failures.shape = true;
        Drain(Some(self.0.capture)).visit_map(map)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let stream = self.0;
        let capture = stream.capture;
        if !stream.failures.any() {
            stream.begin();
        }
        capture.borrow_mut().enter(b'[');
        let mut i = 0;
        while !stream.failures.any() {
            match seq.next_element_seed(OneState(capture))? {
                Some(state) => stream.state(i, &state),
                None => {
                    capture.borrow_mut().leave();
                    return Ok(());
                }
            }
            i += 1;
        }
        capture.borrow_mut().leave();
        Drain(Some(capture)).visit_seq(seq)
    }
}

/// One state of the list, parsed into a `Value`.
struct OneState<'c>(&'c RefCell<Capture>);

impl<'de> DeserializeSeed<'de> for OneState<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        self.0.borrow_mut().mark(true);
        Value::deserialize(d)
    }
}

/// A reader that fails on invalid UTF-8 as `read_to_string` does ("stream did not contain valid
/// UTF-8"), checking its input a block at a time as it passes through; each byte read is shown
/// to the capture, when there is one.
struct Utf8Checked<'c, R> {
    inner: R,
    buf: Box<[u8]>,
    /// `buf[pos..end]` is checked and not yet read; `buf[end..end + carry]` is the start of a
    /// character the next block completes.
    pos: usize,
    end: usize,
    carry: usize,
    capture: Option<&'c RefCell<Capture>>,
    /// The first error, returned by every read after it (the parser may not pass it on).
    failed: Option<(std::io::ErrorKind, String)>,
}

impl<'c, R: Read> Utf8Checked<'c, R> {
    fn new(inner: R, capture: Option<&'c RefCell<Capture>>) -> Self {
        Utf8Checked {
            inner,
            buf: vec![0; 1 << 16].into_boxed_slice(),
            pos: 0,
            end: 0,
            carry: 0,
            capture,
            failed: None,
        }
    }

    fn invalid() -> std::io::Error {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    }

    /// Refills `buf` with the next checked block; `end == 0` at the end of the input.
    fn fill(&mut self) -> std::io::Result<()> {
        self.buf.copy_within(self.end..self.end + self.carry, 0);
        let mut len = self.carry;
        (self.pos, self.end, self.carry) = (0, 0, 0);
        loop {
            let n = match self.inner.read(&mut self.buf[len..]) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            if n == 0 {
                // The end of the input: a character left incomplete is invalid.
                return if len == 0 {
                    Ok(())
                } else {
                    Err(Self::invalid())
                };
            }
            len += n;
            match std::str::from_utf8(&self.buf[..len]) {
                Ok(_) => {
                    (self.end, self.carry) = (len, 0);
                    return Ok(());
                }
                Err(e) if e.error_len().is_none() => {
                    // A character split at the end of the block: keep its start for the next.
                    self.end = e.valid_up_to();
                    self.carry = len - self.end;
                    if self.end > 0 {
                        return Ok(());
                    }
                }
                Err(_) => return Err(Self::invalid()),
            }
        }
    }
}

impl<R: Read> Read for Utf8Checked<'_, R> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        if let Some((kind, message)) = &self.failed {
            return Err(std::io::Error::new(*kind, message.clone()));
        }
        if self.pos == self.end
            && let Err(e) = self.fill()
        {
            self.failed = Some((e.kind(), e.to_string()));
            return Err(e);
        }
        let n = out.len().min(self.end - self.pos);
        let taken = &self.buf[self.pos..self.pos + n];
        out[..n].copy_from_slice(taken);
        if let Some(c) = self.capture {
            let mut c = c.borrow_mut();
            for &b in taken {
                c.took(b);
            }
        }
        self.pos += n;
        Ok(n)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The evaluation before issue 15 (the whole input parsed into one `Value` before any state
    /// was evaluated, the whole output built in memory): the oracle of the streamed one.
    fn whole_document(cc: &dyn PairEntry, input: &[u8]) -> Result<String, String> {
        let input = std::str::from_utf8(input)
            .map_err(|_| "cannot read stdin: stream did not contain valid UTF-8".to_string())?;
        let pair = cc.kernels();
        let doc: Value =
            serde_json::from_str(input).map_err(|e| format!("stdin is not valid JSON: {e}"))?;
        let shape =
            "the input must be an object {\"states\": [{\"q\": [...], \"qd\": [...]}, ...]}";
        let states = doc.get("states").and_then(Value::as_array).ok_or(shape)?;
        check_keys(doc.as_object().ok_or(shape)?, &["states"], "the input")?;
        let arms: Vec<&dyn ArmKernels> = (0..pair.model().arms.len())
            .filter_map(|i| pair.arm(i))
            .collect();
        let dofs: Vec<usize> = arms.iter().map(|a| a.dof()).collect();
        let total: usize = dofs.iter().sum();
        let mut text = format!(
            "{{\"n\":{},\"pair\":{},\"states\":[",
            json!(dofs),
            json!(pair.name())
        );
        for (i, s) in states.iter().enumerate() {
            let obj = s.as_object().ok_or_else(|| {
                format!("state {i} must be an object {{\"q\": [...], \"qd\": [...]}}")
            })?;
            check_keys(obj, &STATE_KEYS, &format!("state {i}"))?;
            let q = vector(s, i, "q", total)?;
            let qd = vector(s, i, "qd", total)?;
            let mut at = 0;
            let mut arm_out = Vec::new();
            for (arm, &n) in arms.iter().zip(&dofs) {
                arm_out.push(
                    arm_values(*arm, &q[at..at + n], &qd[at..at + n])
                        .map_err(|e| format!("state {i}: {e}"))?,
                );
                at += n;
            }
            let mut entry = closed_chain_values(cc, s, i, &q, &qd)?;
            entry.insert("arms".into(), Value::Array(arm_out));
            let entry = Value::Object(entry);
            let mut path = String::new();
            if first_non_finite(&entry, &mut path) {
                return Err(format!(
                    "state {i}: the output {} is not a finite number (inputs too large?)",
                    path.trim_start_matches('.')
                ));
            }
            if i > 0 {
                text.push(',');
            }
            text.push_str(&serde_json::to_string(&entry).map_err(|e| e.to_string())?);
        }
        text.push_str("]}\n");
        Ok(text)
    }

    fn streamed(cc: &dyn PairEntry, input: &[u8]) -> Result<String, String> {
        let mut out = Vec::new();
        evaluate_stream(cc, &mut &input[..], &mut out)?;
        Ok(String::from_utf8(out).unwrap())
    }

    /// Random edits of valid inputs (bytes and JSON-ish tokens deleted, inserted, replaced; the
    /// text cut short) give the same output or the same message streamed as read whole.
    #[test]
    fn streamed_evaluation_matches_the_whole_document_reading() {
        let cc = *coopdyn_generated::PAIRS
            .iter()
            .min_by_key(|p| p.dofs().iter().sum::<usize>())
            .unwrap();
        let n: usize = cc.dofs().iter().sum();
        let k = cc.task_dim() * (cc.dofs().len() - 1);
        let home = cc.model().home.map(|h| h.to_vec()).unwrap_or(vec![0.1; n]);
        let docs = [
            json!({"states": [{"q": home, "qd": vec![0.0; n]},
                              {"q": home, "qd": vec![0.0; n], "nu_dot": vec![0.5; n - k],
                               "eps": vec![1.0; k], "tau": vec![0.25; n]}]}),
            json!({"states": [{"q": home, "qd": vec![1e-3; n]}]}),
        ];
        let mut bases: Vec<Vec<u8>> = Vec::new();
        for d in &docs {
            bases.push(serde_json::to_vec(d).unwrap());
            bases.push(serde_json::to_vec_pretty(d).unwrap());
        }
        bases.push(
            "{\"states\": [], \"z\": [[{\"a\": [1, 2.5e3, {\"b\": null}]}], -0.0]}"
                .as_bytes()
                .to_vec(),
        );
        bases.push(
            "{\"x\u{e9}\": [1, {\"y\": [true, null, \"s\\\"\"]}], \"states\": []}"
                .as_bytes()
                .to_vec(),
        );
        let tokens: [&[u8]; 24] = [
            b"1e999",
            b"-",
            b"[",
            b"]",
            b"{",
            b"}",
            b",",
            b":",
            b"\"",
            b"\\",
            b"\n",
            b" ",
            b"nan",
            b"1.",
            b"0x",
            "\u{e9}".as_bytes(),
            b"\xff",
            b"tru",
            b"null",
            b"-1e400",
            b"\"q\"",
            b"00",
            b"\"states\"",
            b"[[[[",
        ];
        // FUZZ_SEED=<n> for another sequence of edits.
        let mut seed: u64 = std::env::var("FUZZ_SEED").map_or(0x15_e7a1, |v| v.parse().unwrap());
        let mut next = move |m: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % m as u64) as usize
        };
        let (mut same_error, mut same_output) = (0, 0);
        for case in 0..3000 {
            let mut bytes = bases[case % bases.len()].clone();
            for _ in 0..1 + next(6) {
                let at = next(bytes.len() + 1);
                let token = tokens[next(tokens.len())];
                match next(4) {
                    0 if at < bytes.len() => {
                        bytes.remove(at);
                    }
                    1 => bytes.splice(at..at, token.iter().copied()).for_each(drop),
                    2 if at < bytes.len() => bytes
                        .splice(at..at + 1, token.iter().copied())
                        .for_each(drop),
                    _ => bytes.truncate(at.max(1)),
                }
            }
            let want = whole_document(cc, &bytes);
            let got = streamed(cc, &bytes);
            if got
                .as_ref()
                .err()
                .is_some_and(|e| e.contains("duplicate key"))
            {
                continue; // refused now; the whole-document reading took the last `states`
            }
            assert_eq!(got, want, "input {:?}", String::from_utf8_lossy(&bytes));
            if want.is_ok() {
                same_output += 1;
            } else {
                same_error += 1;
            }
        }
        assert!(
            same_error > 1500 && same_output > 50,
            "{same_error} {same_output}"
        );
    }

    /// A reader that returns at most `step` bytes per call.
    struct Trickle<'a>(&'a [u8], usize);

    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            let n = self.0.len().min(self.1).min(out.len());
            out[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    fn through(bytes: &[u8], step: usize) -> std::io::Result<Vec<u8>> {
        let mut out = Vec::new();
        Utf8Checked::new(Trickle(bytes, step), None).read_to_end(&mut out)?;
        Ok(out)
    }

    #[test]
    fn utf8_is_checked_across_reads_of_any_size() {
        let text = "a\u{e9}\u{20ac}\u{1f600}z".repeat(30_000);
        for step in [1, 2, 3, 5, 7, 4096, 65_535, 65_536, 1 << 20] {
            assert_eq!(through(text.as_bytes(), step).unwrap(), text.as_bytes());
            for bad in [&b"\xff"[..], b"\xe2\x82", b"\xc3(", b"\xed\xa0\x80"] {
                let mut bytes = text.as_bytes()[..1000].to_vec();
                bytes.extend_from_slice(bad);
                let e = through(&bytes, step).unwrap_err();
                assert_eq!(e.to_string(), "stream did not contain valid UTF-8");
            }
        }
        assert_eq!(through(b"", 1).unwrap(), b"");
    }
}
