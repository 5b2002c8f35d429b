//! Reading the JSON input for `coopdyn eval` without keeping it: [`Capture`] (the bytes of the
//! current value, for the message a whole-document parse gives), [`Drain`] (parse and discard),
//! [`Nested`], and [`Utf8Checked`] (the UTF-8 check on the way in).

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use std::cell::RefCell;
use std::fmt;
use std::io::Read;

/// The bytes the parser has taken since the start of the value it is in, where that value starts
/// (line and column) and the containers around it: on a JSON syntax error, [`Capture::reparse`]
/// parses the same bytes at the same place from a slice, for the message (and column) a reading of
/// the whole text from memory gives. (Reading from a stream, `serde_json` counts in the column a
/// byte it has only looked at: "number out of range" came one column later.)
pub(super) struct Capture {
    pub(super) bytes: Vec<u8>,
    /// False when the bytes since the mark are not all kept (more than [`CAPTURE_LIMIT`], or a
    /// mark where the parser's position was not recognised): the streamed message is reported.
    pub(super) valid: bool,
    /// Line (from 1) and column (bytes before it on its line) of the next byte.
    pub(super) line: usize,
    pub(super) col: usize,
    /// The last byte taken and its position.
    pub(super) last: Option<(u8, usize, usize)>,
    /// Position of `bytes[0]`.
    pub(super) start: (usize, usize),
    /// The open containers (`[` or `{`) around the parser, and those around the value at the
    /// mark.
    pub(super) stack: Vec<u8>,
    pub(super) marked: Vec<u8>,
}

/// At most this many bytes of one value are kept for [`Capture::reparse`].
pub(super) const CAPTURE_LIMIT: usize = 64 << 20;

impl Capture {
    pub(super) fn new() -> Self {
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
    pub(super) fn took(&mut self, b: u8) {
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
    pub(super) fn mark(&mut self, element: bool) {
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

    pub(super) fn enter(&mut self, container: u8) {
        self.stack.push(container);
    }

    pub(super) fn leave(&mut self) {
        self.stack.pop();
    }

    /// The error a parse of the whole text from memory gives: the bytes since the mark, after
    /// the same containers and at the same line and column. `None` when that cannot be told.
    pub(super) fn reparse(&self) -> Option<serde_json::Error> {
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
pub(super) struct Drain<'c>(pub(super) Option<&'c RefCell<Capture>>);

/// [`Drain`] of an element of a list (see [`Capture::mark`]).
pub(super) struct DrainElement<'c>(pub(super) &'c RefCell<Capture>);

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
    pub(super) fn scalar(self) {}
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
pub(super) struct Nested<'a>(pub(super) &'a [u8]);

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
    pub(super) fn scalar(self) {}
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

/// A reader that fails on invalid UTF-8 as `read_to_string` does ("stream did not contain valid
/// UTF-8"), checking its input a block at a time as it passes through; each byte read is shown
/// to the capture, when there is one.
pub(super) struct Utf8Checked<'c, R> {
    pub(super) inner: R,
    pub(super) buf: Box<[u8]>,
    /// `buf[pos..end]` is checked and not yet read; `buf[end..end + carry]` is the start of a
    /// character the next block completes.
    pub(super) pos: usize,
    pub(super) end: usize,
    pub(super) carry: usize,
    pub(super) capture: Option<&'c RefCell<Capture>>,
    /// The first error, returned by every read after it (the parser may not pass it on).
    pub(super) failed: Option<(std::io::ErrorKind, String)>,
}

impl<'c, R: Read> Utf8Checked<'c, R> {
    pub(super) fn new(inner: R, capture: Option<&'c RefCell<Capture>>) -> Self {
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

    pub(super) fn invalid() -> std::io::Error {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    }

    /// Refills `buf` with the next checked block; `end == 0` at the end of the input.
    pub(super) fn fill(&mut self) -> std::io::Result<()> {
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
