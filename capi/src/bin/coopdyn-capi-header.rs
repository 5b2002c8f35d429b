//! Writes the C headers of every pair this crate was compiled with into a folder:
//! `coopdyn.h` (status, config, version) and one `coopdyn_<pair>.h` per pair.
//!
//!     cargo run -p coopdyn-capi --bin coopdyn-capi-header -- DIR
//!
//! For a pair added through `COOPDYN_PAIR`, run it with the same variable set; the bundled
//! pairs' headers are checked in (`capi/include`, kept current by `tests/header.rs`).

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(dir), None) = (args.next(), args.next()) else {
        eprintln!("usage: coopdyn-capi-header DIR");
        std::process::exit(2);
    };
    let dir = std::path::Path::new(&dir);
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        std::process::exit(1);
    }
    for (file, text) in coopdyn_capi::header::files() {
        let path = dir.join(&file);
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("error: cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
        println!("{}", path.display());
    }
}
