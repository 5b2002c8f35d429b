//! The streamed evaluation against the whole-document one it replaced.

use super::*;

/// The evaluation before issue 15 (the whole input parsed into one `Value` before any state
/// was evaluated, the whole output built in memory): the oracle of the streamed one.
fn whole_document(cc: &dyn PairEntry, input: &[u8]) -> Result<String, String> {
    let input = std::str::from_utf8(input)
        .map_err(|_| "cannot read stdin: stream did not contain valid UTF-8".to_string())?;
    let pair = cc.kernels();
    let doc: Value =
        serde_json::from_str(input).map_err(|e| format!("stdin is not valid JSON: {e}"))?;
    let shape = "the input must be an object {\"states\": [{\"q\": [...], \"qd\": [...]}, ...]}";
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
        if let Some(Value::Array(world)) = entry.remove("arms_world") {
            for (arm, w) in arm_out.iter_mut().zip(world) {
                if let (Value::Object(a), Value::Object(w)) = (arm, w) {
                    a.extend(w);
                }
            }
        }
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
