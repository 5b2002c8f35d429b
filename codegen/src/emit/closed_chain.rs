//! The pair's object kernels (`algo/closed_chain.rs`): `object::kinematics` and
//! `object::wrenches`, straight-line code with the distribution kind, weights, object mass and
//! inertia and grasp offsets as literals, plugged into the runtime's lean tick through
//! `Pair::object_kinematics` / `object_wrenches`.

use super::kernel::{Kernel, Shape, emit};
use crate::algo::closed_chain::{
    WrenchArg, kinematics_slots, object_kinematics, object_wrenches, wrenches_slot,
};
use crate::model::{Distribution, Pair};
use crate::sym::{OpCount, Scope};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// `pub mod object { .. }` and the `Pair` methods that call it.
pub struct ObjectCode {
    pub module: TokenStream,
    pub pair_methods: TokenStream,
    pub ops: Vec<(&'static str, OpCount)>,
}

fn kind(d: &Distribution) -> String {
    match d {
        Distribution::MasterSlave => "master_slave".into(),
        Distribution::Weighted { c } => {
            let c: Vec<String> = c.iter().map(|x| x.to_string()).collect();
            format!("weighted c = [{}]", c.join(", "))
        }
        Distribution::Orthogonal => "orthogonal".into(),
        Distribution::NoSqueeze => "no_squeeze".into(),
    }
}

/// `(name, length, slot)` arguments with owned names.
struct Args(Vec<(String, usize, u16)>);

impl Args {
    fn borrowed(&self) -> Vec<(&str, usize, u16)> {
        self.0
            .iter()
            .map(|(n, l, s)| (n.as_str(), *l, *s))
            .collect()
    }
}

pub fn object_code(pair: &Pair) -> ObjectCode {
    let m = pair.task_dim();
    let n = pair.arms.len();
    let e = m * (n - 1);
    let _scope = Scope::new();
    let k = object_kinematics(pair);
    let w = object_wrenches(pair);
    let dist = format!(
        "Distribution `{}`, object {} kg, {n} arms; task coordinates {}.",
        kind(&pair.distribution),
        pair.object.mass,
        if pair.planar {
            "`[v_x, v_y, ω_z]`"
        } else {
            "`[v; ω]`"
        }
    );
    let mut kin_args = Args(Vec::new());
    for i in 0..n {
        let (p, rot, _) = kinematics_slots(i, n);
        kin_args.0.push((format!("tip{}_p", i + 1), 3, p));
        kin_args.0.push((format!("tip{}_rot", i + 1), 9, rot));
    }
    for i in 0..n {
        kin_args
            .0
            .push((format!("twist{}", i + 1), m, kinematics_slots(i, n).2));
    }
    let slot = |a: WrenchArg| wrenches_slot(a, n);
    let mut wr_args = Args(vec![("rot_o".into(), 9, slot(WrenchArg::RotO))]);
    for i in 0..n {
        wr_args
            .0
            .push((format!("r{}", i + 1), 3, slot(WrenchArg::R(i))));
    }
    wr_args.0.push(("nu_obj".into(), m, slot(WrenchArg::Nu)));
    wr_args.0.push(("xdd".into(), m, slot(WrenchArg::Xdd)));
    wr_args.0.push(("eps".into(), e, slot(WrenchArg::Eps)));
    for i in 0..n {
        wr_args
            .0
            .push((format!("jdqd{}", i + 1), m, slot(WrenchArg::Jdqd(i))));
    }
    let (kin_args_b, wr_args_b) = (kin_args.borrowed(), wr_args.borrowed());
    let mut kin_returns: Vec<(Shape, Vec<_>)> =
        k.r.iter().map(|r| (Shape::Vector(3), r.clone())).collect();
    kin_returns.push((Shape::Vector(3), k.p_o));
    kin_returns.push((Shape::Vector(9), k.rot_o));
    kin_returns.push((Shape::Vector(m), k.nu_obj));
    kin_returns.extend(k.a_qd.into_iter().map(|a| (Shape::Vector(m), a)));
    kin_returns.extend(k.closure_dp.into_iter().map(|d| (Shape::Vector(3), d)));
    kin_returns.extend(k.closure_rot.into_iter().map(|d| (Shape::Vector(3), d)));
    let mut wr_returns: Vec<(Shape, Vec<_>)> =
        w.acc.into_iter().map(|a| (Shape::Vector(m), a)).collect();
    wr_returns.extend(w.f.into_iter().map(|f| (Shape::Vector(m), f)));
    let kernels = [
        Kernel {
            name: "kinematics",
            doc: vec![
                "Object pose, twist and closure residuals from every tip (world frame; rotations row-major):".into(),
                "returns `(r_1 … r_N, p_o, R_o, ν_obj, (A q̇)_2 … (A q̇)_N, p_o2 − p_o … p_oN − p_o, vee(R_ok R_oᵀ − R_o R_okᵀ)/2 for k = 2 … N)`".into(),
                "with `r_i = R_i g_i`, `ν_obj = Φᵀ J q̇` (U eq. 36), `A q̇ = Ψᵀ J q̇` (eq. 38, block k pairs arm k with arm 1); SPEC.md §2–3, §5.".into(),
                dist.clone(),
            ],
            args: &kin_args_b,
            returns: kin_returns,
        },
        Kernel {
            name: "wrenches",
            doc: vec![
                "Per-arm task accelerations `J_i q̈_i = L_iᵀẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i` and contact wrenches".into(),
                "`f_ci = Φ_i Y + Σ_k Ψ_ik ε_k`, `Y = Λẍ + [−m g; ω × K_c ω]` (U eq. 4–5, 14; the inverse-dynamics form of SPEC.md §3, §5);".into(),
                "`eps` holds `ε`'s blocks k = 2 … N (arm k against arm 1); returns `(acc_1 … acc_N, f_c1 … f_cN)`, world frame, wrenches about the tips.".into(),
                dist,
            ],
            args: &wr_args_b,
            returns: wr_returns,
        },
    ];
    let mut fns = TokenStream::new();
    let mut ops = Vec::new();
    for kernel in &kernels {
        let (tokens, count) = emit(kernel);
        fns.extend(tokens);
        ops.push((kernel.name, count));
    }
    let module = quote! {
        /// The object side of this pair's tick (SPEC.md §2–3, §5), specialised: see `ClosedChain`.
        pub mod object {
            #fns
        }
    };
    ObjectCode {
        module,
        pair_methods: pair_methods(m, n),
        ops,
    }
}

/// The `Pair` trait methods calling the object kernels, for `n` arms and task dimension `m`.
fn pair_methods(m: usize, n: usize) -> TokenStream {
    let ml = Literal::usize_unsuffixed(m);
    let el = Literal::usize_unsuffixed(m * (n - 1));
    let na = Literal::usize_unsuffixed(n);
    let idx: Vec<Literal> = (0..n).map(Literal::usize_unsuffixed).collect();
    let rs: Vec<_> = (1..=n).map(|i| format_ident!("r{}", i)).collect();
    let aqs: Vec<_> = (2..=n).map(|i| format_ident!("a_qd{}", i)).collect();
    let dps: Vec<_> = (2..=n).map(|i| format_ident!("dp{}", i)).collect();
    let drs: Vec<_> = (2..=n).map(|i| format_ident!("dr{}", i)).collect();
    let accs: Vec<_> = (1..=n).map(|i| format_ident!("acc{}", i)).collect();
    let fs: Vec<_> = (1..=n).map(|i| format_ident!("f{}", i)).collect();
    quote! {
        #[inline]
        fn object_kinematics(t: &::coopdyn_runtime::closed_chain::TipStates<'_, #ml, #na>) -> ::coopdyn_runtime::closed_chain::ObjectKinematics<#ml, #na> {
            let task = |v: &::nalgebra::SVector<f64, #ml>| -> [f64; #ml] { v.data.0[0] };
            let flat = |r: &[[f64; 3]; 3]| [r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]];
            let (#(#rs,)* p_o, rot_o, nu_obj, #(#aqs,)* #(#dps,)* #(#drs,)*) =
                object::kinematics(#(&t[#idx].p, &flat(&t[#idx].rot),)* #(&task(&t[#idx].twist)),*);
            let zero = ::nalgebra::SVector::<f64, #ml>::zeros();
            ::coopdyn_runtime::closed_chain::ObjectKinematics {
                r: [#(#rs),*],
                p_o,
                rot_o: [[rot_o[0], rot_o[1], rot_o[2]], [rot_o[3], rot_o[4], rot_o[5]], [rot_o[6], rot_o[7], rot_o[8]]],
                nu_obj: ::nalgebra::SVector::from(nu_obj),
                a_qd: [zero, #(::nalgebra::SVector::from(#aqs)),*],
                closure_dp: [[0.0; 3], #(#dps),*],
                closure_rot: [[0.0; 3], #(#drs),*],
            }
        }
        #[inline]
        fn object_wrenches(
            k: &::coopdyn_runtime::closed_chain::ObjectKinematics<#ml, #na>,
            xdd: &::nalgebra::SVector<f64, #ml>,
            eps: &[f64],
            jdqd: [&::nalgebra::SVector<f64, #ml>; #na],
        ) -> ::coopdyn_runtime::closed_chain::ObjectWrenches<#ml, #na> {
            let task = |v: &::nalgebra::SVector<f64, #ml>| -> [f64; #ml] { v.data.0[0] };
            let eps: [f64; #el] = ::coopdyn_runtime::closed_chain::flat::segment(eps, 0);
            let r = &k.rot_o;
            let rot_o = [r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]];
            let (#(#accs,)* #(#fs),*) = object::wrenches(
                &rot_o, #(&k.r[#idx],)* &task(&k.nu_obj), &task(xdd), &eps, #(&task(jdqd[#idx])),*
            );
            ::coopdyn_runtime::closed_chain::ObjectWrenches {
                acc: [#(::nalgebra::SVector::from(#accs)),*],
                f: [#(::nalgebra::SVector::from(#fs)),*],
            }
        }
    }
}
