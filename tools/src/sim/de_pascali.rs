//! De Pascali et al.'s experiment (P §IV; SPEC.md §5): end effectors under impedance control (P
//! eq. 27) holding an object, the desired object wrench distributed to them, and the static
//! allocator (eq. 30) making the internal wrenches follow a traction/compression load cycle —
//! on P's own set-up (each manipulator a controlled rigid body, eq. 6, with the object: the
//! interaction dynamics of eq. 10–12, [`run_bar`]) and on a pair's URDF arms in the closed-chain
//! plant ([`run_arms`], `ClosedChain::impedance_tick`).
//!
//! Both runs record the same [`DpRecord`]: the object's motion against the desired one and the
//! internal wrenches measured on the plant's interaction wrenches (`Āᵀ(ĀM⁻¹Āᵀ)⁻¹ĀM⁻¹h`, the part
//! of the actual `h` in `Ker G`) against `h^{int,d}`. P's conventions throughout (`h` by the object
//! on the end effector, `r^P = p_i − p_o`).
//!
//! The paper gives its trajectory and load cycle as figures only; the numbers here are ours
//! ([`DpScenario::bar`]): the bar lies along world x, is lifted 0.3 m and turned π/2 about the world
//! z axis (minimum-jerk, 0.5–4.5 s), while the end effectors pull the bar apart with 20 N
//! (1–2.5 s ramp up, down by 4–5.5 s) and then push it together with 20 N (5.5–7 s, released by
//! 8.5–10 s); disturbance `10·[1, 1, 0, 0, 0, 0]` N on the object, 1 ms steps, the controller
//! evaluated at every RK4 stage (the continuous-time law, where eq. 30 holds exactly).

use super::trajectory::{LoadCycle, MAX_MOVES, Move, Path};
use super::{ControlHold, PlantParams, SimConfig, Simulator};
use coopdyn_runtime::closed_chain::linalg::{log_so3, mat3};
use coopdyn_runtime::closed_chain::{
    ArmSet, ClosedChain, Config, Flat, Gains, ImpedanceGains, Pair, TickState, TrackingState,
};
use coopdyn_runtime::formation::{
    EeInertias, EeMotion, EeWrenches, Formation, Impedance, impedance_wrench,
};
use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};

/// The scenario: trajectory, load cycle, impedance, disturbance, timing.
#[derive(Clone, Debug)]
pub struct DpScenario {
    /// Object trajectory moves, relative to the start pose.
    pub moves: Vec<Move>,
    /// Traction (> 0) / compression (< 0) level of the internal wrenches (N).
    pub load: LoadCycle,
    /// Impedance of every end effector.
    pub impedance: Impedance,
    /// Disturbance wrench on the object (world, at the CM).
    pub disturbance: [f64; 6],
    /// Factor on the object's mass and inertia in the plant (the controllers keep the nominal
    /// object; URDF-arm runs).
    pub object_factor: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Step (s).
    pub dt: f64,
}

impl DpScenario {
    /// The bar experiment's trajectory and load cycle (module docs), P's impedance parameters.
    pub fn bar() -> Self {
        let mut steps = [(0.0, 0.0, 0.0); MAX_MOVES];
        steps[0] = (1.0, 1.5, 20.0);
        steps[1] = (4.0, 1.5, -20.0);
        steps[2] = (5.5, 1.5, -20.0);
        steps[3] = (8.5, 1.5, 20.0);
        DpScenario {
            moves: vec![
                Move {
                    t0: 0.5,
                    duration: 4.0,
                    dp: [0.0, 0.0, 0.3],
                    ..Move::NONE
                },
                Move {
                    t0: 0.5,
                    duration: 4.0,
                    axis: [0.0, 0.0, 1.0],
                    angle: core::f64::consts::FRAC_PI_2,
                    ..Move::NONE
                },
            ],
            load: LoadCycle {
                steps,
                count: 4,
                ..LoadCycle::ZERO
            },
            impedance: Impedance {
                d: 180.0,
                delta: 10.0,
                k: 300.0,
                kappa: 50.0,
            },
            disturbance: [10.0, 10.0, 0.0, 0.0, 0.0, 0.0],
            object_factor: 1.0,
            duration: 10.0,
            dt: 1e-3,
        }
    }

