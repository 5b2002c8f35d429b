//! Issue 6: bad input to the CLI (`coopdyn eval`, `coopdyn simulate`) gives ONE line
//! `error: ...` on stderr and a non-zero exit, never a panic, a backtrace or a silent NaN
//! (`serde_json` would write NaN as `null`). The built binary is run with stdin.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_coopdyn"));
    c.env("RUST_BACKTRACE", "1");
    c
}

fn run(args: &[&str], stdin: &[u8]) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run coopdyn");
    let mut input = child.stdin.take().unwrap();
    let data = stdin.to_vec();
    // Write from a thread: the child may exit (error) before reading everything.
    let writer = std::thread::spawn(move || {
        let _ = input.write_all(&data);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

/// The failure is clean: exit code 1, nothing on stdout, exactly one stderr line
/// `error: ...` containing `want`. Returns the line.
fn fails_cleanly(args: &[&str], stdin: &[u8], want: &str) -> String {
    let out = run(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !err.contains("panicked") && !err.contains("stack backtrace"),
        "{args:?}: panic:\n{err}"
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "{args:?}: exit status, stderr:\n{err}"
    );
    assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "{args:?}: want one stderr line, got:\n{err}"
    );
    assert!(lines[0].starts_with("error: "), "{args:?}: {err}");
    assert!(lines[0].contains(want), "{args:?}: want {want:?} in {err}");
    lines[0].to_string()
}

/// The failure is clean (exit code 1, exactly one stderr line `error: ...` containing `want`)
/// after some output: stdout is empty or the beginning of `complete` (the output of the same
/// states without the error) up to the end of some state, without the closing `]}`, so that it
/// never parses as a result.
fn fails_after_output(args: &[&str], stdin: &[u8], want: &str, complete: &[u8]) {
    let out = run(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{args:?}: panic:\n{err}");
    assert_eq!(out.status.code(), Some(1), "{args:?}: stderr:\n{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: want one stderr line:\n{err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains(want),
        "{err}"
    );
    let partial = &out.stdout;
    assert!(
        partial.len() < complete.len(),
        "{args:?}: the whole output was written"
    );
    assert_eq!(
        partial[..],
        complete[..partial.len()],
        "not a prefix of the output"
    );
    if !partial.is_empty() {
        assert_eq!(complete[partial.len()], b',', "cut inside a state");
        assert!(serde_json::from_slice::<serde_json::Value>(partial).is_err());
    }
}

/// The first compiled-in pair: its name, `n = Σ N_i` joints, `k = M(N − 1)` entries of `ε` (so
/// `ν` has `n − k`) and its home pose.
fn pair() -> (&'static str, usize, usize, Vec<f64>) {
    let p = coopdyn_generated::PAIRS[0];
    let m = p.model();
    let n: usize = p.dofs().iter().sum();
    assert_eq!(n, m.arms.iter().map(|a| a.dof()).sum::<usize>());
    let k = p.task_dim() * (m.arms.len() - 1);
    let q = m.home.map(|h| h.to_vec()).unwrap_or_else(|| vec![0.0; n]);
    (m.name, n, k, q)
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    )
}

fn eval_fails(stdin: &str, want: &str) -> String {
    let (name, ..) = pair();
    fails_cleanly(&["eval", "--pair", name], stdin.as_bytes(), want)
}

#[test]
fn eval_accepts_a_valid_state() {
    let (name, n, k, q) = pair();
    let input = format!(
        "{{\"states\":[{{\"q\":{},\"qd\":{},\"nu_dot\":{},\"eps\":{},\"tau\":{}}}]}}",
        list(&q),
        list(&vec![0.0; n]),
        list(&vec![0.1; n - k]),
        list(&vec![0.0; k]),
        list(&vec![0.5; n]),
    );
    let out = run(&["eval", "--pair", name], input.as_bytes());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["pair"], name);
    let s = &v["states"][0];
    for key in ["D", "A", "control_tau", "fd_qdd", "arms"] {
        assert!(!s[key].is_null(), "{key}");
    }
}

#[test]
fn eval_malformed_input() {
    eval_fails(
        "",
        "stdin is not valid JSON: EOF while parsing a value at line 1 column 0",
    );
    eval_fails("   \n ", "stdin is not valid JSON: EOF while parsing");
    eval_fails(
        "{\"states\": [{\"q\": [1,2",
        "EOF while parsing a list at line 1 column 22",
    );
    eval_fails(
        "{\"states\": []} trailing",
        "trailing characters at line 1 column 16",
    );
    eval_fails("{'states': []}", "key must be a string at line 1 column 2");
    eval_fails(&"[".repeat(100_000), "recursion limit exceeded");
    let (name, ..) = pair();
    fails_cleanly(
        &["eval", "--pair", name],
        b"\xff\xfe{\"states\":[]}",
        "cannot read stdin: stream did not contain valid UTF-8",
    );
}

