//! The emitted code of every bundled pair, guarded by insta snapshots (review a snapshot diff as
//! a code diff: `cargo insta review`), and the generator's determinism.

use std::path::PathBuf;

fn bundled_pairs() -> Vec<PathBuf> {
    let robots = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("robots");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&robots)
        .expect("robots/ folder")
        .filter_map(|e| e.ok().map(|e| e.path().join("pair.toml")))
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    assert!(
        v.len() >= 4,
        "expected at least four bundled pairs in {}",
        robots.display()
    );
    v
}

#[test]
fn emitted_code_of_every_bundled_pair_matches_its_snapshot() {
    for path in bundled_pairs() {
        let pair = coopdyn_codegen::load_pair(&path).unwrap_or_else(|e| panic!("{e}"));
        let generated = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair));
        insta::with_settings!({ snapshot_path => "snapshots", prepend_module_to_snapshot => false, omit_expression => true }, {
            insta::assert_snapshot!(format!("emitted_{}", pair.name), generated.source);
        });
    }
}

#[test]
fn generation_is_byte_for_byte_deterministic() {
    for path in bundled_pairs() {
        let a = coopdyn_codegen::load_pair(&path).unwrap();
        let b = coopdyn_codegen::load_pair(&path).unwrap();
        let first = coopdyn_codegen::emit::generate(std::slice::from_ref(&a)).source;
        // A second generation in another thread (fresh graph, fresh hash maps).
        let second = std::thread::spawn(move || {
            coopdyn_codegen::emit::generate(std::slice::from_ref(&b)).source
        })
        .join()
        .unwrap();
        assert!(
            first == second,
            "{}: two generations differ",
            path.display()
        );
    }
}

#[test]
fn emitted_code_parses_and_has_a_doc_comment_with_an_op_count_on_every_kernel() {
    for path in bundled_pairs() {
        let pair = coopdyn_codegen::load_pair(&path).unwrap();
        let source = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair)).source;
        let file = syn::parse_file(&source).expect("emitted code parses");
        let mut kernels = 0;
        fn walk(items: &[syn::Item], kernels: &mut usize) {
            for item in items {
                match item {
                    syn::Item::Mod(m) => {
                        if let Some((_, inner)) = &m.content {
                            walk(inner, kernels);
                        }
                    }
                    syn::Item::Fn(f) => {
                        let doc: String = f
                            .attrs
                            .iter()
                            .filter(|a| a.path().is_ident("doc"))
                            .map(|a| quote::ToTokens::to_token_stream(a).to_string())
                            .collect();
                        assert!(
                            doc.contains("Operation count"),
                            "fn {} lacks an op count in its doc",
                            f.sig.ident
                        );
                        *kernels += 1;
                    }
                    _ => {}
                }
            }
        }
        walk(&file.items, &mut kernels);
        assert!(
            kernels >= 16,
            "{}: only {kernels} kernels emitted",
            pair.name
        );
        assert!(
            !source.contains("unsafe"),
            "emitted code must not contain unsafe"
        );
        assert!(
            !source.contains(".sin()") && !source.contains(".sqrt()"),
            "transcendentals go through libm"
        );
    }
}

/// The `chainK` modules of a pair's module and the chain each `armK` calls.
fn chains_and_users(source: &str, pair: &str) -> (Vec<String>, Vec<(String, String)>) {
    let file = syn::parse_file(source).expect("emitted code parses");
    let module = file
        .items
        .iter()
        .find_map(|i| match i {
            syn::Item::Mod(m) if m.ident == pair => m.content.as_ref().map(|c| &c.1),
            _ => None,
        })
        .expect("the pair's module");
    let mut chains = Vec::new();
    let mut users = Vec::new();
    for item in module {
        let syn::Item::Mod(m) = item else { continue };
        let name = m.ident.to_string();
        if name.starts_with("chain") {
            chains.push(name);
        } else if name.starts_with("arm") {
            let text = quote::ToTokens::to_token_stream(m).to_string();
            let called: Vec<String> = chains
                .iter()
                .filter(|c| text.contains(&format!("super :: {c} ::")))
                .cloned()
                .collect();
            assert_eq!(called.len(), 1, "{pair}::{name} calls {called:?}");
            users.push((name, called[0].clone()));
        }
    }
    (chains, users)
}

