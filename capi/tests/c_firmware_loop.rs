//! The C program `tests/c/firmware_loop.c`, compiled with the system's C compiler (`cc`, or `$CC`)
//! against the checked-in headers and the static library `libcoopdyn_capi.a` cargo built, runs
//! the firmware loop of `examples/firmware_loop.rs` through the C ABI; this test runs the same loop
//! through the Rust API and compares the two outputs exactly: every tick's status and torques and,
//! every 100th step, both arms' kernels, the plain tick and the plant, as the bits of each `f64`.
//! Any difference fails. A C++ compiler (`c++`, or `$CXX`) also checks that the headers compile as
//! C++ (`tests/c/headers.cpp`).
//!
//! The static library is `COOPDYN_CAPI_LIB` if set, else the one cargo built in this build (the
//! same compilation as the rlib this test links), found by its build identifier.

use coopdyn_capi::types;
use coopdyn_generated::ur5_pair::{ClosedChain, MODEL, arm1, arm2};
use coopdyn_runtime::closed_chain::{Config, Gains, ObjectReference, Status, TrackingState};
use nalgebra::SVector;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const CRATE: &str = env!("CARGO_MANIFEST_DIR");

fn bits(out: &mut String, v: &[f64]) {
    for x in v {
        let _ = write!(out, " {:016x}", x.to_bits());
    }
}