    /// The same timing, load cycle and impedance on a pair's arms, with a trajectory the arms can
    /// reach: lift 0.1 m, turn 0.3 rad about the world z axis, no disturbance.
    pub fn arms() -> Self {
        let mut sc = Self::bar();
        sc.moves[0].dp = [0.0, 0.0, 0.1];
        sc.moves[1].angle = 0.3;
        sc.disturbance = [0.0; 6];
        sc
    }

    /// The plant of the URDF-arm runs: the object scaled by `object_factor`, the disturbance.
    fn plant<const M: usize>(&self) -> PlantParams<M> {
        PlantParams {
            mass_factor: self.object_factor,
            inertia_factor: self.object_factor,
            disturbance: coopdyn_runtime::closed_chain::linalg::restrict_vec::<M>(&Vector6::from(
                self.disturbance,
            )),
            ..PlantParams::nominal()
        }
    }

    /// The same scenario without the load cycle.
    pub fn without_load(&self) -> Self {
        let mut sc = self.clone();
        sc.load = LoadCycle::ZERO;
        sc
    }

    /// The object path from the start pose.
    pub fn path(&self, p0: &Vector3<f64>, r0: &Matrix3<f64>) -> Path {
        let mut moves = [Move::NONE; MAX_MOVES];
        for (m, s) in moves.iter_mut().zip(&self.moves) {
            *m = *s;
        }
        Path::Moves {
            p0: [p0[0], p0[1], p0[2]],
            r0: core::array::from_fn(|i| core::array::from_fn(|j| r0[(i, j)])),
            moves,
            count: self.moves.len().min(MAX_MOVES),
        }
    }
}

/// The desired internal wrenches of a load level `f` (traction > 0): every end effector pulls on
/// the object away from its CM with `f` along the CM → tip direction, so the object pulls the end
/// effector back (`h_i = −f u_i` in P's convention), projected onto `Ker G` (unchanged for
/// symmetric grasps such as the bar's or three arms at 120°).
pub fn radial_internal<const M: usize, const NA: usize>(
    formation: &Formation<M, NA>,
    f: f64,
) -> Option<EeWrenches<M, NA>> {
    let h = EeWrenches(core::array::from_fn(|i| {
        let r = formation.r[i];
        let n = r.norm();
        let u = if n > 1e-12 { r / n } else { Vector3::zeros() };
        let full = Vector6::new(-f * u[0], -f * u[1], -f * u[2], 0.0, 0.0, 0.0);
        coopdyn_runtime::closed_chain::linalg::restrict_vec::<M>(&full)
    }));
    formation.kernel_part(&h)
}

/// One recorded sample (spatial 6-vectors; the start of a step).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DpSample {
    /// Time (s).
    pub t: f64,
    /// Object CM position and its desired value (m).
    pub p: [f64; 3],
    pub p_d: [f64; 3],
    /// Orientation relative to the start (rotation vector, rad) and its desired value.
    pub rot: [f64; 3],
    pub rot_d: [f64; 3],
    /// Object twist and acceleration, actual and desired.
    pub twist: [f64; 6],
    pub twist_d: [f64; 6],
    pub accel: [f64; 6],
    pub accel_d: [f64; 6],
    /// Tip positions.
    pub tips: Vec<[f64; 3]>,
    /// Internal wrenches measured on the plant's interaction wrenches, per end effector.
    pub h_int: Vec<[f64; 6]>,
    /// Their desired values `h^{int,d}`.
    pub h_int_d: Vec<[f64; 6]>,
    /// The allocator's wrenches `h_w`.
    pub h_w: Vec<[f64; 6]>,
}

/// A recorded run.
#[derive(Clone, Debug, Default)]
pub struct DpRecord {
    /// `bar` or the pair's name.
    pub name: String,
    /// Planar pair (task coordinates x, y, θ_z).
    pub planar: bool,
    pub samples: Vec<DpSample>,
}

