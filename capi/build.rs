//! Stamps the build with an identifier of its own (`COOPDYN_CAPI_BUILD_ID`, compiled into the rlib
//! and the static library of one compilation alike): cargo keeps the static library of every
//! feature set it built in `deps/` under a hash, and `tests/c_firmware_loop.rs` finds the one of
//! its own build by this identifier.
fn main() {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    println!(
        "cargo::rustc-env=COOPDYN_CAPI_BUILD_ID={nanos:x}-{:x}",
        std::process::id()
    );
    println!("cargo::rerun-if-changed=build.rs");
}
