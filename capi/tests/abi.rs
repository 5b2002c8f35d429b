//! The `extern "C"` functions of every compiled-in pair, called from Rust as a C caller calls them
//! (raw pointers, `#[repr(C)]` structs), against the Rust API on the same inputs: bit-identical
//! torques, statuses, integrators and per-arm kernel outputs on closure-consistent states; null,
//! misaligned and out-of-range arguments reported, never dereferenced, the safe torque still
//! written; outputs that overlap inputs; inputs the Rust tick flags (NaN anti-windup limit) give
//! a status, not a panic; hostile inputs (NaN, ±∞, ±1e308, subnormals in every field) never make
//! a function panic (no INTERNAL_ERROR).

use coopdyn_capi::types;
use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::{Config, Flat, SafeOutput, Status, TrackingState};
use coopdyn_tools::registry::timing::bench_gains;
use coopdyn_tools::registry::{closed_state_ring, tick_inputs};

const INVALID: u64 = Status::INVALID_ARGUMENT.union(Status::FATAL).bits();

/// Same bits, entry by entry.
#[track_caller]
fn same(what: &str, c: &[f64], rust: &[f64]) {
    assert_eq!(c.len(), rust.len(), "{what}: lengths");
    for (i, (a, b)) in c.iter().zip(rust).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "{what}[{i}]: C {a:e}, Rust {b:e}");
    }
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// One arm's kernels through the C ABI (`$c`: the arm's capi module) against `A`'s.
fn check_arm<A: Arm<N>, const N: usize>(
    what: &str,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
    c: &ArmFns,
) {
    let (mut p, mut rot) = ([0.0; 3], [0.0; 9]);
    let mut j = vec![0.0; 6 * N];
    let (mut a, mut d, mut bias, mut tau) = ([0.0; 6], vec![0.0; N * N], [0.0; N], [0.0; N]);
    // SAFETY (every block): each pointer is to a live local of the length the function expects.
    unsafe {
        assert_eq!(
            (c.tip_pose)(q.as_ptr(), p.as_mut_ptr(), rot.as_mut_ptr()),
            0
        );
        assert_eq!((c.jacobian)(q.as_ptr(), j.as_mut_ptr()), 0);
        assert_eq!(
            (c.jacobian_dot_qd)(q.as_ptr(), qd.as_ptr(), a.as_mut_ptr()),
            0
        );
        assert_eq!((c.mass_matrix)(q.as_ptr(), d.as_mut_ptr()), 0);
        assert_eq!((c.bias)(q.as_ptr(), qd.as_ptr(), bias.as_mut_ptr()), 0);
        assert_eq!(
            (c.inverse_dynamics)(q.as_ptr(), qd.as_ptr(), qdd.as_ptr(), tau.as_mut_ptr()),
            0
        );
    }
    let (rp, rr) = A::tip_pose(q);
    same(&format!("{what} p"), &p, &rp);
    same(&format!("{what} rot"), &rot, &flat(&rr));
    same(&format!("{what} J"), &j, &flat(&A::jacobian(q)));
    same(&format!("{what} Jdot qd"), &a, &A::jacobian_dot_qd(q, qd));
    same(&format!("{what} D"), &d, &flat(&A::mass_matrix(q)));
    same(&format!("{what} C"), &bias, &A::bias(q, qd));
    same(
        &format!("{what} tau"),
        &tau,
        &A::inverse_dynamics(q, qd, qdd),
    );
    let (mut kp, mut kr, mut kj, mut ka) = ([0.0; 3], [0.0; 9], vec![0.0; 6 * N], [0.0; 6]);
    // SAFETY: as above.
    let st = unsafe {
        (c.tip_kinematics)(
            q.as_ptr(),
            qd.as_ptr(),
            kp.as_mut_ptr(),
            kr.as_mut_ptr(),
            kj.as_mut_ptr(),
            ka.as_mut_ptr(),
        )
    };
    assert_eq!(st, 0);
    let k = A::tip_kinematics(q, qd);
    same(&format!("{what} tk p"), &kp, &k.p);
    same(&format!("{what} tk rot"), &kr, &flat(&k.rot));
    same(&format!("{what} tk J"), &kj, &flat(&k.jacobian));
    same(&format!("{what} tk Jdot qd"), &ka, &k.jacobian_dot_qd);
    // Unusable pointers: reported, nothing written.
    let mut d2 = vec![7.0; N * N];
    // SAFETY: null and a live local; the function must not dereference the null one.
    unsafe {
        assert_eq!((c.mass_matrix)(core::ptr::null(), d2.as_mut_ptr()), INVALID);
        assert_eq!((c.mass_matrix)(q.as_ptr(), core::ptr::null_mut()), INVALID);
        assert_eq!(
            (c.tip_pose)(q.as_ptr(), p.as_mut_ptr(), core::ptr::null_mut()),
            INVALID
        );
    }
    assert!(
        d2.iter().all(|&x| x == 7.0),
        "{what}: written on a null input"
    );
}