impl DpRecord {
    /// `max_t |h^int − h^{int,d}|∞` (N, N·m).
    pub fn internal_error(&self) -> f64 {
        self.samples
            .iter()
            .flat_map(|s| s.h_int.iter().zip(&s.h_int_d))
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max)
    }

    /// `max_t |p − p_other|` (m) against another run of the same length.
    pub fn position_difference(&self, other: &DpRecord) -> f64 {
        self.samples
            .iter()
            .zip(&other.samples)
            .map(|(a, b)| (Vector3::from(a.p) - Vector3::from(b.p)).norm())
            .fold(0.0, f64::max)
    }

    /// `max_t |p − p_d|` (m).
    pub fn tracking_error(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| (Vector3::from(s.p) - Vector3::from(s.p_d)).norm())
            .fold(0.0, f64::max)
    }
}

pub(super) fn spatial<const M: usize>(v: &SVector<f64, M>) -> [f64; 6] {
    let e = coopdyn_runtime::closed_chain::linalg::expand_vec::<M>(v);
    core::array::from_fn(|i| e[i])
}

pub(super) fn spatial_all<const M: usize, const NA: usize>(h: &EeWrenches<M, NA>) -> Vec<[f64; 6]> {
    h.0.iter().map(spatial::<M>).collect()
}

/// P's bar (P §IV): 1.75 kg, `J = diag(0.055, 0.055, 1e−5)` kg·m² (axis z), end effectors at
/// `ᵒr = (0, 0, ±0.40)` m with the object's orientation, each of mass 10 kg and inertia 0.5 kg·m².
pub struct Bar {
    pub mass: f64,
    pub inertia: Matrix3<f64>,
    pub grasps: [Vector3<f64>; 2],
    pub ee_mass: f64,
    pub ee_inertia: f64,
    pub gravity: Vector3<f64>,
}

impl Bar {
    /// The paper's numbers.
    pub fn paper() -> Self {
        Bar {
            mass: 1.75,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.055, 0.055, 1e-5)),
            grasps: [Vector3::new(0.0, 0.0, 0.4), Vector3::new(0.0, 0.0, -0.4)],
            ee_mass: 10.0,
            ee_inertia: 0.5,
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    fn ee_inertias(&self) -> Option<EeInertias<6, 2>> {
        let m = SMatrix::<f64, 6, 6>::from_diagonal(&Vector6::new(
            self.ee_mass,
            self.ee_mass,
            self.ee_mass,
            self.ee_inertia,
            self.ee_inertia,
            self.ee_inertia,
        ));
        EeInertias::new([m, m])
    }
}

/// The bar's state: CM position, orientation (unit quaternion), twist `[v; ω]` (world).
#[derive(Clone, Copy, Debug)]
struct BarState {
    p: Vector3<f64>,
    q: UnitQuaternion<f64>,
    v: Vector6<f64>,
}

/// What the controller and the plant give at one state.
struct BarEval {
    accel: Vector6<f64>,
    h_int: EeWrenches<6, 2>,
    h_int_d: EeWrenches<6, 2>,
    h_w: EeWrenches<6, 2>,
    tips: [[f64; 3]; 2],
}

