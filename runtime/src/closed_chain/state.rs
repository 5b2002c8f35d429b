//! The per-tick state: both arms' kinematics, grasp vectors, object pose and twist, the
//! distribution blocks and the closure errors.

use super::arm_state::ArmState;
use super::distribution::{DistributionBlocks, distribution, effective_r, set_rates};
use super::linalg::{expand_vec, mat3};
use super::status::{Config, Status};
use super::{ClosedChain, PairConsts};
use crate::arm::Arm;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// How far the state is from closing the chain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosureErrors {
    /// `|p_o2 − p_o1|` (m): object CM position predicted by arm 2 minus arm 1's (planar: x, y).
    pub position: f64,
    /// Angle of `R_o2 R_o1ᵀ` (rad), `asin` of its skew part (exact up to π/2, saturating beyond;
    /// planar: the z component).
    pub rotation: f64,
    /// `|A q̇|∞`: velocity closure.
    pub velocity: f64,
}

/// Everything computed once per tick from `(q, q̇)`. See the module docs of
/// [`closed_chain`](super) for frames.
#[derive(Clone, Copy, Debug)]
pub struct State<
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
> {
    /// Arm 1.
    pub arm1: ArmState<N1, M, K1>,
    /// Arm 2.
    pub arm2: ArmState<N2, M, K2>,
    /// `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world).
    pub r: [Vector3<f64>; 2],
    /// Object CM position, from arm 1 (`p_tip,1 + r_1`).
    pub p_o: Vector3<f64>,
    /// Object orientation `R_o = R_tip,1 · grasp_1.rot` (world ← object).
    pub rot_o: Matrix3<f64>,
    /// Object inertia about its CM in world axes `K_c = R_o K R_oᵀ`.
    pub k_c: Matrix3<f64>,
    /// Object twist `ẋ_c = Φᵀ J q̇` (task coordinates, U eq. 36).
    pub nu_obj: SVector<f64, M>,
    /// Object angular velocity (world; `(0, 0, ω_z)` for planar pairs).
    pub omega: Vector3<f64>,
    /// `L`, `Ψ`, `M`, `Φ`, `Ψ̇`, `Φ̇`.
    pub dist: DistributionBlocks<M>,
    /// `Λ = blkdiag(m I, K_c)` restricted to the task coordinates.
    pub lambda: SMatrix<f64, M, M>,
    /// `[−m g; ω × K_c ω]` (task coordinates): `Y = Λ ẍ_c + y_bias`.
    pub y_bias: SVector<f64, M>,
    /// `A q̇` (velocity closure residual, M).
    pub a_qd: SVector<f64, M>,
    /// Closure errors.
    pub closure: ClosureErrors,
    /// Flags raised while computing the state (input, Jacobians, closure; `FATAL` if any of
    /// them makes the state unusable under the [`Config`]).
    pub status: Status,
}

impl<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
> ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    /// Split a joint vector into the two arms'.
    pub fn split(v: &[f64; N12]) -> ([f64; N1], [f64; N2]) {
        let () = Self::CHECK;
        (
            core::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN)),
            core::array::from_fn(|i| v.get(N1 + i).copied().unwrap_or(f64::NAN)),
        )
    }

    /// Compute the [`State`] at joint positions `q` and velocities `qd` (arm 1 then arm 2): the
    /// tick's state ([`Self::tick_state`]: arms, object pose and twist, closure, status) plus the
    /// dense distribution blocks and their rates, `K_c`, `Λ` and `[−m g; ω × K_c ω]`.
    pub fn state(
        q: &[f64; N12],
        qd: &[f64; N12],
        cfg: &Config,
    ) -> State<N1, N2, N12, M, NR, K1, K2> {
        let model = &P::MODEL;
        let planar = model.planar;
        let ts = Self::tick_state(q, qd, cfg);
        let (arm1, arm2, closure, status) = (ts.arm1, ts.arm2, ts.closure, ts.status);
        let r = [Vector3::from(ts.object.r[0]), Vector3::from(ts.object.r[1])];
        let p_o = Vector3::from(ts.object.p_o);
        let rot_o = Matrix3::from_fn(|i, j| ts.object.rot_o[i][j]);
        let k_c = rot_o * mat3(&model.object.inertia) * rot_o.transpose();
        let nu_obj = ts.object.nu_obj;
        let a_qd = ts.object.a_qd;

        let re = effective_r(&r, planar);
        let (mut dist, d6) = distribution::<M>(&model.distribution, &re);
        let w6 = expand_vec(&nu_obj);
        let omega = Vector3::new(w6[3], w6[4], w6[5]);
        set_rates(&mut dist, &model.distribution, &d6, &re, &omega, planar);

        let m = model.object.mass;
        let mut lam6 = nalgebra::Matrix6::<f64>::zeros();
        lam6.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        lam6.fixed_view_mut::<3, 3>(3, 3).copy_from(&k_c);
        let lambda = super::linalg::restrict::<M>(&lam6);
        let gyro = omega.cross(&(k_c * omega));
        let grav = model.gravity;
        let yb6 = Vector6::new(
            -m * grav[0],
            -m * grav[1],
            -m * grav[2],
            gyro[0],
            gyro[1],
            gyro[2],
        );
        let y_bias = super::linalg::restrict_vec::<M>(&yb6);
        State {
            arm1,
            arm2,
            r,
            p_o,
            rot_o,
            k_c,
            nu_obj,
            omega,
            dist,
            lambda,
            y_bias,
            a_qd,
            closure,
            status,
        }
    }
}

/// The tick's status from the per-arm conditioning, the closure errors and what `status` already
/// holds (non-finite input, joint limits): singular or ill-conditioned arms without the damped
/// fallback, non-finite input, and (with `cfg.closure_fatal`) a violated closure are fatal.
pub(super) fn assess<
    const N1: usize,
    const N2: usize,
    const M: usize,
    const K1: usize,
    const K2: usize,
>(
    mut status: Status,
    arm1: &ArmState<N1, M, K1>,
    arm2: &ArmState<N2, M, K2>,
    closure: &ClosureErrors,
    cfg: &Config,
) -> Status {
    let mut fatal = status.contains(Status::NON_FINITE_INPUT);
    let arms = [
        (
            arm1.singular,
            arm1.ill_conditioned,
            arm1.damped(),
            Status::ARM1_SINGULAR,
            Status::ARM1_ILL_CONDITIONED,
        ),
        (
            arm2.singular,
            arm2.ill_conditioned,
            arm2.damped(),
            Status::ARM2_SINGULAR,
            Status::ARM2_ILL_CONDITIONED,
        ),
    ];
    for (sing, ill, damped, fs, fi) in arms {
        if sing {
            status |= fs;
        }
        if ill {
            status |= fi;
        }
        if damped {
            status |= Status::DAMPED;
        } else {
            fatal |= sing || ill;
        }
    }
    let pos_bad =
        !(closure.position <= cfg.closure_pos_tol && closure.rotation <= cfg.closure_rot_tol);
    let vel_bad = !(closure.velocity <= cfg.closure_vel_tol);
    if pos_bad {
        status |= Status::CLOSURE_POSITION;
    }
    if vel_bad {
        status |= Status::CLOSURE_VELOCITY;
    }
    fatal |= cfg.closure_fatal && (pos_bad || vel_bad);
    if fatal {
        status |= Status::FATAL;
    }
    status
}