/// The per-arm functions of one arm, as function pointers (what a C caller links).
struct ArmFns {
    tip_pose: unsafe extern "C" fn(*const f64, *mut f64, *mut f64) -> u64,
    jacobian: unsafe extern "C" fn(*const f64, *mut f64) -> u64,
    jacobian_dot_qd: unsafe extern "C" fn(*const f64, *const f64, *mut f64) -> u64,
    tip_kinematics:
        unsafe extern "C" fn(*const f64, *const f64, *mut f64, *mut f64, *mut f64, *mut f64) -> u64,
    mass_matrix: unsafe extern "C" fn(*const f64, *mut f64) -> u64,
    bias: unsafe extern "C" fn(*const f64, *const f64, *mut f64) -> u64,
    inverse_dynamics: unsafe extern "C" fn(*const f64, *const f64, *const f64, *mut f64) -> u64,
}

macro_rules! pair_test {
    // A pair on a moving base has no C ABI (see `coopdyn_capi::c_abi_pair!`).
    (
        pair: $pair:ident,
        task_dim: $m:literal,
        arms: $na:literal,
        joints: $nj:literal,
        nu: $nu:literal,
        eps: $e:literal,
        base: moving,
        arm: [$($arm:ident $n:literal),*]
    ) => {};
    (
        pair: $pair:ident,
        task_dim: $m:literal,
        arms: $na:literal,
        joints: $nj:literal,
        nu: $nu:literal,
        eps: $e:literal,
        base: fixed,
        arm: [$($arm:ident $n:literal),*]
    ) => {
        #[test]
        fn $pair() {
            use coopdyn_capi::$pair as c;
            use coopdyn_generated::$pair as g;
            type P = g::Kernels;
            let states = closed_state_ring(&g::MODEL, 12, 0xC0FF_EE11).expect("states");
            let ring = tick_inputs::<P, $m, $na>(&states).expect("ring");
            let cfg = Config::DEFAULT;
            let ccfg = coopdyn_capi::coopdyn_config_default();
            assert_eq!(ccfg.to_rust(), Some(cfg));
            let gains = bench_gains::<$m>();
            let cgains = types::Gains::from_rust(&gains);
            let mut rt = TrackingState::default();
            let mut ct = c::TrackingState::ZERO;
            let (q0, qd0) = (ring[0].q, ring[0].qd);
            for (k, s) in ring.iter().enumerate() {
                let cref = types::Reference::from_rust(&s.reference);
                // The tracking tick, with and without a measured ε.
                for measured in [true, false] {
                    let (mut rtau, mut ctau) = ([0.0; $nj], [0.0; $nj]);
                    let rs = g::ClosedChain::track_tick(
                        &s.q, &s.qd, &s.reference, &s.eps_d,
                        measured.then_some(&s.eps_meas), &gains, 1e-3, &mut rt, &cfg, &mut rtau,
                    );
                    let meas = if measured { s.eps_meas.as_ptr() } else { core::ptr::null() };
                    // SAFETY: live locals of the pair's lengths.
                    let cs = unsafe {
                        c::track_tick(
                            s.q.as_ptr(), s.qd.as_ptr(), &cref, s.eps_d.as_ptr(), meas, &cgains,
                            1e-3, &mut ct, &ccfg, ctau.as_mut_ptr(),
                        )
                    };
                    assert!(!rs.is_fatal(), "state {k}: {rs}");
                    assert_eq!(cs, rs.bits(), "state {k}: status");
                    same(&format!("state {k} track_tick tau"), &ctau, &rtau);
                    same(&format!("state {k} integrator"), &ct.eps_integral, rt.eps_integral.as_flat());
                }
                // The plain tick; the output overlapping q (all inputs are read first).
                let (mut rtau, mut ctau) = ([0.0; $nj], [0.0; $nj]);
                let rs = g::ClosedChain::tick(&s.q, &s.qd, &s.tau_p, &s.tau_f, &cfg, &mut rtau);
                // SAFETY: live locals of the pair's lengths.
                let cs = unsafe {
                    c::tick(
                        s.q.as_ptr(), s.qd.as_ptr(), s.tau_p.as_ptr(), s.tau_f.as_ptr(), &ccfg,
                        ctau.as_mut_ptr(),
                    )
                };
                assert_eq!(cs, rs.bits(), "state {k}: tick status");
                same(&format!("state {k} tick tau"), &ctau, &rtau);
                let mut q_then_tau = s.q;
                // SAFETY: `q_then_tau` is read as q and then written as tau (documented).
                let cs = unsafe {
                    c::tick(
                        q_then_tau.as_ptr(), s.qd.as_ptr(), s.tau_p.as_ptr(), s.tau_f.as_ptr(),
                        &ccfg, q_then_tau.as_mut_ptr(),
                    )
                };
                assert_eq!(cs, rs.bits());
                same(&format!("state {k} tick tau (in place)"), &q_then_tau, &rtau);
                // The object and the plant.
                let ts = g::ClosedChain::tick_state(&s.q, &s.qd, &cfg);
                let (mut p, mut rot, mut tw) = ([0.0; 3], [0.0; 9], [0.0; $m]);
                // SAFETY: live locals of the documented lengths.
                let cs = unsafe {
                    c::object(s.q.as_ptr(), s.qd.as_ptr(), &ccfg, p.as_mut_ptr(), rot.as_mut_ptr(), tw.as_mut_ptr())
                };
                assert_eq!(cs, ts.status.bits());
                same("object p", &p, &ts.object.p_o);
                same("object rot", &rot, &flat(&ts.object.rot_o));
                same("object twist", &tw, ts.object.nu_obj.as_slice());
                let m = g::ClosedChain::matrices(&s.state);
                let (rqdd, reps, rst) = g::ClosedChain::forward_dynamics(&m, &rtau);
                let (mut qdd, mut eps) = ([0.0; $nj], [0.0; $e]);
                // SAFETY: live locals of the documented lengths.
                let cs = unsafe {
                    c::forward_dynamics(s.q.as_ptr(), s.qd.as_ptr(), rtau.as_ptr(), &ccfg, qdd.as_mut_ptr(), eps.as_mut_ptr())
                };
                assert_eq!(cs, rst.bits());
                same("forward dynamics qdd", &qdd, rqdd.as_flat());
                same("forward dynamics eps", &eps, reps.as_flat());
                // Every arm's kernels.
                let mut off = 0;
                $(
                    {
                        let q: [f64; $n] = core::array::from_fn(|i| s.q[off + i]);
                        let qd: [f64; $n] = core::array::from_fn(|i| s.qd[off + i]);
                        let qdd: [f64; $n] = core::array::from_fn(|i| s.qdd[off + i]);
                        let fns = ArmFns {
                            tip_pose: c::$arm::tip_pose,
                            jacobian: c::$arm::jacobian,
                            jacobian_dot_qd: c::$arm::jacobian_dot_qd,
                            tip_kinematics: c::$arm::tip_kinematics,
                            mass_matrix: c::$arm::mass_matrix,
                            bias: c::$arm::bias,
                            inverse_dynamics: c::$arm::inverse_dynamics,
                        };
                        check_arm::<g::$arm::Kernels, $n>(
                            &format!("state {k} {}", stringify!($arm)), &q, &qd, &qdd, &fns,
                        );
                        off += $n;
                    }
                )*
                assert_eq!(off, $nj);
            }

            // Unusable arguments: INVALID_ARGUMENT | FATAL, the safe torque written where tau is
            // usable, the integrator untouched.
            let before = ct;
            let null = core::ptr::null::<f64>();
            let fill = [3.0; $nj];
            let mut tau = fill;
            let eps_d = ring[0].eps_d;
            // SAFETY (every block below): live locals of the pair's lengths, or null / misaligned
            // pointers the functions must detect and not dereference.
            let st = unsafe {
                c::track_tick(null, qd0.as_ptr(), &cref0(&ring[0].reference), eps_d.as_ptr(), null,
                    &cgains, 1e-3, &mut ct, &ccfg, tau.as_mut_ptr())
            };
            assert_eq!(st, INVALID);
            assert_eq!(tau, [0.0; $nj], "safe (zero) torque after a null q");
            assert_eq!(ct, before);
            let hold = types::Config::from_rust(&Config { safe_output: SafeOutput::HoldLast, ..cfg });
            let mut tau = fill;
            let st = unsafe {
                c::track_tick(q0.as_ptr(), qd0.as_ptr(), &cref0(&ring[0].reference), eps_d.as_ptr(),
                    null, core::ptr::null(), 1e-3, &mut ct, &hold, tau.as_mut_ptr())
            };
            assert_eq!(st, INVALID);
            assert_eq!(tau, fill, "HOLD_LAST keeps the torque");
            let mut bad = ccfg;
            bad.safe_output = 2;
            let st = unsafe {
                c::tick(q0.as_ptr(), qd0.as_ptr(), ring[0].tau_p.as_ptr(), eps_d.as_ptr(), &bad, tau.as_mut_ptr())
            };
            assert_eq!(st, INVALID);
            assert_eq!(tau, [0.0; $nj], "an unusable config gives the default (zero) safe torque");
            let st = unsafe {
                c::tick(q0.as_ptr(), qd0.as_ptr(), ring[0].tau_p.as_ptr(), eps_d.as_ptr(), &ccfg, core::ptr::null_mut())
            };
            assert_eq!(st, INVALID);
            // A misaligned q (one byte into an f64 buffer).
            let buf = [0.0f64; $nj + 1];
            let misaligned = buf.as_ptr().cast::<u8>().wrapping_add(1).cast::<f64>();
            let st = unsafe {
                c::tick(misaligned, qd0.as_ptr(), ring[0].tau_p.as_ptr(), eps_d.as_ptr(), &ccfg, tau.as_mut_ptr())
            };
            assert_eq!(st, INVALID);
            assert_eq!(unsafe { c::tracking_state_init(core::ptr::null_mut()) }, INVALID);
            let mut fresh = before;
            assert_eq!(unsafe { c::tracking_state_init(&mut fresh) }, 0);
            assert_eq!(fresh, c::TrackingState::ZERO);
            // A NaN anti-windup limit is a non-finite input (it used to panic in `clamp`).
            let mut nan_gains = cgains;
            nan_gains.eps_integral_limit = f64::NAN;
            let st = unsafe {
                c::track_tick(q0.as_ptr(), qd0.as_ptr(), &cref0(&ring[0].reference), eps_d.as_ptr(),
                    ring[0].eps_meas.as_ptr(), &nan_gains, 1e-3, &mut ct, &ccfg, tau.as_mut_ptr())
            };
            assert_eq!(st, (Status::NON_FINITE_INPUT | Status::FATAL).bits());
            // home and the input hash.
            let mut home = [0.0; $nj];
            let st = unsafe { c::home(home.as_mut_ptr()) };
            match g::MODEL.home {
                Some(h) => {
                    assert_eq!(st, 0);
                    same("home", &home, h);
                }
                None => assert_eq!(st, INVALID),
            }
            assert_eq!(c::input_hash(), g::INPUT_HASH);
            assert_eq!(c::ABI.joints, <<P as coopdyn_runtime::closed_chain::Pair<$m, $na>>::Joints as Flat>::LEN);

            // Hostile inputs: every function, on states, references, gains, integrators and
            // configs whose entries are drawn from NaN, ±∞, ±1e308, subnormals, zeros and the
            // ring's own values, never panics (a caught panic would be INTERNAL_ERROR).
            let mut h = Hostile { state: 0x5EED_0000 ^ $nj as u64, one_in: 1 };
            for trial in 0..400 {
                // From most entries hostile to one in a few hundred (past the finiteness checks).
                h.one_in = [1, 4, 40, 400][trial % 4];
                let s = &ring[trial % ring.len()];
                let q: [f64; $nj] = core::array::from_fn(|i| h.pick(s.q[i]));
                let qd: [f64; $nj] = core::array::from_fn(|i| h.pick(s.qd[i]));
                let ed: [f64; $e] = core::array::from_fn(|i| h.pick(s.eps_d[i]));
                let em: [f64; $e] = core::array::from_fn(|i| h.pick(s.eps_meas[i]));
                let tp: [f64; $nu] = core::array::from_fn(|i| h.pick(s.tau_p[i]));
                let r0 = types::Reference::from_rust(&s.reference);
                let r = types::Reference::<$m> {
                    p: r0.p.map(|v| h.pick(v)),
                    rot: r0.rot.map(|row| row.map(|v| h.pick(v))),
                    twist: r0.twist.map(|v| h.pick(v)),
                    accel: r0.accel.map(|v| h.pick(v)),
                };
                let g = types::Gains::<$m> {
                    kp: cgains.kp.map(|v| h.pick(v)),
                    kd: cgains.kd.map(|v| h.pick(v)),
                    k_null: h.pick(cgains.k_null),
                    ki_eps: cgains.ki_eps.map(|v| h.pick(v)),
                    eps_integral_limit: h.pick(1.0),
                };
                let cf = types::Config {
                    cond_threshold: h.pick(ccfg.cond_threshold),
                    damping: h.pick(0.0),
                    closure_pos_tol: h.pick(ccfg.closure_pos_tol),
                    closure_rot_tol: h.pick(ccfg.closure_rot_tol),
                    closure_vel_tol: h.pick(ccfg.closure_vel_tol),
                    closure_fatal: (h.next() % 2) as u8,
                    safe_output: (h.next() % 2) as u8,
                    saturate_effort: (h.next() % 2) as u8,
                };
                let mut ts = c::TrackingState { eps_integral: core::array::from_fn(|_| h.pick(0.0)) };
                let dt = h.pick(1e-3);
                let mut tau = [0.0; $nj];
                let (mut p, mut rot, mut tw) = ([0.0; 3], [0.0; 9], [0.0; $m]);
                let (mut qdd, mut eps) = ([0.0; $nj], [0.0; $e]);
                // SAFETY (every block): live locals of the pair's lengths.
                let statuses = unsafe {
                    [
                        c::track_tick(q.as_ptr(), qd.as_ptr(), &r, ed.as_ptr(), em.as_ptr(), &g, dt,
                            &mut ts, &cf, tau.as_mut_ptr()),
                        c::track_tick(q.as_ptr(), qd.as_ptr(), &r, ed.as_ptr(), null, &g, dt,
                            &mut ts, &cf, tau.as_mut_ptr()),
                        c::tick(q.as_ptr(), qd.as_ptr(), tp.as_ptr(), ed.as_ptr(), &cf, tau.as_mut_ptr()),
                        c::object(q.as_ptr(), qd.as_ptr(), &cf, p.as_mut_ptr(), rot.as_mut_ptr(), tw.as_mut_ptr()),
                        c::forward_dynamics(q.as_ptr(), qd.as_ptr(), tau.as_ptr(), &cf, qdd.as_mut_ptr(), eps.as_mut_ptr()),
                    ]
                };
                for (f, st) in statuses.into_iter().enumerate() {
                    assert_eq!(st & Status::INTERNAL_ERROR.bits(), 0, "trial {trial}, function {f}: {st:x}");
                }
                let mut off = 0;
                $(
                    {
                        let aq: [f64; $n] = core::array::from_fn(|i| q[off + i]);
                        let aqd: [f64; $n] = core::array::from_fn(|i| qd[off + i]);
                        let (mut p, mut rot, mut j, mut a) = ([0.0; 3], [0.0; 9], [0.0; 6 * $n], [0.0; 6]);
                        let (mut d, mut b, mut t) = ([0.0; $n * $n], [0.0; $n], [0.0; $n]);
                        // SAFETY (every call): live locals of the arm's lengths.
                        let statuses = unsafe {
                            [
                                c::$arm::tip_pose(aq.as_ptr(), p.as_mut_ptr(), rot.as_mut_ptr()),
                                c::$arm::jacobian(aq.as_ptr(), j.as_mut_ptr()),
                                c::$arm::jacobian_dot_qd(aq.as_ptr(), aqd.as_ptr(), a.as_mut_ptr()),
                                c::$arm::tip_kinematics(aq.as_ptr(), aqd.as_ptr(), p.as_mut_ptr(),
                                    rot.as_mut_ptr(), j.as_mut_ptr(), a.as_mut_ptr()),
                                c::$arm::mass_matrix(aq.as_ptr(), d.as_mut_ptr()),
                                c::$arm::bias(aq.as_ptr(), aqd.as_ptr(), b.as_mut_ptr()),
                                c::$arm::inverse_dynamics(aq.as_ptr(), aqd.as_ptr(), aqd.as_ptr(), t.as_mut_ptr()),
                            ]
                        };
                        assert!(statuses.iter().all(|&st| st == 0), "trial {trial} {}: {statuses:x?}", stringify!($arm));
                        off += $n;
                    }
                )*
                assert_eq!(off, $nj);
            }
        }
    };
}