/// Controller (impedance + distribution + allocator) and plant (P eq. 12, eq. 6) at `x`.
fn bar_eval(
    bar: &Bar,
    sc: &DpScenario,
    path: &Path,
    t: f64,
    x: &BarState,
) -> Result<BarEval, String> {
    let singular = |what: &str| format!("t = {t:.3} s: {what} is not positive definite");
    let rot = *x.q.to_rotation_matrix().matrix();
    let kc = rot * bar.inertia * rot.transpose();
    let w = Vector3::new(x.v[3], x.v[4], x.v[5]);
    let tip_p: [Vector3<f64>; 2] = core::array::from_fn(|i| x.p + rot * bar.grasps[i]);
    let tips = tip_p.map(|p| [p[0], p[1], p[2]]);
    let inertia = bar
        .ee_inertias()
        .ok_or_else(|| singular("an end-effector inertia"))?;
    let formation = Formation::<6, 2>::new(&tips, &[x.p[0], x.p[1], x.p[2]], &w, false);
    let reference = path.reference::<6>(t);
    // The end effectors' own motion follows the object's (rigid grasp, P eq. 2).
    let rows = |m: &Matrix3<f64>| core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
    let h_x = EeWrenches(core::array::from_fn(|i| {
        let r = tip_p[i] - x.p;
        let vt = Vector3::new(x.v[0], x.v[1], x.v[2]) + w.cross(&r);
        let twist = SVector::<f64, 6>::from_column_slice(&[vt[0], vt[1], vt[2], w[0], w[1], w[2]]);
        let desired: EeMotion<6> = desired_tip(&reference, &bar.grasps[i]);
        impedance_wrench::<6>(
            &sc.impedance,
            &inertia.m[i],
            &tips[i],
            &rows(&rot),
            &twist,
            &desired,
        )
    }));
    // The desired object wrench (P eq. 7 at the desired acceleration), split minimum-norm.
    let m_o = SMatrix::<f64, 6, 6>::from_fn(|i, j| match (i < 3, j < 3) {
        (true, true) => bar.mass * f64::from(u8::from(i == j)),
        (false, false) => kc[(i - 3, j - 3)],
        _ => 0.0,
    });
    let gyro = w.cross(&(kc * w));
    let h_g = -bar.gravity * bar.mass;
    let bias =
        SVector::<f64, 6>::from_column_slice(&[h_g[0], h_g[1], h_g[2], gyro[0], gyro[1], gyro[2]]);
    let h_o_d = m_o * reference.accel + bias;
    let h_d = formation
        .min_norm_split(&h_o_d)
        .ok_or_else(|| singular("G Gᵀ"))?;
    let h_int_d = radial_internal(&formation, sc.load.level(t)).ok_or_else(|| singular("G Gᵀ"))?;
    let h_w = formation
        .allocate(&inertia, &h_x.plus(&h_d), &h_int_d)
        .ok_or_else(|| singular("the formation's constraint system"))?;
    let h_sigma = h_x.plus(&h_d).plus(&h_w);
    // Plant: the object's own non-interaction wrench (disturbance − gyroscopic − gravity terms).
    let h_o_sigma = SVector::<f64, 6>::from_column_slice(&sc.disturbance) - bias;
    let (xdd, h) = formation
        .interaction(&inertia, &m_o, &h_o_sigma, &h_sigma)
        .ok_or_else(|| singular("the system's inertia M_o + G M Gᵀ"))?;
    let h_int = formation
        .internal_part(&inertia, &h)
        .ok_or_else(|| singular("the formation's constraint system"))?;
    Ok(BarEval {
        accel: Vector6::from_fn(|i, _| xdd[i]),
        h_int,
        h_int_d,
        h_w,
        tips,
    })
}

/// The tip motion the desired object motion imposes on the end effector at `ᵒr = grasp` (with the
/// object's orientation).
fn desired_tip(
    reference: &coopdyn_runtime::closed_chain::ObjectReference<6>,
    grasp: &Vector3<f64>,
) -> EeMotion<6> {
    let pose = coopdyn_runtime::model::Pose {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        xyz: [-grasp[0], -grasp[1], -grasp[2]],
    };
    coopdyn_runtime::closed_chain::impedance::tip_motion_of::<6>(reference, &pose)
}