#[test]
fn eval_wrong_shape_and_unknown_or_missing_keys() {
    let (_, n, k, q) = pair();
    let shape = "the input must be an object {\"states\": [{\"q\": [...], \"qd\": [...]}, ...]}";
    for doc in [
        "[1, 2]",
        "3",
        "null",
        "{}",
        "{\"states\": 3}",
        "{\"state\": []}",
    ] {
        eval_fails(doc, shape);
    }
    eval_fails(
        "{\"states\": [], \"extra\": 1}",
        "the input: unknown key \"extra\" (known keys: states)",
    );
    eval_fails("{\"states\": [3]}", "state 0 must be an object");
    let z = list(&vec![0.0; n]);
    let qs = list(&q);
    eval_fails(
        &format!("{{\"states\":[{{\"qd\":{z}}}]}}"),
        &format!("state 0: missing \"q\" (a list of {n} numbers)"),
    );
    eval_fails(
        &format!("{{\"states\":[{{\"q\":{qs},\"qd\":{z}}},{{\"q\":{qs}}}]}}"),
        &format!("state 1: missing \"qd\" (a list of {n} numbers)"),
    );
    eval_fails(
        &format!("{{\"states\":[{{\"q\":{qs},\"qd\":{z},\"tua\":{z}}}]}}"),
        "state 0: unknown key \"tua\" (known keys: q, qd, nu_dot, eps, tau, h_sigma, h_x, h_int_d, base_p, base_R, base_v, f_b, base_acc_d)",
    );
    eval_fails(
        &format!(
            "{{\"states\":[{{\"q\":{qs},\"qd\":{z},\"nu_dot\":{}}}]}}",
            list(&vec![0.0; n - k])
        ),
        "state 0: \"nu_dot\" and \"eps\" go together (the control law needs both)",
    );
    // De Pascali's keys: M entries per end effector, the allocator's two inputs together.
    let ee = k + k / (coopdyn_generated::PAIRS[0].model().arms.len() - 1);
    eval_fails(
        &format!(
            "{{\"states\":[{{\"q\":{qs},\"qd\":{z},\"h_x\":{}}}]}}",
            list(&vec![0.0; ee])
        ),
        "state 0: \"h_x\" and \"h_int_d\" go together (the allocator needs both)",
    );
    eval_fails(
        &format!(
            "{{\"states\":[{{\"q\":{qs},\"qd\":{z},\"h_sigma\":{}}}]}}",
            list(&vec![0.0; ee + 1])
        ),
        &format!("state 0: \"h_sigma\" has {} entries, expected {ee}", ee + 1),
    );
}

#[test]
fn eval_wrong_lengths_and_types() {
    let (_, n, k, q) = pair();
    let (qs, z) = (list(&q), list(&vec![0.0; n]));
    let state = |extra: &str| format!("{{\"states\":[{{\"q\":{qs},\"qd\":{z}{extra}}}]}}");
    for len in [0, 1, n - 1, n + 1, 1000] {
        let v = list(&vec![0.0; len]);
        eval_fails(
            &format!("{{\"states\":[{{\"q\":{v},\"qd\":{z}}}]}}"),
            &format!("state 0: \"q\" has {len} entries, expected {n}"),
        );
        eval_fails(
            &state(&format!(",\"tau\":{v}")),
            &format!("state 0: \"tau\" has {len} entries, expected {n}"),
        );
    }
    eval_fails(
        &state(&format!(",\"nu_dot\":[0],\"eps\":{}", list(&vec![0.0; k]))),
        &format!("state 0: \"nu_dot\" has 1 entries, expected {}", n - k),
    );
    eval_fails(
        &state(&format!(
            ",\"nu_dot\":{},\"eps\":[]",
            list(&vec![0.0; n - k])
        )),
        &format!("state 0: \"eps\" has 0 entries, expected {k}"),
    );
    for bad in ["\"abc\"", "{}", "3", "null", "true"] {
        eval_fails(
            &format!("{{\"states\":[{{\"q\":{bad},\"qd\":{z}}}]}}"),
            &format!("state 0: \"q\" must be a list of {n} numbers"),
        );
    }
    for bad in ["\"1\"", "null", "[1]", "true", "{}"] {
        let mut v: Vec<String> = vec!["0".into(); n];
        v[n - 1] = bad.into();
        eval_fails(
            &format!("{{\"states\":[{{\"q\":{qs},\"qd\":[{}]}}]}}", v.join(",")),
            &format!("state 0: \"qd\"[{}] is not a finite number", n - 1),
        );
    }
}

