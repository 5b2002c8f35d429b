//! The checked-in C headers (`capi/include`) are the ones [`coopdyn_capi::header`] writes for the
//! compiled-in pairs: the functions, lengths and status bits of this build. A header that differs
//! fails with its first differing line; `COOPDYN_BLESS=1` rewrites the headers instead (review
//! the diff like code). Pairs that are not bundled (`COOPDYN_PAIR`) have no checked-in header and
//! are skipped; a checked-in header of a compiled-in pair without a C ABI fails. CI (`.ci/run`)
//! runs this with every bundled pair compiled in.

use coopdyn_capi::header;
use std::path::Path;

const CRATE: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn checked_in_headers_match_the_code() {
    let include = Path::new(CRATE).join("include");
    let robots = Path::new(CRATE).join("../robots");
    let bless = std::env::var_os("COOPDYN_BLESS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (file, text) in header::files() {
        let bundled = file == "coopdyn.h"
            || file
                .strip_prefix("coopdyn_")
                .and_then(|f| f.strip_suffix(".h"))
                .is_some_and(|pair| robots.join(pair).join("pair.toml").is_file());
        if !bundled {
            continue;
        }
        let path = include.join(&file);
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if old == text {
            continue;
        }
        if bless {
            std::fs::write(&path, &text).expect("write the header");
            continue;
        }
        let first = old
            .lines()
            .zip(text.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(old.lines().count().min(text.lines().count()));
        stale.push(format!(
            "{file}: line {}: checked in {:?}, the code writes {:?}",
            first + 1,
            old.lines().nth(first).unwrap_or("(end of file)"),
            text.lines().nth(first).unwrap_or("(end of file)")
        ));
    }
    // A checked-in header of a compiled-in pair that the code no longer writes (a pair that
    // lost its C ABI, e.g. on a moving base) is stale too.
    let written: Vec<String> = header::files().into_iter().map(|(f, _)| f).collect();
    let compiled: Vec<&str> = coopdyn_generated::PAIRS
        .iter()
        .map(|p| p.model().name)
        .collect();
    for entry in std::fs::read_dir(&include).expect("capi/include") {
        let file = entry.expect("capi/include entry").file_name();
        let file = file.to_string_lossy();
        let pair = file
            .strip_prefix("coopdyn_")
            .and_then(|f| f.strip_suffix(".h"));
        if let Some(pair) = pair
            && compiled.contains(&pair)
            && !written.iter().any(|w| *w == *file)
        {
            stale.push(format!(
                "{file}: checked in, but pair `{pair}` has no C ABI"
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "stale C headers (regenerate with COOPDYN_BLESS=1 cargo test --release -p coopdyn-capi \
         --features all-pairs --test header, and review the diff):\n{}",
        stale.join("\n")
    );
}

#[test]
fn every_status_flag_has_a_description() {
    for (bit, name) in header::chain_flags() {
        assert!(
            header::flag_doc(name).is_some(),
            "status flag {name} (bit {bit}) has no description in capi/src/header.rs"
        );
    }
    let names: Vec<&str> = header::chain_flags().iter().map(|f| f.1).collect();
    assert!(names.contains(&"fatal") && names.contains(&"invalid_argument"));
}