/// The bar experiment on P's own set-up (module docs): RK4 of the object's motion under the
/// interaction dynamics (P eq. 12), the controller evaluated at every stage, the orientation as a
/// unit quaternion renormalised after every step.
pub fn run_bar(bar: &Bar, sc: &DpScenario) -> Result<DpRecord, String> {
    let mut x = BarState {
        p: Vector3::zeros(),
        // The bar's axis (object z) along world x: object frame = world rotated about y by π/2.
        q: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), core::f64::consts::FRAC_PI_2),
        v: Vector6::zeros(),
    };
    let r0 = *x.q.to_rotation_matrix().matrix();
    let path = sc.path(&x.p, &r0);
    let n = (sc.duration / sc.dt).round() as usize;
    let mut rec = DpRecord {
        name: "bar".into(),
        planar: false,
        samples: Vec::with_capacity(n + 1),
    };
    let h = sc.dt;
    for k in 0..=n {
        let t = k as f64 * h;
        let e1 = bar_eval(bar, sc, &path, t, &x)?;
        let s = path.sample(t);
        let rot = *x.q.to_rotation_matrix().matrix();
        rec.samples.push(DpSample {
            t,
            p: [x.p[0], x.p[1], x.p[2]],
            p_d: [s.p[0], s.p[1], s.p[2]],
            rot: log_so3(&(rot * r0.transpose())).into(),
            rot_d: log_so3(&(s.rot * r0.transpose())).into(),
            twist: x.v.into(),
            twist_d: s.twist.into(),
            accel: e1.accel.into(),
            accel_d: s.accel.into(),
            tips: e1.tips.to_vec(),
            h_int: spatial_all(&e1.h_int),
            h_int_d: spatial_all(&e1.h_int_d),
            h_w: spatial_all(&e1.h_w),
        });
        if k == n {
            break;
        }
        // RK4: derivative of (p, q, v) is (v_lin, ½ ω ⊗ q, accel).
        let stage = |x0: &BarState, dt: f64, d: &(Vector3<f64>, Vector3<f64>, Vector6<f64>)| {
            let (dp, dw, dv) = d;
            BarState {
                p: x0.p + dp * dt,
                q: UnitQuaternion::from_scaled_axis(dw * dt) * x0.q,
                v: x0.v + dv * dt,
            }
        };
        let deriv = |x: &BarState, acc: &Vector6<f64>| {
            (
                Vector3::new(x.v[0], x.v[1], x.v[2]),
                Vector3::new(x.v[3], x.v[4], x.v[5]),
                *acc,
            )
        };
        let d1 = deriv(&x, &e1.accel);
        let x2 = stage(&x, 0.5 * h, &d1);
        let d2 = deriv(&x2, &bar_eval(bar, sc, &path, t + 0.5 * h, &x2)?.accel);
        let x3 = stage(&x, 0.5 * h, &d2);
        let d3 = deriv(&x3, &bar_eval(bar, sc, &path, t + 0.5 * h, &x3)?.accel);
        let x4 = stage(&x, h, &d3);
        let d4 = deriv(&x4, &bar_eval(bar, sc, &path, t + h, &x4)?.accel);
        let comb = |a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>, d: &Vector3<f64>| {
            (a + b * 2.0 + c * 2.0 + d) / 6.0
        };
        x = BarState {
            p: x.p + comb(&d1.0, &d2.0, &d3.0, &d4.0) * h,
            // The angular velocities of the stages, averaged (a Lie-group RK4 step to O(h⁴) for
            // the smooth motions here), applied on the left in world axes.
            q: UnitQuaternion::from_scaled_axis(comb(&d1.1, &d2.1, &d3.1, &d4.1) * h) * x.q,
            v: x.v + (d1.2 + d2.2 * 2.0 + d3.2 * 2.0 + d4.2) * (h / 6.0),
        };
        x.q.renormalize();
    }
    Ok(rec)
}

pub(super) fn rot_rel(rot: &Matrix3<f64>, r0: &Matrix3<f64>) -> [f64; 3] {
    log_so3(&(rot * r0.transpose())).into()
}

pub(super) fn rot_of(rot: &[[f64; 3]; 3]) -> Matrix3<f64> {
    mat3(rot)
}

