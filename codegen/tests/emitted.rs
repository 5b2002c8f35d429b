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
        let generated = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair)).unwrap();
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
        let first = coopdyn_codegen::emit::generate(std::slice::from_ref(&a))
            .unwrap()
            .source;
        // A second generation in another thread (fresh graph, fresh hash maps).
        let second = std::thread::spawn(move || {
            coopdyn_codegen::emit::generate(std::slice::from_ref(&b))
                .unwrap()
                .source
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
        let source = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair))
            .unwrap()
            .source;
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
