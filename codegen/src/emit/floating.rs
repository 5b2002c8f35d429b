//! The moving-base kernel family of one arm (SPEC.md §6, pairs with a `[base]` that moves): the
//! arm's floating-root inverse dynamics and its coupling with the base, in the base body frame at
//! the base origin, with the arm's mount (`base_pose` = base `<-` base_link) folded in as literals.
//! Emitted into the arm's module (`armK`) with the `FloatingArm` implementation; the moving-base
//! layer of the runtime rotates the base's world quantities in and the results out.

use super::kernel::{Kernel, Shape, emit};
use crate::algo::{
    JointVars, SLOT_COS, SLOT_Q, SLOT_QD, SLOT_QDD, SLOT_SIN, crba, kinematics, rnea,
};
use crate::model::Arm;
use crate::sym::{OpCount, Scope, V3, input};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// Argument slot of the base motion `[ω; ω̇; v̇ − g]` (9 entries, base axes).
const SLOT_BASE: u16 = 5;

/// The floating kernels of arm `index`: the functions, the `FloatingArm` impl (for the module's
/// `Kernels`), and the operation counts.
pub struct FloatingCode {
    pub items: TokenStream,
    pub ops: Vec<(&'static str, OpCount)>,
}

/// Emits `floating_inverse_dynamics_trig` and `base_coupling_trig` for `arm`.
pub fn floating_code(arm: &Arm, index: usize) -> FloatingCode {
    let n = arm.joints.len();
    let _scope = Scope::new();
    let v = JointVars::with_trig_inputs(n);
    let kin = kinematics::forward(arm, &v);
    let slot3 = |k: usize| V3(core::array::from_fn(|i| input(SLOT_BASE, 3 * k + i)));
    let base = rnea::BaseMotion {
        w: slot3(0),
        wd: slot3(1),
        a: slot3(2),
    };
    let (tau, (f, m)) = rnea::floating_inverse_dynamics(arm, &kin, &base, &v.qd, &v.qdd);
    let coupling = crba::base_coupling(arm, &kin);
    let momentum_rows = (0..6)
        .flat_map(|r| coupling.momentum.iter().map(move |col| col[r]))
        .collect();
    let (q, sin_q, cos_q) = (
        ("q", n, SLOT_Q),
        ("sin_q", n, SLOT_SIN),
        ("cos_q", n, SLOT_COS),
    );
    let (qd, qdd, motion) = (
        ("qd", n, SLOT_QD),
        ("qdd", n, SLOT_QDD),
        ("base", 9, SLOT_BASE),
    );
    let id_args = [q, sin_q, cos_q, qd, qdd, motion];
    let coupling_args = [q, sin_q, cos_q];
    let arm_no = index + 1;
    let mount = format!(
        "The arm's mount (base `<-` `{}`: `R` = {:?}, `t` = {:?}) is folded in as literals.",
        arm.base_link, arm.base_pose.rot, arm.base_pose.xyz
    );
    let trig = super::chain::TRIG_NOTE.to_string();
    let kernels = [
        Kernel {
            name: "floating_inverse_dynamics_trig",
            doc: vec![
                format!(
                    "Floating-root inverse dynamics of arm {arm_no} on the moving base (SPEC.md §6, S eq. 2 and 4), recursive Newton–Euler: the joint torques `τ` ({n}) and the wrench `[f; n]` (6) the base applies to the arm's moving links, about the base origin (its CM), base axes — the arm's share of the base row of `[f_b; τ] = H [v̇_b; q̈] + c` (no contact wrench: add `J_iᵀ f_ci`, `X_iᵀ f_ci`)."
                ),
                "`base` = `[ω; ω̇; v̇ − g]` in base axes: the base's angular velocity and acceleration and the classical acceleration of its origin minus gravity (the base's linear velocity does not enter).".into(),
                mount.clone(),
                trig.clone(),
            ],
            args: &id_args,
            returns: vec![
                (Shape::Vector(n), tau),
                (Shape::Vector(6), [f.0, m.0].concat()),
            ],
        },
        Kernel {
            name: "base_coupling_trig",
            doc: vec![
                format!(
                    "Arm {arm_no}'s coupling with the moving base (SPEC.md §6), composite-rigid-body algorithm, base axes, about the base origin: the momentum columns `H_bq` (6×{n}, column `k` = `[p; L]` of the bodies `k..{n}` per unit `q̇_k`), and the first moment `h = m c` (3) and rotational inertia `I_o` (3×3) of all the arm's moving bodies (mass `MOVING_MASS`): the arm's share of `H_bb`; and the arm's joint-space inertia `D` ({n}×{n}, the same composites, `H_qq`)."
                ),
                mount,
                trig,
            ],
            args: &coupling_args,
            returns: vec![
                (Shape::Matrix(6, n), momentum_rows),
                (Shape::Vector(3), coupling.inertia.h.0.to_vec()),
                (
                    Shape::Matrix(3, 3),
                    coupling.inertia.io.0.iter().flatten().copied().collect(),
                ),
                (
                    Shape::Matrix(n, n),
                    coupling.mass_matrix.iter().flatten().cloned().collect(),
                ),
            ],
        },
    ];
    let mut fns = TokenStream::new();
    let mut ops = Vec::new();
    for k in &kernels {
        let (tokens, count) = emit(k);
        fns.extend(tokens);
        ops.push((k.name, count));
    }
    let mass: f64 = arm.joints.iter().map(|j| j.body.mass).sum();
    let mass = super::body::literal(mass);
    let dof = Literal::usize_unsuffixed(n);
    let items = quote! {
        /// Mass of the arm's moving bodies (kg): everything beyond its first joint.
        pub const MOVING_MASS: f64 = #mass;
        #fns

        impl ::coopdyn_runtime::arm::FloatingArm<#dof> for Kernels {
            const MOVING_MASS: f64 = MOVING_MASS;
            #[inline]
            fn floating_inverse_dynamics_trig(
                q: &[f64; #dof],
                t: &::coopdyn_runtime::arm::Trig<#dof>,
                qd: &[f64; #dof],
                qdd: &[f64; #dof],
                base: &::coopdyn_runtime::arm::BaseMotion,
            ) -> ([f64; #dof], [f64; 6]) {
                let m = [
                    base.w[0], base.w[1], base.w[2], base.wd[0], base.wd[1], base.wd[2],
                    base.a[0], base.a[1], base.a[2],
                ];
                floating_inverse_dynamics_trig(q, &t.sin, &t.cos, qd, qdd, &m)
            }
            #[inline]
            fn base_coupling_trig(
                q: &[f64; #dof],
                t: &::coopdyn_runtime::arm::Trig<#dof>,
            ) -> ::coopdyn_runtime::arm::BaseCoupling<#dof> {
                let (momentum, first_moment, inertia, mass_matrix) =
                    base_coupling_trig(q, &t.sin, &t.cos);
                ::coopdyn_runtime::arm::BaseCoupling { momentum, first_moment, inertia, mass_matrix }
            }
        }
    };
    FloatingCode { items, ops }
}