/// The same experiment on a pair's URDF arms in the closed-chain plant (U eq. 48–50, the
/// simulator of [`super::Simulator`]): `ClosedChain::impedance_tick` as the controller, evaluated
/// at every RK4 stage (the continuous-time law), `h^{int,d}` the radial load cycle of the current
/// formation. The internal wrenches are measured on the plant's contact wrenches
/// (`h = −f_c = −(Φ Y + Ψ ε)`, with the plant's ε).
pub fn run_arms<P: Pair<M, NA>, const M: usize, const NA: usize>(
    sc: &DpScenario,
    gains: &ImpedanceGains,
) -> Result<DpRecord, String> {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let model = &P::MODEL;
    let home = model
        .home
        .ok_or_else(|| format!("pair '{}' has no home pose in its pair.toml", model.name))?;
    let q0 = P::Joints::from_fn(|i| home.get(i).copied().unwrap_or(f64::NAN));
    let cfg = Config::DEFAULT;
    let s0 = Cc::<P, M, NA>::state(&q0, &P::Joints::ZERO, &cfg);
    let (p0, r0) = (s0.p_o, s0.rot_o);
    let path = sc.path(&p0, &r0);
    let sim_cfg = SimConfig {
        dt: sc.dt,
        hold: ControlHold::PerStage,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<P, M, NA>::new(q0, P::Joints::ZERO, sim_cfg, sc.plant::<M>());
    let internal_d = |t: f64, ts: &TickState<P, M, NA>| {
        radial_internal(&Cc::<P, M, NA>::formation(ts), sc.load.level(t))
    };
    let n = (sc.duration / sc.dt).round() as usize;
    let mut rec = DpRecord {
        name: model.name.into(),
        planar: model.planar,
        samples: Vec::with_capacity(n + 1),
    };
    let fail = |t: f64, what: &str| format!("t = {t:.3} s: {what}");
    for _ in 0..=n {
        let t = sim.t;
        let ts = Cc::<P, M, NA>::tick_state(&sim.q, &sim.qd, &cfg);
        let reference = path.reference::<M>(t);
        let h_int_d = internal_d(t, &ts).ok_or_else(|| fail(t, "G Gᵀ is singular"))?;
        let cmd = Cc::<P, M, NA>::impedance_command(&ts, &reference, &h_int_d, gains)
            .ok_or_else(|| fail(t, "an inertia or the allocator's system is singular"))?;
        let mut ctrl = |t: f64, q: &P::Joints, qd: &P::Joints, _: bool, tau: &mut P::Joints| {
            let ts = Cc::<P, M, NA>::tick_state(q, qd, &cfg);
            let h_int_d = internal_d(t, &ts).unwrap_or(EeWrenches::ZERO);
            Cc::<P, M, NA>::impedance_tick(
                q,
                qd,
                &path.reference::<M>(t),
                &h_int_d,
                gains,
                &cfg,
                tau,
            )
        };
        let rep = sim.step(&mut ctrl);
        if rep.control_status.is_fatal() || rep.plant_status.is_fatal() {
            return Err(fail(
                t,
                &format!(
                    "tick status {}, plant status {}",
                    rep.control_status, rep.plant_status
                ),
            ));
        }
        let h = EeWrenches::<M, NA>(core::array::from_fn(|i| {
            -(rep.wrench_motion[i] + rep.wrench_internal[i])
        }));
        let h_int = cmd
            .formation
            .internal_part(&cmd.inertia, &h)
            .ok_or_else(|| fail(t, "the formation's constraint system is singular"))?;
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&ts.arms);
        let rot = rot_of(&ts.object.rot_o);
        let s = path.sample(t);
        rec.samples.push(DpSample {
            t,
            p: ts.object.p_o,
            p_d: [s.p[0], s.p[1], s.p[2]],
            rot: rot_rel(&rot, &r0),
            rot_d: rot_rel(&s.rot, &r0),
            twist: spatial(&ts.object.nu_obj),
            twist_d: s.twist.into(),
            accel: spatial(&rep.xdd),
            accel_d: s.accel.into(),
            tips: tips.iter().map(|t| t.p).collect(),
            h_int: spatial_all(&h_int),
            h_int_d: spatial_all(&h_int_d),
            h_w: spatial_all(&cmd.h_w),
        });
    }
    Ok(rec)
}

