//! The evaluation in progress for `coopdyn eval`: [`Failures`] by precedence, [`Stream`] (the
//! output in blocks), and the seeds that walk the document one state at a time ([`Document`],
//! [`States`], [`OneState`]).

use coopdyn_tools::registry::PairEntry;
use serde::Deserialize;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Value, json};
use std::cell::RefCell;
use std::fmt;
use std::io::Write;

use super::parse::{Capture, Drain};
use super::{Layout, state_entry};

/// Output is handed to stdout in blocks of at least this many bytes, each ending after a
/// complete state: an error within the first block leaves stdout empty.
pub(super) const BLOCK: usize = 1 << 20;

/// What went wrong, kept until the whole input has been read, so that an input gives the message
/// it gave when the whole document was parsed before any state was evaluated: a read error
/// (invalid UTF-8 anywhere) before a JSON syntax error anywhere, before a wrong shape, before an
/// unknown top-level key (the alphabetically first, as the sorted map listed them), before the
/// first failing state, before a failed write. After the first failure nothing more is evaluated
/// or written; the rest of the input is only parsed.
#[derive(Default)]
pub(super) struct Failures {
    pub(super) read: Option<String>,
    pub(super) syntax: Option<String>,
    pub(super) shape: bool,
    pub(super) unknown_key: Option<String>,
    pub(super) duplicate_states: bool,
    pub(super) state: Option<String>,
    pub(super) write: Option<String>,
}

impl Failures {
    /// Whether evaluation and output have stopped.
    pub(super) fn any(&self) -> bool {
        self.read.is_some()
            || self.syntax.is_some()
            || self.shape
            || self.unknown_key.is_some()
            || self.duplicate_states
            || self.state.is_some()
            || self.write.is_some()
    }

    /// The message to report, by the precedence above.
    pub(super) fn message(self) -> Option<String> {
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
pub(super) struct Stream<'a> {
    pub(super) cc: &'a dyn PairEntry,
    pub(super) layout: Layout,
    pub(super) out: &'a mut dyn Write,
    pub(super) buf: Vec<u8>,
    pub(super) capture: &'a RefCell<Capture>,
    pub(super) failures: Failures,
}

impl Stream<'_> {
    /// Starts the output document (`{"n": …, "pair": …, "states": [`).
    pub(super) fn begin(&mut self) {
        let head = format!(
            "{{\"n\":{},\"pair\":{},\"states\":[",
            json!(self.layout.dofs),
            json!(self.cc.kernels().name())
        );
        self.buf.extend_from_slice(head.as_bytes());
    }

    /// Evaluates and writes state `i`, or records why it cannot be.
    pub(super) fn state(&mut self, i: usize, s: &Value) {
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
    pub(super) fn flush(&mut self) {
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

/// The input document: `{"states": [...]}`.
pub(super) struct Document<'s, 'a>(pub(super) &'s mut Stream<'a>);

impl<'de> DeserializeSeed<'de> for Document<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.0.capture.borrow_mut().mark(false);
        d.deserialize_any(self)
    }
}

impl Document<'_, '_> {
    pub(super) fn scalar(self) {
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
pub(super) struct States<'s, 'a>(pub(super) &'s mut Stream<'a>);

impl<'de> DeserializeSeed<'de> for States<'_, '_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        self.0.capture.borrow_mut().mark(false);
        d.deserialize_any(self)
    }
}

impl States<'_, '_> {
    pub(super) fn scalar(self) {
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
pub(super) struct OneState<'c>(pub(super) &'c RefCell<Capture>);

impl<'de> DeserializeSeed<'de> for OneState<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        self.0.borrow_mut().mark(true);
        Value::deserialize(d)
    }
}
