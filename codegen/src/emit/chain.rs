//! The kernel family of one distinct chain (SPEC.md §1), in the chain's own base frame
//! (`base_link`; the arm's mount is not applied) with gravity a literal in that frame: tip pose,
//! `J`, `J̇`, `J̇q̇`, `D`, `C`, inverse dynamics, the joint trigonometry and the `_trig` forms.
//!
//! Arms whose chain kernels come out as the same text (same joints, tip and base-frame gravity
//! `g_base = R_mountᵀ g`) share one `chainK` module; `emit::arm` gives each arm its world-frame
//! kernels on top of it (its mount applied to the kinematic outputs).

use super::ident::chain_module;
use super::kernel::{Kernel, Shape, Signature, emit, emit_with};
use crate::algo::{
    JointVars, SLOT_COS, SLOT_Q, SLOT_QD, SLOT_QDD, SLOT_SIN, crba, jacobian, kinematics, rnea,
};
use crate::model::{Arm, JointKind, Pose};
use crate::sym::{Expr, OpCount, Scope, c};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The kernels of one chain: the body of its module, and the text that decides which arms share
/// it.
pub struct ChainKernels {
    /// `DOF`, `OP_COUNTS` and the kernel functions.
    pub items: TokenStream,
    /// `items` as text: arms with the same key share one chain module (byte-identical kernels).
    pub key: String,
    /// Operation count of each kernel, in the order of [`KERNELS`].
    pub ops: Vec<(&'static str, OpCount)>,
    /// Gravity in the chain's base frame (m/s²), a literal of `bias` and `inverse_dynamics`.
    pub g_base: [f64; 3],
    /// The two-lane forms of the kernels the tick runs ([`LANE_KERNELS`]), emitted only in a
    /// chain that two or more arms use.
    pub lane_items: TokenStream,
}

/// The kernels the tick runs per arm that get a two-lane form `<name>_x2` in a chain shared by
/// several arms (`coopdyn_runtime::lanes`): `(kernel, lane form)`.
pub const LANE_KERNELS: [(&str, &str); 2] = [
    ("tip_kinematics_trig", "tip_kinematics_trig_x2"),
    ("inverse_dynamics_trig", "inverse_dynamics_trig_x2"),
];

/// The doc line of every two-lane kernel (after the scalar kernel's).
fn lane_note(scalar: &str) -> String {
    format!(
        "Two arms of this chain at once: lane `l` of every argument and result (`coopdyn_runtime::lanes::Lanes<2>`) is arm `l`'s, and each lane performs `{scalar}`'s operations in the same order (bit-identical to two calls; the operation count is per lane)."
    )
}

/// The kernels of a chain, in emission order; an arm's world-frame kernels have the same names.
pub const KERNELS: [&str; 13] = [
    "tip_pose",
    "jacobian",
    "jacobian_dot",
    "jacobian_dot_qd",
    "tip_kinematics",
    "mass_matrix",
    "bias",
    "inverse_dynamics",
    "joint_trig",
    "tip_kinematics_trig",
    "mass_matrix_trig",
    "bias_trig",
    "inverse_dynamics_trig",
];

fn flat_matrix(rows: &[Vec<Expr>]) -> Vec<Expr> {
    rows.iter().flat_map(|r| r.iter().copied()).collect()
}

/// `J` as rows (6×N) from its columns.
fn jacobian_rows(cols: &[[Expr; 6]]) -> Vec<Expr> {
    (0..6)
        .flat_map(|r| cols.iter().map(move |col| col[r]))
        .collect()
}

/// Every symbolic output of one chain at the joint variables `v`, in its base frame.
struct ChainExprs {
    tip_p: Vec<Expr>,
    tip_r: Vec<Expr>,
    j_rows: Vec<Expr>,
    jdqd: Vec<Expr>,
    d: Vec<Expr>,
    bias: Vec<Expr>,
    tau: Vec<Expr>,
}

fn chain_exprs(arm: &Arm, g_base: [f64; 3], v: &JointVars) -> ChainExprs {
    let n = arm.joints.len();
    let kin = kinematics::forward_from(arm, &Pose::IDENTITY, v);
    let zeros = vec![c(0.0); n];
    let j_rows = jacobian_rows(&jacobian::jacobian(arm, &kin));
    ChainExprs {
        tip_p: kin.tip_pos.0.to_vec(),
        tip_r: kin
            .tip_rot
            .0
            .iter()
            .flat_map(|r| r.iter().copied())
            .collect(),
        jdqd: jacobian::jacobian_dot_qd(arm, &kin, &v.qd).to_vec(),
        d: flat_matrix(&crba::mass_matrix(arm, &kin)),
        bias: rnea::inverse_dynamics(arm, &kin, g_base, &v.qd, &zeros),
        tau: rnea::inverse_dynamics(arm, &kin, g_base, &v.qd, &v.qdd),
        j_rows,
    }
}

/// The doc line every `_trig` kernel adds.
pub const TRIG_NOTE: &str = "Takes `sin_q`, `cos_q` from `joint_trig(q)` so one tick computes each joint's sine and cosine once.";

/// The base-frame kernels of `arm`'s chain, with `gravity` (world frame) turned into the base
/// frame by the arm's mount.
pub fn chain_kernels(arm: &Arm, gravity: [f64; 3]) -> ChainKernels {
    let n = arm.joints.len();
    let g_base = rnea::gravity_in_base(gravity, &arm.base_pose);
    let _scope = Scope::new();
    let e = chain_exprs(arm, g_base, &JointVars::new(n));
    let t = chain_exprs(arm, g_base, &JointVars::with_trig_inputs(n));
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
    let (base, tip) = (&arm.base_link, &arm.tip_link);
    let doc_pose = format!(
        "Tip pose of `{tip}` in the chain's base frame (`{base}`): position `p` (m) and rotation `R` ({base} <- tip): forward kinematics `T(q) = Π_k T_origin,k T_k(q_k) T_tip`, `T_k` the rotation about (translation along) joint k's axis."
    );
    let doc_j = format!(
        "Geometric Jacobian `J` (6×{n}) of the `{tip}` origin, rows `[v; ω]` in the axes of the base frame (`{base}`; SPEC.md §1)."
    );
    let doc_jdot = format!(
        "`J̇` (6×{n}): time derivative of `J` along `q̇`, base-frame axes (`{base}`): `J̇ = Σ_k (∂J/∂q_k) q̇_k`, the symbolic derivative of `jacobian`."
    );
    let doc_jdqd = format!(
        "`J̇ q̇` (6): classical acceleration `[a; α]` of the `{tip}` origin at `q̈ = 0`, base frame (`{base}`; SPEC.md §1)."
    );
    let doc_tk = "Tip position, rotation, `J` and `J̇ q̇` in one pass (shared forward kinematics), as `tip_pose`, `jacobian` and `jacobian_dot_qd`.".to_string();
    let doc_d =
        format!("Joint-space inertia `D(q)` ({n}×{n}), composite-rigid-body algorithm (U eq. 2).");
    let doc_c = format!(
        "`C(q, q̇)` ({n}): Coriolis, centrifugal and gravity torques, `τ = D q̈ + C` (U eq. 2, SPEC.md §1); gravity {g_base:?} m/s² in the base frame (`{base}`)."
    );
    let doc_tau = format!(
        "Inverse dynamics `τ(q, q̇, q̈) = D q̈ + C` ({n}), recursive Newton–Euler in body frames, gravity {g_base:?} m/s² in the base frame; no contact wrench (add `Jᵀ f_c`, SPEC.md §1)."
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
    debug_assert!(kernels.iter().map(|k| k.name).eq(KERNELS));
    let mut fns = TokenStream::new();
    let mut ops = Vec::new();
    for k in &kernels {
        let (tokens, count) = emit(k);
        fns.extend(tokens);
        ops.push((k.name, count));
    }
    let mut lane_items = TokenStream::new();
    for (scalar, lane_name) in LANE_KERNELS {
        let Some(k) = kernels.iter().find(|k| k.name == scalar) else {
            continue;
        };
        let mut doc = k.doc.clone();
        doc.push(lane_note(scalar));
        let lane = Kernel {
            name: lane_name,
            doc,
            args: k.args,
            returns: k.returns.clone(),
        };
        let sig = Signature {
            lanes: Some(2),
            ..Signature::default()
        };
        lane_items.extend(emit_with(&lane, &sig).0);
    }
    let dof = Literal::usize_unsuffixed(n);
    let op_names = ops.iter().map(|(k, _)| *k);
    let op_totals = ops
        .iter()
        .map(|(_, o)| Literal::usize_unsuffixed(o.total()));
    let items = quote! {
        /// Number of joints.
        pub const DOF: usize = #dof;
        /// Generator operation counts of these base-frame kernels, `(kernel, total ops)`.
        pub const OP_COUNTS: &[(&str, usize)] = &[#((#op_names, #op_totals)),*];
        #fns
    };
    ChainKernels {
        key: items.to_string(),
        items,
        ops,
        g_base,
        lane_items,
    }
}

fn file_name(arm: &Arm) -> String {
    arm.urdf
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// A chain used by `users` gets the two-lane kernels: it has two or more arms.
pub fn has_lanes(users: &[usize]) -> bool {
    users.len() >= 2
}

/// `pub mod chainK { .. }` for distinct chain `index` (0-based), used by the arms `users`
/// (0-based indices into `arms`, the first one the chain was made from).
pub fn chain_module_code(
    index: usize,
    chain: &ChainKernels,
    arms: &[Arm],
    users: &[usize],
) -> TokenStream {
    let first = &arms[users[0]];
    let n = first.joints.len();
    let who: Vec<String> = users
        .iter()
        .map(|&i| {
            let a = &arms[i];
            let same = a.base_link == first.base_link
                && a.tip_link == first.tip_link
                && file_name(a) == file_name(first);
            if same {
                format!("arm {}", i + 1)
            } else {
                format!(
                    "arm {} (`{}` → `{}` of `{}`)",
                    i + 1,
                    a.base_link,
                    a.tip_link,
                    file_name(a)
                )
            }
        })
        .collect();
    let who = match who.as_slice() {
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
        [] => String::new(),
    };
    let doc = [
        format!(
            " Chain {}: `{}` → `{}` of `{}`, {n} joints, used by {who}.",
            index + 1,
            first.base_link,
            first.tip_link,
            file_name(first)
        ),
        String::new(),
        format!(
            " Every kernel is in the chain's base frame (`{}`: the arm's mount not applied), gravity {:?} m/s² in that frame; an arm's module (`armK`) calls these and applies its mount (`base_pose`) to the kinematic outputs.",
            first.base_link, chain.g_base
        ),
    ];
    let module = chain_module(index);
    let items = &chain.items;
    let id = Literal::u64_suffixed(super::fnv1a(super::FNV_START, chain.key.as_bytes()));
    let lanes = if has_lanes(users) {
        chain.lane_items.clone()
    } else {
        TokenStream::new()
    };
    quote! {
        #(#[doc = #doc])*
        pub mod #module {
            /// This chain's identity (a hash of its kernels' text): the `Arm::CHAIN` of the arms
            /// using it, which tells the runtime which arms can share the two-lane kernels.
            pub const CHAIN: u64 = #id;
            #items
            #lanes
        }
    }
}