/// The report's decoupled law (U eq. 66–69, `track_tick`) on the same pair, trajectory and load
/// cycle, for comparison: `ε_d = M f^int` with the desired internal contact wrenches
/// `f^int = −h^{int,d}`. Returns `max_t |ε − ε_d|∞` of the plant (N, N·m) and the record (its
/// `h_int` holds the plant's internal contact wrenches `Σ_k Ψ_ik ε_k` as P-convention wrenches).
pub fn run_arms_decoupled<P: Pair<M, NA>, const M: usize, const NA: usize>(
    sc: &DpScenario,
) -> Result<(f64, DpRecord), String> {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let model = &P::MODEL;
    let home = model
        .home
        .ok_or_else(|| format!("pair '{}' has no home pose in its pair.toml", model.name))?;
    let q0 = P::Joints::from_fn(|i| home.get(i).copied().unwrap_or(f64::NAN));
    let cfg = Config::DEFAULT;
    let s0 = Cc::<P, M, NA>::state(&q0, &P::Joints::ZERO, &cfg);
    let (p0, r0) = (s0.p_o, s0.rot_o);
    let path = sc.path(&p0, &r0);
    let sim_cfg = SimConfig {
        dt: sc.dt,
        hold: ControlHold::PerStage,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<P, M, NA>::new(q0, P::Joints::ZERO, sim_cfg, sc.plant::<M>());
    let gains = Gains::<M> {
        kp: SVector::repeat(64.0),
        kd: SVector::repeat(16.0),
        k_null: 10.0,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let eps_d = |t: f64, s: &coopdyn_runtime::closed_chain::State<P, M, NA>| -> P::Eps {
        let h = radial_internal(&Cc::<P, M, NA>::formation(&s.tick), sc.load.level(t))
            .unwrap_or(EeWrenches::ZERO);
        P::Eps::from_fn(|r| {
            let (k, row) = (1 + r / M, r % M);
            (0..NA).fold(0.0, |acc, i| {
                acc + (s.dist.m[k][i] * -h.0[i]).get(row).copied().unwrap_or(0.0)
            })
        })
    };
    let mut ts = TrackingState::<P::Eps>::default();
    let n = (sc.duration / sc.dt).round() as usize;
    let mut rec = DpRecord {
        name: format!("{} (decoupled law)", model.name),
        planar: model.planar,
        samples: Vec::with_capacity(n + 1),
    };
    let mut worst = 0.0f64;
    for _ in 0..=n {
        let t = sim.t;
        let s = Cc::<P, M, NA>::state(&sim.q, &sim.qd, &cfg);
        let e_d = eps_d(t, &s);
        let mut ctrl = |t: f64, q: &P::Joints, qd: &P::Joints, _: bool, tau: &mut P::Joints| {
            let s = Cc::<P, M, NA>::state(q, qd, &cfg);
            let e = eps_d(t, &s);
            let r = path.reference::<M>(t);
            Cc::<P, M, NA>::track_tick(q, qd, &r, &e, None, &gains, sc.dt, &mut ts, &cfg, tau)
        };
        let rep = sim.step(&mut ctrl);
        if rep.control_status.is_fatal() || rep.plant_status.is_fatal() {
            return Err(format!(
                "t = {t:.3} s: tick status {}, plant status {}",
                rep.control_status, rep.plant_status
            ));
        }
        for (a, b) in rep.eps.as_flat().iter().zip(e_d.as_flat()) {
            worst = worst.max((a - b).abs());
        }
        let h_int_d = radial_internal(&Cc::<P, M, NA>::formation(&s.tick), sc.load.level(t))
            .unwrap_or(EeWrenches::ZERO);
        let sample = path.sample(t);
        rec.samples.push(DpSample {
            t,
            p: s.tick.object.p_o,
            p_d: [sample.p[0], sample.p[1], sample.p[2]],
            rot: rot_rel(&s.rot_o, &r0),
            rot_d: rot_rel(&sample.rot, &r0),
            h_int: rep.wrench_internal.iter().map(|f| spatial(&-f)).collect(),
            h_int_d: spatial_all(&h_int_d),
            ..DpSample::default()
        });
    }
    Ok((worst, rec))
}