#[test]
fn eval_non_finite_numbers() {
    let (_, n, _, q) = pair();
    let z = list(&vec![0.0; n]);
    // JSON has no NaN or infinity: serde_json rejects the literals and overflowing exponents.
    for (lit, want) in [
        ("NaN", "expected value at line 1 column 18"),
        ("Infinity", "expected value at line 1 column 18"),
        ("-Infinity", "invalid number at line 1 column 19"),
        ("nan", "expected ident at line 1 column 19"),
    ] {
        eval_fails(
            &format!("{{\"states\":[{{\"q\":[{lit}],\"qd\":{z}}}]}}"),
            &format!("stdin is not valid JSON: {want}"),
        );
    }
    for lit in ["1e999", "-1e999", "1e309"] {
        eval_fails(
            &format!("{{\"states\":[{{\"q\":[{lit}],\"qd\":{z}}}]}}"),
            "stdin is not valid JSON: number out of range at line 1 column",
        );
    }
    // Finite inputs whose outputs overflow are errors too, not `null`s in the output.
    let qs = list(&q);
    eval_fails(
        &format!(
            "{{\"states\":[{{\"q\":{qs},\"qd\":{}}}]}}",
            list(&vec![1e200; n])
        ),
        "state 0: the output ",
    );
}

#[test]
fn eval_unknown_pair() {
    let (name, ..) = pair();
    let line = fails_cleanly(
        &["eval", "--pair", "nope"],
        b"{\"states\":[]}",
        "unknown pair 'nope'",
    );
    assert!(line.contains(name), "{line}");
    fails_cleanly(
        &["eval", "--pair", ""],
        b"{\"states\":[]}",
        "unknown pair ''",
    );
}

#[test]
fn eval_huge_input() {
    let (name, n, _, q) = pair();
    let state = format!("{{\"q\":{},\"qd\":{}}}", list(&q), list(&vec![0.1; n]));
    let count = 20_000;
    let input = format!("{{\"states\":[{}]}}", vec![state; count].join(","));
    let t = std::time::Instant::now();
    let out = run(&["eval", "--pair", name], input.as_bytes());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["states"].as_array().unwrap().len(), count);
    assert!(t.elapsed().as_secs() < 60, "{:?}", t.elapsed());
    // A huge bad input fails on its first bad state; the states before it were already written
    // (the output is streamed): stdout holds the beginning of the document, never all of it.
    let bad = format!("{}{}", &input[..input.len() - 2], ",{\"q\":[1]}]}");
    fails_after_output(
        &["eval", "--pair", name],
        bad.as_bytes(),
        &format!("state {count}: \"q\" has 1 entries"),
        &out.stdout,
    );
    // Megabytes of digits.
    let digits = format!("{{\"states\":[{{\"q\":[{}]}}]}}", "9".repeat(5_000_000));
    eval_fails(&digits, "number out of range");
}

/// The input is read state by state, and still gives the message the whole-document reading
/// gave: a JSON syntax error or invalid UTF-8 anywhere wins over a bad state before it; a wrong
/// shape over an unknown top-level key (the alphabetically first), which wins over the states
/// before or after it; values that are not used are checked as JSON all the same. A second
/// `states` is refused (it used to replace the first).
#[test]
fn eval_streamed_input_reports_what_the_whole_document_would() {
    let (name, n, _, q) = pair();
    let good = format!("{{\"q\":{},\"qd\":{}}}", list(&q), list(&vec![0.0; n]));
    let shape = "the input must be an object {\"states\": [{\"q\": [...], \"qd\": [...]}, ...]}";
    eval_fails(
        &format!("{{\"states\":[{{\"q\":[1]}},{good}"),
        "stdin is not valid JSON: EOF while parsing a list",
    );
    eval_fails(
        &format!("{{\"states\":[{good},{{\"q\":[1]}},{good},]}}"),
        "stdin is not valid JSON: trailing comma",
    );
    fails_cleanly(
        &["eval", "--pair", name],
        format!("{{\"states\":[{good},,]}} \u{e9}\u{e9}").as_bytes(),
        "stdin is not valid JSON: expected value",
    );
    let mut bad_utf8 = format!("{{\"states\":[{good},,]}} ").into_bytes();
    bad_utf8.extend_from_slice(b"\xff");
    fails_cleanly(
        &["eval", "--pair", name],
        &bad_utf8,
        "cannot read stdin: stream did not contain valid UTF-8",
    );
    eval_fails(
        &format!("{{\"states\":[{good}],\"extra\":1}}"),
        "the input: unknown key \"extra\" (known keys: states)",
    );
    eval_fails(
        &format!("{{\"zz\":1,\"states\":[{good},{{\"q\":[1]}}],\"aa\":2}}"),
        "the input: unknown key \"aa\" (known keys: states)",
    );
    eval_fails("{\"extra\":1,\"states\":{\"q\":[1]}}", shape);
    eval_fails("{\"extra\":1}", shape);
    eval_fails(
        &format!("{{\"states\":[{good}],\"states\":[]}}"),
        "the input: duplicate key \"states\"",
    );
    eval_fails(
        &format!("{{\"extra\":{}}}", "[".repeat(1000)),
        "stdin is not valid JSON: recursion limit exceeded at line 1 column 136",
    );
    eval_fails(
        "{\"extra\": [1e999], \"states\": []}",
        "stdin is not valid JSON: number out of range at line 1 column 16",
    );
    // Multi-byte characters across the reader's 64 KiB blocks are fine.
    let key = "\u{e9}\u{20ac}\u{1f600}".repeat(20_000);
    let line = eval_fails(
        &format!("{{\"states\":[{good}],\"{key}\":1}}"),
        "the input: unknown key \"",
    );
    assert!(line.contains(&key), "the key is read back intact");
}

