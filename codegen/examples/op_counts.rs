//! Prints the generator's operation count of every kernel of a pair:
//! `cargo run -p coopdyn-codegen --example op_counts -- robots/ur5_pair/pair.toml`.
fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: op_counts PAIR.toml");
        std::process::exit(2);
    };
    match coopdyn_codegen::load_pair(std::path::Path::new(&path)) {
        Ok(pair) => {
            let generated = match coopdyn_codegen::emit::generate(std::slice::from_ref(&pair)) {
                Ok(g) => g,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            };
            for (p, arm, kernel, ops) in generated.ops {
                let owner = if arm == usize::MAX {
                    "pair".to_string()
                } else {
                    format!("arm{}", arm + 1)
                };
                println!("{p} {owner} {kernel:<24} {ops}");
            }
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