/// Hostile `f64`s for the no-panic test (xorshift64*, deterministic).
struct Hostile {
    state: u64,
    /// About one entry in `one_in` is hostile.
    one_in: u64,
}

impl Hostile {
    fn next(&mut self) -> u64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        self.state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// `usual`, or (about one time in `one_in`) one of NaN, ±∞, ±1e308, a subnormal, ±0, or
    /// `usual` scaled by 1e6.
    fn pick(&mut self, usual: f64) -> f64 {
        if self.next() % self.one_in != 0 {
            return usual;
        }
        match self.next() % 9 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e308,
            4 => -1e308,
            5 => 5e-324,
            6 => 0.0,
            7 => -0.0,
            8 => usual * 1e6,
            _ => usual,
        }
    }
}

fn cref0<const M: usize>(
    r: &coopdyn_runtime::closed_chain::ObjectReference<M>,
) -> types::Reference<M> {
    types::Reference::from_rust(r)
}

coopdyn_generated::for_each_pair!(pair_test);

#[test]
fn status_text_into_a_buffer() {
    let s = Status::arm_ill_conditioned(0) | Status::FATAL;
    let text = s.to_string();
    let mut buf = [0x55 as core::ffi::c_char; 64];
    // SAFETY (every block): `buf` holds 64 writable bytes; null with length 0 is allowed.
    let n = unsafe { coopdyn_capi::coopdyn_status_string(s.bits(), buf.as_mut_ptr(), buf.len()) };
    assert_eq!(n, text.len());
    let got: Vec<u8> = buf[..n].iter().map(|&b| b as u8).collect();
    assert_eq!(got, text.as_bytes());
    assert_eq!(buf[n], 0);
    let n = unsafe { coopdyn_capi::coopdyn_status_string(s.bits(), buf.as_mut_ptr(), 5) };
    assert_eq!(n, text.len());
    assert_eq!(buf[4], 0, "cut to len - 1 bytes and terminated");
    let n = unsafe { coopdyn_capi::coopdyn_status_string(0, core::ptr::null_mut(), 0) };
    assert_eq!(n, 2, "\"ok\"");
    let n = unsafe { coopdyn_capi::coopdyn_status_string(s.bits(), buf.as_mut_ptr(), 0) };
    assert_eq!(n, text.len());
    // Every flag set fits the header's 1200 bytes.
    let n = unsafe { coopdyn_capi::coopdyn_status_string(u64::MAX, core::ptr::null_mut(), 0) };
    assert!(n < 1200, "{n}");
}

#[test]
fn every_compiled_in_fixed_base_pair_is_listed() {
    let names: Vec<&str> = coopdyn_capi::pairs().iter().map(|p| p.name).collect();
    let models: Vec<&str> = coopdyn_generated::PAIRS
        .iter()
        .filter(|p| p.model().base.is_none())
        .map(|p| p.model().name)
        .collect();
    assert_eq!(names, models);
}