#[test]
fn identical_chains_share_one_module() {
    let want: &[(&str, &[&str])] = &[
        ("dual_panda", &["chain1", "chain2"]), // left and right arms: different joints
        ("planar_pair", &["chain1", "chain1"]),
        ("ur5_pair", &["chain1", "chain1"]), // arm 2's yaw of π leaves g_base = g
        ("ur5_panda", &["chain1", "chain2"]),
    ];
    for path in bundled_pairs() {
        let pair = coopdyn_codegen::load_pair(&path).unwrap();
        let Some((_, chains)) = want.iter().find(|(n, _)| *n == pair.name) else {
            continue;
        };
        let source = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair)).source;
        let (modules, users) = chains_and_users(&source, &pair.name);
        let distinct = chains
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        assert_eq!(modules.len(), distinct, "{}: {modules:?}", pair.name);
        let used: Vec<&str> = users.iter().map(|(_, c)| c.as_str()).collect();
        assert_eq!(used, *chains, "{}", pair.name);
        // Each kernel body once: the mass matrix is emitted once per distinct chain.
        assert_eq!(
            source.matches("pub fn mass_matrix(").count(),
            distinct + pair.arms.len(),
            "{}: once per chain, plus each arm's forwarding function",
            pair.name
        );
        // The base-frame kernels of a shared chain are the same text whichever arm comes first.
        if distinct == 1 {
            let mut swapped = pair.clone();
            swapped.arms.reverse();
            let other = coopdyn_codegen::emit::generate(std::slice::from_ref(&swapped)).source;
            let chain = |s: &str| {
                let start = s.find("pub mod chain1 {").unwrap();
                let end = s[start..].find("pub mod arm1 {").unwrap();
                let text = &s[start..start + end];
                // Without the doc comments (they name the arms).
                text.lines()
                    .filter(|l| !l.trim_start().starts_with("///"))
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            assert!(chain(&source) == chain(&other), "{}", pair.name);
        }
    }
}

#[test]
fn a_mount_that_turns_gravity_makes_a_distinct_chain() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/straight_pair/pair.toml");
    let pair = coopdyn_codegen::load_pair(&path).unwrap();
    let source = |p: &coopdyn_codegen::model::Pair| {
        coopdyn_codegen::emit::generate(std::slice::from_ref(p)).source
    };
    // A yaw (arm 2 of the fixture: π about z) keeps g_base = g: one chain.
    let (modules, _) = chains_and_users(&source(&pair), &pair.name);
    assert_eq!(modules, ["chain1"]);
    // Arm 2 rolled by π/2 about x: g_base = (0, -9.81, 0), another chain.
    let mut rolled = pair.clone();
    rolled.arms[1].base_pose.rot = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
    let text = source(&rolled);
    let (modules, users) = chains_and_users(&text, &pair.name);
    assert_eq!(modules, ["chain1", "chain2"]);
    assert_eq!(users[1].1, "chain2");
    assert!(
        text.contains("gravity [0.0, -9.81, 0.0] m/s² in the base frame"),
        "g_base literal"
    );
    // Arm 1 without translation: its mount is the identity, no mount step at all.
    let mut at_origin = pair.clone();
    at_origin.arms[0].base_pose = coopdyn_codegen::model::Pose::IDENTITY;
    let text = source(&at_origin);
    let arm1 = &text[text.find("pub mod arm1 {").unwrap()..text.find("pub mod arm2 {").unwrap()];
    for step in ["fn mount_pose", "fn mount_jacobian", "fn mount_motion"] {
        assert!(!arm1.contains(step), "no {step} for the identity");
    }
    // `Arm::mount_tip_kinematics` (the lanes' mount step) does nothing then.
    let mount = &arm1[arm1.find("fn mount_tip_kinematics").unwrap()..];
    assert!(
        mount[..mount.find('}').unwrap()].contains("let _ = kin;"),
        "the identity mount_tip_kinematics is empty"
    );
    assert!(arm1.contains("mount is the identity"));
    let arm2 = &text[text.find("pub mod arm2 {").unwrap()..];
    for step in ["fn mount_pose", "fn mount_jacobian", "fn mount_motion"] {
        assert!(arm2.contains(step), "arm 2 (turned by π) has {step}");
    }
}