#[test]
fn a_closed_stdout_pipe_is_an_error_not_a_panic() {
    let (name, n, _, q) = pair();
    let state = format!("{{\"q\":{},\"qd\":{}}}", list(&q), list(&vec![0.0; n]));
    let input = format!("{{\"states\":[{}]}}", vec![state; 2000].join(","));
    let mut child = bin()
        .args(["eval", "--pair", name])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // nobody reads
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(
        err.trim_end(),
        "error: cannot write to stdout: Broken pipe (os error 32)"
    );
}

#[test]
fn simulate_bad_arguments() {
    let (name, ..) = pair();
    let dir = std::env::temp_dir().join(format!("coopdyn_cli_errors_{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let sim = |extra: &[&str], want: &str| {
        let mut args = vec![
            "simulate",
            "--pair",
            name,
            "--scenario",
            "hold",
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        fails_cleanly(&args, b"", want)
    };
    for (flag, v, want) in [
        (
            "--mass-factor",
            "nan",
            "--mass-factor must be a finite number > 0 (got NaN)",
        ),
        (
            "--mass-factor",
            "inf",
            "--mass-factor must be a finite number > 0 (got inf)",
        ),
        (
            "--mass-factor",
            "-1",
            "--mass-factor must be a finite number > 0 (got -1)",
        ),
        (
            "--mass-factor",
            "0",
            "--mass-factor must be a finite number > 0 (got 0)",
        ),
        (
            "--inertia-factor",
            "NaN",
            "--inertia-factor must be a finite number > 0 (got NaN)",
        ),
        (
            "--inertia-factor",
            "-inf",
            "--inertia-factor must be a finite number > 0 (got -inf)",
        ),
        (
            "--torque-noise",
            "nan",
            "--torque-noise must be a finite number >= 0 (N m) (got NaN)",
        ),
        (
            "--torque-noise",
            "-0.5",
            "--torque-noise must be a finite number >= 0 (N m) (got -0.5)",
        ),
        (
            "--torque-noise",
            "inf",
            "--torque-noise must be a finite number >= 0 (N m) (got inf)",
        ),
    ] {
        sim(&[&format!("{flag}={v}")], want);
    }
    // The checks come before the output folder is created.
    assert!(!dir.exists());
    // Every compiled-in pair can be simulated: an unknown one is reported with the list.
    let line = fails_cleanly(
        &[
            "simulate",
            "--pair",
            "nope",
            "--scenario",
            "hold",
            "--out",
            out,
        ],
        b"",
        "unknown pair 'nope' (compiled-in pairs: ",
    );
    for p in coopdyn_generated::PAIRS {
        assert!(line.contains(p.model().name), "{line}");
    }
    fails_cleanly(
        &[
            "simulate",
            "--pair",
            name,
            "--scenario",
            "nope",
            "--out",
            out,
        ],
        b"",
        "unknown scenario 'nope' (scenarios: ",
    );
    fails_cleanly(
        &[
            "simulate",
            "--pair",
            name,
            "--scenario",
            "hold",
            "--out",
            "/proc/coopdyn/x",
        ],
        b"",
        "cannot create /proc/coopdyn/x",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Usage errors come from clap: `error: ...` first, then a usage hint (exit code 2).
#[test]
fn usage_errors_do_not_panic() {
    for args in [
        &["eval"][..],
        &["simulate", "--mass-factor", "abc"],
        &["frobnicate"],
    ] {
        let out = run(args, b"");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{err}"
        );
    }
}
