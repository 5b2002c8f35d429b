//! The per-arm kernel family (SPEC.md §1): tip pose, `J`, `J̇q̇`, `D`, `C`, inverse dynamics, and the
//! arm's `MODEL` constant and slice-based `ArmKernels` implementation.

use super::data::arm_model;
use super::ident::arm_module;
use super::kernel::{Kernel, Shape, emit};
use crate::algo::{
    JointVars, SLOT_COS, SLOT_Q, SLOT_QD, SLOT_QDD, SLOT_SIN, crba, jacobian, kinematics, rnea,
};
use crate::model::{Arm, JointKind, Pair};
use crate::sym::{Expr, OpCount, Scope, c};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The emitted module of one arm and the operation count of each kernel.
pub struct ArmCode {
    pub module: TokenStream,
    pub ops: Vec<(&'static str, OpCount)>,
}

fn flat_matrix(rows: &[Vec<Expr>]) -> Vec<Expr> {
    rows.iter().flat_map(|r| r.iter().copied()).collect()
}

/// `J` as rows (6×N) from its columns.
fn jacobian_rows(cols: &[[Expr; 6]]) -> Vec<Expr> {
    (0..6)
        .flat_map(|r| cols.iter().map(move |col| col[r]))
        .collect()
}

/// Every symbolic output of one arm at the joint variables `v`.
struct ArmExprs {
    tip_p: Vec<Expr>,
    tip_r: Vec<Expr>,
    j_rows: Vec<Expr>,
    jdqd: Vec<Expr>,
    d: Vec<Expr>,
    bias: Vec<Expr>,
    tau: Vec<Expr>,
}

fn arm_exprs(pair: &Pair, arm: &Arm, v: &JointVars) -> ArmExprs {
    let n = arm.joints.len();
    let kin = kinematics::forward(arm, v);
    let zeros = vec![c(0.0); n];
    let j_rows = jacobian_rows(&jacobian::jacobian(arm, &kin));
    ArmExprs {
        tip_p: kin.tip_pos.0.to_vec(),
        tip_r: kin
            .tip_rot
            .0
            .iter()
            .flat_map(|r| r.iter().copied())
            .collect(),
        jdqd: jacobian::jacobian_dot_qd(arm, &kin, &v.qd).to_vec(),
        d: flat_matrix(&crba::mass_matrix(arm, &kin)),
        bias: rnea::inverse_dynamics(arm, &kin, pair.gravity, &v.qd, &zeros),
        tau: rnea::inverse_dynamics(arm, &kin, pair.gravity, &v.qd, &v.qdd),
        j_rows,
    }
}

const TRIG_NOTE: &str = "Takes `sin_q`, `cos_q` from `joint_trig(q)` so one tick computes each joint's sine and cosine once.";

/// Emits `armN` for arm `index` of `pair`.
pub fn arm_module_code(pair: &Pair, index: usize) -> ArmCode {
    let arm: &Arm = &pair.arms[index];
    let n = arm.joints.len();
    let _scope = Scope::new();
    let e = arm_exprs(pair, arm, &JointVars::new(n));
    let t = arm_exprs(pair, arm, &JointVars::with_trig_inputs(n));
    let q_vars = JointVars::new(n);
    // The full `J̇` only as the plain kernel: the tick forms what it needs of `J̇` from `J`'s
    // columns (`coopdyn_runtime::arm::jacobian_rate`), so there is no `_trig` variant.
    let jdot_rows = jacobian::jacobian_dot(&e.j_rows, &q_vars);
    let names: Vec<&str> = arm.joints.iter().map(|j| j.name.as_str()).collect();
    let joint_list = format!("Joints (argument order): {}.", names.join(", "));
    let (q, qd, qdd) = (("q", n, SLOT_Q), ("qd", n, SLOT_QD), ("qdd", n, SLOT_QDD));
    let (sin_q, cos_q) = (("sin_q", n, SLOT_SIN), ("cos_q", n, SLOT_COS));
    let arg_q = [q];
    let arg_qqd = [q, qd];
    let arg_all = [q, qd, qdd];
    let trig_qqd = [q, sin_q, cos_q, qd];
    let trig_q = [q, sin_q, cos_q];
    let trig_all = [q, sin_q, cos_q, qd, qdd];
    let tip = &arm.tip_link;
    let doc_pose = format!(
        "Tip pose of `{tip}` in the world frame: position `p` (m) and rotation `R` (world <- tip)."
    );
    let doc_j = format!(
        "Geometric Jacobian `J` (6×{n}) of the `{tip}` origin, world-aligned, rows `[v; ω]` (SPEC.md §1)."
    );
    let doc_jdot = format!(
        "`J̇` (6×{n}): time derivative of `J` along `q̇`, world-aligned (symbolic derivative of `jacobian`)."
    );
    let doc_jdqd = format!(
        "`J̇ q̇` (6): classical acceleration `[a; α]` of the `{tip}` origin at `q̈ = 0`, world frame (SPEC.md §1)."
    );
    let doc_tk = "Tip position, rotation, `J` and `J̇ q̇` in one pass (shared forward kinematics), as `tip_pose`, `jacobian` and `jacobian_dot_qd`.".to_string();
    let doc_d =
        format!("Joint-space inertia `D(q)` ({n}×{n}), composite-rigid-body algorithm (U eq. 2).");
    let doc_c = format!(
        "`C(q, q̇)` ({n}): Coriolis, centrifugal and gravity torques, `τ = D q̈ + C` (U eq. 2, SPEC.md §1); gravity {:?} m/s² (world frame).",
        pair.gravity
    );
    let doc_tau = format!(
        "Inverse dynamics `τ(q, q̇, q̈) = D q̈ + C` ({n}), recursive Newton–Euler in body frames; no contact wrench (add `Jᵀ f_c`, SPEC.md §1)."
    );
    let trig = |doc: &str| vec![doc.to_string(), TRIG_NOTE.to_string()];
    let sincos: (Vec<Expr>, Vec<Expr>) = (q_vars.sin.clone(), q_vars.cos.clone());
    let kernels = vec![
        Kernel { name: "tip_pose", doc: vec![doc_pose, joint_list.clone()], args: &arg_q, returns: vec![(Shape::Vector(3), e.tip_p.clone()), (Shape::Matrix(3, 3), e.tip_r.clone())] },
        Kernel { name: "jacobian", doc: vec![doc_j, "Revolute column: `[z_k × (p_tip − p_k); z_k]`; prismatic: `[z_k; 0]`.".into()], args: &arg_q, returns: vec![(Shape::Matrix(6, n), e.j_rows.clone())] },
        Kernel { name: "jacobian_dot", doc: vec![doc_jdot], args: &arg_qqd, returns: vec![(Shape::Matrix(6, n), jdot_rows)] },
        Kernel { name: "jacobian_dot_qd", doc: vec![doc_jdqd], args: &arg_qqd, returns: vec![(Shape::Vector(6), e.jdqd.clone())] },
        Kernel { name: "tip_kinematics", doc: vec![doc_tk.clone()], args: &arg_qqd, returns: vec![(Shape::Vector(3), e.tip_p), (Shape::Matrix(3, 3), e.tip_r), (Shape::Matrix(6, n), e.j_rows), (Shape::Vector(6), e.jdqd)] },
        Kernel { name: "mass_matrix", doc: vec![doc_d.clone()], args: &arg_q, returns: vec![(Shape::Matrix(n, n), e.d)] },
        Kernel { name: "bias", doc: vec![doc_c.clone()], args: &arg_qqd, returns: vec![(Shape::Vector(n), e.bias)] },
        Kernel { name: "inverse_dynamics", doc: vec![doc_tau.clone()], args: &arg_all, returns: vec![(Shape::Vector(n), e.tau)] },
        Kernel {
            name: "joint_trig",
            doc: vec!["`(sin q_k, cos q_k)` of every revolute joint (prismatic entries are unused: 0 and 1), for the `_trig` kernels.".into()],
            args: &arg_q,
            returns: vec![
                (Shape::Vector(n), arm.joints.iter().zip(&sincos.0).map(|(j, s)| if j.kind == JointKind::Revolute { *s } else { c(0.0) }).collect()),
                (Shape::Vector(n), arm.joints.iter().zip(&sincos.1).map(|(j, s)| if j.kind == JointKind::Revolute { *s } else { c(1.0) }).collect()),
            ],
        },
        Kernel { name: "tip_kinematics_trig", doc: trig(&doc_tk), args: &trig_qqd, returns: vec![(Shape::Vector(3), t.tip_p.clone()), (Shape::Matrix(3, 3), t.tip_r.clone()), (Shape::Matrix(6, n), t.j_rows.clone()), (Shape::Vector(6), t.jdqd.clone())] },
        Kernel { name: "mass_matrix_trig", doc: trig(&doc_d), args: &trig_q, returns: vec![(Shape::Matrix(n, n), t.d)] },
        Kernel { name: "bias_trig", doc: trig(&doc_c), args: &trig_qqd, returns: vec![(Shape::Vector(n), t.bias)] },
        Kernel { name: "inverse_dynamics_trig", doc: trig(&doc_tau), args: &trig_all, returns: vec![(Shape::Vector(n), t.tau)] },
    ];
    let mut fns = TokenStream::new();
    let mut ops = Vec::new();
    for k in &kernels {
        let (tokens, count) = emit(k);
        fns.extend(tokens);
        ops.push((k.name, count));
    }
    let module = arm_module(index);
    let model = arm_model(arm);
    let dof = Literal::usize_unsuffixed(n);
    let nn = Literal::usize_unsuffixed(n * n);
    let six_n = Literal::usize_unsuffixed(6 * n);
    let op_names = ops.iter().map(|(k, _)| *k);
    let op_totals = ops
        .iter()
        .map(|(_, o)| Literal::usize_unsuffixed(o.total()));
    let doc = format!(
        " Arm {} of the pair: `{}` → `{}` of `{}`, {n} joints.",
        index + 1,
        arm.base_link,
        arm.tip_link,
        arm.urdf
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    let module = quote! {
        #[doc = #doc]
        pub mod #module {
            /// Number of joints.
            pub const DOF: usize = #dof;
            /// The resolved chain these kernels were generated from.
            pub const MODEL: ::coopdyn_runtime::model::ArmModel = #model;
            /// Generator operation counts, `(kernel, total ops)`.
            pub const OP_COUNTS: &[(&str, usize)] = &[#((#op_names, #op_totals)),*];
            #fns

            /// This arm's kernels, typed (`coopdyn_runtime::arm::Arm`) and slice-based
            /// (`coopdyn_runtime::kernels::ArmKernels`).
            pub struct Kernels;

            impl ::coopdyn_runtime::arm::Arm<#dof> for Kernels {
                const MODEL: ::coopdyn_runtime::model::ArmModel = MODEL;
                #[inline]
                fn tip_pose(q: &[f64; #dof]) -> ([f64; 3], [[f64; 3]; 3]) {
                    tip_pose(q)
                }
                #[inline]
                fn jacobian(q: &[f64; #dof]) -> [[f64; #dof]; 6] {
                    jacobian(q)
                }
                #[inline]
                fn jacobian_dot(q: &[f64; #dof], qd: &[f64; #dof]) -> [[f64; #dof]; 6] {
                    jacobian_dot(q, qd)
                }
                #[inline]
                fn jacobian_dot_qd(q: &[f64; #dof], qd: &[f64; #dof]) -> [f64; 6] {
                    jacobian_dot_qd(q, qd)
                }
                #[inline]
                fn mass_matrix(q: &[f64; #dof]) -> [[f64; #dof]; #dof] {
                    mass_matrix(q)
                }
                #[inline]
                fn bias(q: &[f64; #dof], qd: &[f64; #dof]) -> [f64; #dof] {
                    bias(q, qd)
                }
                #[inline]
                fn inverse_dynamics(q: &[f64; #dof], qd: &[f64; #dof], qdd: &[f64; #dof]) -> [f64; #dof] {
                    inverse_dynamics(q, qd, qdd)
                }
                #[inline]
                fn tip_kinematics(q: &[f64; #dof], qd: &[f64; #dof]) -> ::coopdyn_runtime::arm::TipKinematics<#dof> {
                    let (p, rot, jacobian, jacobian_dot_qd) = tip_kinematics(q, qd);
                    ::coopdyn_runtime::arm::TipKinematics { p, rot, jacobian, jacobian_dot_qd }
                }
                #[inline]
                fn trig(q: &[f64; #dof]) -> ::coopdyn_runtime::arm::Trig<#dof> {
                    let (sin, cos) = joint_trig(q);
                    ::coopdyn_runtime::arm::Trig { sin, cos }
                }
                #[inline]
                fn tip_kinematics_trig(q: &[f64; #dof], t: &::coopdyn_runtime::arm::Trig<#dof>, qd: &[f64; #dof]) -> ::coopdyn_runtime::arm::TipKinematics<#dof> {
                    let (p, rot, jacobian, jacobian_dot_qd) = tip_kinematics_trig(q, &t.sin, &t.cos, qd);
                    ::coopdyn_runtime::arm::TipKinematics { p, rot, jacobian, jacobian_dot_qd }
                }
                #[inline]
                fn mass_matrix_trig(q: &[f64; #dof], t: &::coopdyn_runtime::arm::Trig<#dof>) -> [[f64; #dof]; #dof] {
                    mass_matrix_trig(q, &t.sin, &t.cos)
                }
                #[inline]
                fn bias_trig(q: &[f64; #dof], t: &::coopdyn_runtime::arm::Trig<#dof>, qd: &[f64; #dof]) -> [f64; #dof] {
                    bias_trig(q, &t.sin, &t.cos, qd)
                }
                #[inline]
                fn inverse_dynamics_trig(q: &[f64; #dof], t: &::coopdyn_runtime::arm::Trig<#dof>, qd: &[f64; #dof], qdd: &[f64; #dof]) -> [f64; #dof] {
                    inverse_dynamics_trig(q, &t.sin, &t.cos, qd, qdd)
                }
            }

            impl ::coopdyn_runtime::kernels::ArmKernels for Kernels {
                fn model(&self) -> &'static ::coopdyn_runtime::model::ArmModel {
                    &MODEL
                }
                fn tip_pose(&self, q: &[f64], p: &mut [f64], rot: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    let (tp, tr) = tip_pose(fixed::<#dof>("q", q)?);
                    *fixed_mut::<3>("p", p)? = tp;
                    *fixed_mut::<9>("rot", rot)? = [tr[0][0], tr[0][1], tr[0][2], tr[1][0], tr[1][1], tr[1][2], tr[2][0], tr[2][1], tr[2][2]];
                    Ok(())
                }
                fn jacobian(&self, q: &[f64], j: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    let m = jacobian(fixed::<#dof>("q", q)?);
                    let out = fixed_mut::<#six_n>("j", j)?;
                    for (o, x) in out.iter_mut().zip(m.iter().flatten()) {
                        *o = *x;
                    }
                    Ok(())
                }
                fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    *fixed_mut::<6>("out", out)? = jacobian_dot_qd(fixed::<#dof>("q", q)?, fixed::<#dof>("qd", qd)?);
                    Ok(())
                }
                fn mass_matrix(&self, q: &[f64], d: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    let m = mass_matrix(fixed::<#dof>("q", q)?);
                    let out = fixed_mut::<#nn>("d", d)?;
                    for (o, x) in out.iter_mut().zip(m.iter().flatten()) {
                        *o = *x;
                    }
                    Ok(())
                }
                fn bias(&self, q: &[f64], qd: &[f64], c: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    *fixed_mut::<#dof>("c", c)? = bias(fixed::<#dof>("q", q)?, fixed::<#dof>("qd", qd)?);
                    Ok(())
                }
                fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> Result<(), ::coopdyn_runtime::kernels::CallError> {
                    use ::coopdyn_runtime::kernels::{fixed, fixed_mut};
                    *fixed_mut::<#dof>("tau", tau)? = inverse_dynamics(fixed::<#dof>("q", q)?, fixed::<#dof>("qd", qd)?, fixed::<#dof>("qdd", qdd)?);
                    Ok(())
                }
                fn op_counts(&self) -> &'static [(&'static str, usize)] {
                    OP_COUNTS
                }
            }
        }
    };
    ArmCode { module, ops }
}