fn line(out: &mut String, what: &str, step: usize, st: Status, v: &[f64]) {
    let _ = write!(out, "{what} {step} {:x}", st.bits());
    bits(out, v);
    out.push('\n');
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Every kernel of one arm, as the C program's `ARM_KERNELS`.
macro_rules! arm_kernels {
    ($out:expr, $arm:ident, $n:literal, $step:expr, $q:expr, $qd:expr, $qdd:expr) => {{
        let q: [f64; $n] = core::array::from_fn(|i| $q[i]);
        let qd: [f64; $n] = core::array::from_fn(|i| $qd[i]);
        let qdd: [f64; $n] = core::array::from_fn(|i| $qdd[i]);
        let name = stringify!($arm);
        let ok = Status::OK;
        let (p, rot) = $arm::tip_pose(&q);
        line($out, &format!("{name} p"), $step, ok, &p);
        line($out, &format!("{name} rot"), $step, ok, &flat(&rot));
        line(
            $out,
            &format!("{name} jacobian"),
            $step,
            ok,
            &flat(&$arm::jacobian(&q)),
        );
        line(
            $out,
            &format!("{name} jacobian_dot_qd"),
            $step,
            ok,
            &$arm::jacobian_dot_qd(&q, &qd),
        );
        let (kp, krot, kj, ka) = $arm::tip_kinematics(&q, &qd);
        line($out, &format!("{name} tk p"), $step, ok, &kp);
        line($out, &format!("{name} tk rot"), $step, ok, &flat(&krot));
        line($out, &format!("{name} tk jacobian"), $step, ok, &flat(&kj));
        line($out, &format!("{name} tk jacobian_dot_qd"), $step, ok, &ka);
        line(
            $out,
            &format!("{name} mass_matrix"),
            $step,
            ok,
            &flat(&$arm::mass_matrix(&q)),
        );
        line(
            $out,
            &format!("{name} bias"),
            $step,
            ok,
            &$arm::bias(&q, &qd),
        );
        let t = $arm::inverse_dynamics(&q, &qd, &qdd);
        line($out, &format!("{name} inverse_dynamics"), $step, ok, &t);
    }};
}

/// The expected output of `firmware_loop.c`: the loop of `examples/firmware_loop.rs` (same
/// config, gains, reference profile, plant and Euler steps) through the Rust API.
fn rust_run() -> String {
    const DT: f64 = 1e-3;
    let mut out = String::new();
    let _ = writeln!(out, "version {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        out,
        "sizes {} {} {} {}",
        size_of::<types::Config>(),
        size_of::<coopdyn_capi::ur5_pair::Reference>(),
        size_of::<coopdyn_capi::ur5_pair::Gains>(),
        size_of::<coopdyn_capi::ur5_pair::TrackingState>()
    );
    let cfg = Config::DEFAULT;
    let gains = Gains::<6> {
        kp: SVector::repeat(100.0),
        kd: SVector::repeat(20.0),
        k_null: 0.0,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let mut tracking = TrackingState::default();
    let home = MODEL.home.expect("ur5_pair has a home");
    let mut q: [f64; 12] = core::array::from_fn(|i| home[i]);
    let mut qd = [0.0; 12];
    let mut tau = [0.0; 12];
    let s0 = ClosedChain::state(&q, &qd, &cfg);
    line(
        &mut out,
        "object",
        0,
        s0.status(),
        &[s0.p_o[0], s0.p_o[1], s0.p_o[2]],
    );
    let mut reference = ObjectReference::<6> {
        p: [s0.p_o[0], s0.p_o[1], s0.p_o[2]],
        rot: core::array::from_fn(|r| core::array::from_fn(|c| s0.rot_o[(r, c)])),
        twist: SVector::zeros(),
        accel: SVector::zeros(),
    };
    let eps_desired = SVector::<f64, 6>::from_column_slice(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for step in 0..2000 {
        let t = step as f64 * DT;
        let s = (t.min(1.0) * std::f64::consts::PI).cos();
        reference.p[2] = s0.p_o[2] + 0.025 * (1.0 - s);
        reference.twist[2] = if t < 1.0 {
            0.025 * std::f64::consts::PI * (t * std::f64::consts::PI).sin()
        } else {
            0.0
        };
        reference.accel[2] = if t < 1.0 {
            0.025 * std::f64::consts::PI.powi(2) * (t * std::f64::consts::PI).cos()
        } else {
            0.0
        };
        let status = ClosedChain::track_tick(
            &q,
            &qd,
            &reference,
            &eps_desired,
            None,
            &gains,
            DT,
            &mut tracking,
            &cfg,
            &mut tau,
        );
        line(&mut out, "tick", step, status, &tau);
        if status.is_fatal() {
            let _ = writeln!(out, "fatal {step} {status}");
            return out;
        }
        let s = ClosedChain::state(&q, &qd, &cfg);
        let m = ClosedChain::matrices(&s);
        let (qdd, eps, fd_status) = ClosedChain::forward_dynamics(&m, &tau);
        if fd_status.is_fatal() {
            let _ = writeln!(out, "plant {step} {:x}", fd_status.bits());
            return out;
        }
        if step % 100 == 0 {
            line(&mut out, "qdd", step, fd_status, qdd.as_slice());
            line(&mut out, "eps", step, fd_status, eps.as_slice());
            arm_kernels!(
                &mut out,
                arm1,
                6,
                step,
                &q[..6],
                &qd[..6],
                &qdd.as_slice()[..6]
            );
            arm_kernels!(
                &mut out,
                arm2,
                6,
                step,
                &q[6..],
                &qd[6..],
                &qdd.as_slice()[6..]
            );
            let tau_p = SVector::<f64, 6>::from_fn(|i, _| 0.01 * (i + 1) as f64);
            let mut t2 = [0.0; 12];
            let st = ClosedChain::tick(&q, &qd, &tau_p, &eps_desired, &cfg, &mut t2);
            line(&mut out, "plain_tick", step, st, &t2);
        }
        for i in 0..12 {
            qd[i] += DT * qdd[i];
            q[i] += DT * qd[i];
        }
    }
    let s = ClosedChain::state(&q, &qd, &cfg);
    line(
        &mut out,
        "object",
        2000,
        s.status(),
        &[s.p_o[0], s.p_o[1], s.p_o[2]],
    );
    // The unusable arguments of the C program's last part.
    let invalid = Status::INVALID_ARGUMENT | Status::FATAL;
    line(&mut out, "null_q", 0, invalid, &[0.0; 12]);
    let _ = writeln!(out, "null_out {:x}", invalid.bits());
    line(&mut out, "bad_cfg", 0, invalid, &[0.0; 12]);
    let text = invalid.to_string();
    let _ = writeln!(out, "status_string {} {text}", text.len());
    let _ = writeln!(out, "status_string_cut {} {}", text.len(), &text[..7]);
    let _ = writeln!(out, "status_string_len {}", Status::OK.to_string().len());
    out
}

/// The static library of this build: `COOPDYN_CAPI_LIB` if set, else the `libcoopdyn_capi*.a`
/// next to this test (cargo's `deps/`, or the profile folder a `cargo build` of this crate copies
/// it to) that holds this build's [`coopdyn_capi::BUILD_ID`]: cargo keeps one per feature set.
fn static_lib() -> PathBuf {
    if let Some(p) = std::env::var_os("COOPDYN_CAPI_LIB") {
        return PathBuf::from(p);
    }
    // This test is <target>/<profile>/deps/<name>-<hash>.
    let exe = std::env::current_exe().expect("the test's own path");
    let deps = exe
        .parent()
        .expect("the test binary lives in <profile>/deps");
    let mut candidates: Vec<PathBuf> = [deps, deps.parent().unwrap_or(deps)]
        .iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libcoopdyn_capi") && n.ends_with(".a"))
        })
        .collect();
    candidates.sort();
    let id = coopdyn_capi::BUILD_ID.as_bytes();
    let ours = candidates
        .iter()
        .find(|p| std::fs::read(p).is_ok_and(|bytes| bytes.windows(id.len()).any(|w| w == id)));
    match ours {
        Some(p) => p.clone(),
        None => panic!(
            "no static library of this build (id {}) among {candidates:?}: build this crate \
             (cargo build --release -p coopdyn-capi) or set COOPDYN_CAPI_LIB",
            coopdyn_capi::BUILD_ID
        ),
    }
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

#[test]
fn c_firmware_loop_matches_the_rust_tick_bit_for_bit() {
    let lib = static_lib();
    println!("static library: {}", lib.display());
    let dir = std::env::temp_dir().join(format!("coopdyn-capi-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let exe = dir.join("firmware_loop");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    // -ffp-contract=off: no fused multiply-adds in the C program's own arithmetic (the reference
    // profile and the Euler steps), which Rust never fuses either.
    run(
        Command::new(&cc)
            .args([
                "-std=c11",
                "-O2",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
            ])
            .arg("-ffp-contract=off")
            .arg("-I")
            .arg(Path::new(CRATE).join("include"))
            .arg(Path::new(CRATE).join("tests/c/firmware_loop.c"))
            .arg(&lib)
            .args(["-lm", "-lpthread", "-ldl", "-o"])
            .arg(&exe),
        "compiling tests/c/firmware_loop.c",
    );
    let c = run(&mut Command::new(&exe), "the C firmware loop");
    let rust = rust_run();
    let _ = std::fs::remove_dir_all(&dir);
    let (c_lines, r_lines): (Vec<&str>, Vec<&str>) = (c.lines().collect(), rust.lines().collect());
    for (i, (a, b)) in c_lines.iter().zip(&r_lines).enumerate() {
        assert_eq!(a, b, "line {} differs (C, then Rust)", i + 1);
    }
    assert_eq!(
        c_lines.len(),
        r_lines.len(),
        "the C program printed {} lines, the Rust loop {}",
        c_lines.len(),
        r_lines.len()
    );
    let ticks = c_lines.iter().filter(|l| l.starts_with("tick ")).count();
    assert_eq!(ticks, 2000, "the loop stopped early:\n{c}");
    let doubles: usize = c_lines
        .iter()
        .map(|l| l.split(' ').filter(|w| w.len() == 16).count())
        .sum();
    println!(
        "C firmware loop: {ticks} ticks, {} lines, {doubles} doubles, all bit-identical to the \
         Rust tick",
        c_lines.len()
    );
}

#[test]
fn headers_compile_as_cpp() {
    let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
    run(
        Command::new(&cxx)
            .args([
                "-std=c++17",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-fsyntax-only",
                "-I",
            ])
            .arg(Path::new(CRATE).join("include"))
            .arg(Path::new(CRATE).join("tests/c/headers.cpp")),
        "compiling tests/c/headers.cpp",
    );
}
