//! Issue 15: `coopdyn eval` runs in constant memory, reading and writing one state at a time.
//! 200 000 states (20 000 in a debug build) go through pipes, written and read as they go so
//! that this process stays small; the child's peak resident set comes from
//! `getrusage(RUSAGE_CHILDREN)`. Linux counts into a child's peak the parent's at spawn time
//! (`posix_spawn` shares the parent's memory until `exec`), so the reading is an upper bound.
//! Its own test binary: no other test's children are counted.
#![cfg(target_os = "linux")]

use serde::de::{Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::io::{BufReader, BufWriter, Write};
use std::process::{Command, Stdio};

/// The largest peak resident set (bytes) of the children waited for so far.
fn children_peak_rss() -> u64 {
    // SAFETY: `getrusage` fills the zero-initialised plain-data struct it is given.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    assert_eq!(r, 0, "getrusage");
    usage.ru_maxrss as u64 * 1024 // KiB on Linux
}

/// Counts the `states` of an output document without keeping them.
struct CountStates;

impl<'de> Visitor<'de> for CountStates {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("the output document")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<usize, A::Error> {
        let mut count = None;
        while let Some(key) = map.next_key::<String>()? {
            if key == "states" {
                count = Some(map.next_value_seed(Count)?);
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        count.ok_or_else(|| serde::de::Error::missing_field("states"))
    }
}

struct Count;

impl<'de> serde::de::DeserializeSeed<'de> for Count {
    type Value = usize;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Count {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of states")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<usize, A::Error> {
        let mut n = 0;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            n += 1;
        }
        Ok(n)
    }
}

/// Runs `coopdyn eval --pair name` on `count` copies of `state`; returns the number of states in
/// its output.
fn eval_states(name: &str, state: &str, count: usize) -> usize {
    let mut child = Command::new(env!("CARGO_BIN_EXE_coopdyn"))
        .args(["eval", "--pair", name])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run coopdyn");
    let stdin = child.stdin.take().unwrap();
    let state = state.to_string();
    let writer = std::thread::spawn(move || -> std::io::Result<()> {
        let mut w = BufWriter::new(stdin);
        w.write_all(b"{\"states\":[")?;
        for i in 0..count {
            if i > 0 {
                w.write_all(b",")?;
            }
            w.write_all(state.as_bytes())?;
        }
        w.write_all(b"]}")?;
        w.flush()
    });
    let stdout = BufReader::with_capacity(1 << 16, child.stdout.take().unwrap());
    let counted = serde_json::Deserializer::from_reader(stdout).deserialize_map(CountStates);
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().expect("write the input");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    counted.expect("the output is one JSON document")
}

#[test]
fn eval_peak_memory_does_not_grow_with_the_number_of_states() {
    // The compiled-in pair with the fewest joints: the smallest output per state, the fastest run.
    let pair = coopdyn_generated::PAIRS
        .iter()
        .min_by_key(|p| p.dofs().iter().sum::<usize>())
        .expect("a compiled-in pair");
    let m = pair.model();
    let n: usize = pair.dofs().iter().sum();
    let q: Vec<f64> = m.home.map(|h| h.to_vec()).unwrap_or_else(|| vec![0.1; n]);
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", items.join(","))
    };
    let state = format!("{{\"q\":{},\"qd\":{}}}", list(&q), list(&vec![0.1; n]));
    let count = if cfg!(debug_assertions) {
        20_000
    } else {
        200_000
    };

    assert_eq!(eval_states(m.name, &state, count / 10), count / 10);
    let small = children_peak_rss();
    let t = std::time::Instant::now();
    assert_eq!(eval_states(m.name, &state, count), count);
    let large = children_peak_rss();
    eprintln!(
        "{}: peak RSS {:.1} MiB for {} states, {:.1} MiB for {count} ({:.1} s)",
        m.name,
        small as f64 / (1 << 20) as f64,
        count / 10,
        large as f64 / (1 << 20) as f64,
        t.elapsed().as_secs_f64()
    );
    // Before issue 15 the whole output was built in memory: ≈ 15 KiB per ur5_pair state.
    assert!(
        large <= small + (4 << 20),
        "peak memory grew from {small} to {large} bytes with 10× the states"
    );
    assert!(large < 64 << 20, "peak memory {large} bytes");
}
