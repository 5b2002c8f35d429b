//! The generated arm's trait implementations: `coopdyn_runtime::arm::Arm` (the typed kernels,
//! the mount step on a `TipKinematics` and, for an arm whose chain other arms share, the two-lane
//! forms) and `coopdyn_runtime::kernels::ArmKernels` (slice-based, length-checked), both
//! forwarding to the `armK` module's functions.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

/// `impl Arm<N> for Kernels` and `impl ArmKernels for Kernels` of an arm with `n` joints whose
/// chain module is `cm`; `(pose, jacobian, motion)` say which mount steps the arm has, `lanes`
/// whether its chain has the two-lane kernels, `dynamics` the root-dynamics module it shares with
/// arms of other chains and its root acceleration (`emit::root_dynamics`).
pub fn arm_impls(
    n: usize,
    cm: &Ident,
    (has_pose, has_jac, has_motion): (bool, bool, bool),
    lanes: bool,
    dynamics: Option<(Ident, [f64; 3])>,
) -> TokenStream {
    let dof = Literal::usize_unsuffixed(n);
    let nn = Literal::usize_unsuffixed(n * n);
    let six_n = Literal::usize_unsuffixed(6 * n);
    let identity = !(has_pose || has_jac || has_motion);
    // The same mount steps on a `TipKinematics` (`Arm::mount_tip_kinematics`).
    let mut mount_kin = TokenStream::new();
    if has_pose {
        mount_kin.extend(quote!(mount_pose(&mut kin.p, &mut kin.rot);));
    }
    if has_jac {
        mount_kin.extend(quote!(mount_jacobian(&mut kin.jacobian);));
    }
    if has_motion {
        mount_kin.extend(quote!(mount_motion(&mut kin.jacobian_dot_qd);));
    }
    if identity {
        mount_kin.extend(quote!(let _ = kin;));
    }
    // `Arm::inverse_dynamics_x2` forwarding to `call` (the chain's lanes or shared root dynamics).
    let id_x2 = |call: TokenStream| {
        quote! {
            #[inline(always)]
            fn inverse_dynamics_x2<B: ::coopdyn_runtime::arm::Arm<#dof>>(q: [&[f64; #dof]; 2], t: [&::coopdyn_runtime::arm::Trig<#dof>; 2], qd: [&[f64; #dof]; 2], qdd: [&[f64; #dof]; 2]) -> [[f64; #dof]; 2] {
                #call
            }
        }
    };
    let lane_fns = lanes.then(|| {
        let id = id_x2(quote!(::coopdyn_runtime::lanes::inverse_dynamics_x2::<Self, B, #dof>(q, t, qd, qdd, super::#cm::inverse_dynamics_trig_x2)));
        quote! {
            #[inline(always)]
            fn tip_kinematics_x2<B: ::coopdyn_runtime::arm::Arm<#dof>>(q: [&[f64; #dof]; 2], qd: [&[f64; #dof]; 2]) -> [(::coopdyn_runtime::arm::Trig<#dof>, ::coopdyn_runtime::arm::TipKinematics<#dof>); 2] {
                ::coopdyn_runtime::lanes::tip_kinematics_x2::<Self, B, #dof>(q, qd, super::#cm::tip_kinematics_trig_x2)
            }
            #id
        }
    });
    let dynamics_fns = dynamics.map(|(dm, root)| {
        let root = root.map(super::body::literal);
        let id = id_x2(quote!(::coopdyn_runtime::lanes::inverse_dynamics_root_x2::<Self, B, #dof>(q, t, qd, qdd, super::#dm::inverse_dynamics_root_trig_x2)));
        quote! {
            const DYNAMICS: u64 = super::#dm::DYNAMICS;
            const ROOT_ACCELERATION: [f64; 3] = [#(#root),*];
            #id
        }
    });
    quote! {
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
            #[inline(always)]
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
            #[inline(always)]
            fn inverse_dynamics_trig(q: &[f64; #dof], t: &::coopdyn_runtime::arm::Trig<#dof>, qd: &[f64; #dof], qdd: &[f64; #dof]) -> [f64; #dof] {
                inverse_dynamics_trig(q, &t.sin, &t.cos, qd, qdd)
            }
            const CHAIN: u64 = super::#cm::CHAIN;
            #[inline(always)]
            fn mount_tip_kinematics(kin: &mut ::coopdyn_runtime::arm::TipKinematics<#dof>) {
                #mount_kin
            }
            #lane_fns
            #dynamics_fns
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
}
