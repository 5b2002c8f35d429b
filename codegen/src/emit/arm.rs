//! The per-arm modules (SPEC.md §1) on top of the distinct chains (`emit::chain`): one `chainK`
//! module per distinct chain (base-frame kernels, emitted once however many arms use it), then per
//! arm a thin `armK` with the world-frame kernels (tip pose, `J`, `J̇`, `J̇q̇`, `D`, `C`, inverse
//! dynamics and the `_trig` forms), the arm's `MODEL` constant and its `Arm` / `ArmKernels`
//! implementations.
//!
//! An arm's kinematic kernels call its chain's kernel and then the arm's mount step on the result,
//! in place (`mount_pose`, `mount_jacobian`, `mount_motion`: straight-line code with the
//! `base_pose` numbers as literals, emitted only where the mount changes something); `D`, `C`
//! and `τ` are joint-space quantities, the same in every frame, and forward to the chain's.

use super::chain::{ChainKernels, KERNELS, TRIG_NOTE, chain_kernels, chain_module_code, has_lanes};
use super::data::arm_model;
use super::ident::{arm_module, chain_module, ident};
use super::kernel::{Kernel, Shape, Signature, emit_with};
use super::root_dynamics::{dynamics_module, shared_root_dynamics};
use crate::algo::mount as algo_mount;
use crate::model::{Arm, Pair};
use crate::sym::{Expr, M3, OpCount, Scope, V3, input};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

/// The chain modules and arm modules of a pair, and the operation count of each arm's world-frame
/// kernels `(arm, kernel, count)` (mount step included).
pub struct ArmsCode {
    pub module: TokenStream,
    pub ops: Vec<(usize, &'static str, OpCount)>,
    /// The arms (0-based) that run two at a time in their chain's two-lane kernels, in order of
    /// the pair's first arm (see `lane_pairs` below).
    pub lane_pairs: Vec<(usize, usize)>,
}

/// Arms paired for the two-lane kernels: each arm, in order, with the next arm not yet paired in
/// the same lane group (`group[i]`: arm `i`'s chain, or its root dynamics, when those have
/// lanes; `None`: the arm runs alone).
fn lane_pairs(group: &[Option<usize>]) -> Vec<(usize, usize)> {
    let mut taken = vec![false; group.len()];
    let mut pairs = Vec::new();
    for i in 0..group.len() {
        if taken[i] || group[i].is_none() {
            continue;
        }
        if let Some(j) = (i + 1..group.len()).find(|&j| !taken[j] && group[j] == group[i]) {
            taken[i] = true;
            taken[j] = true;
            pairs.push((i, j));
        }
    }
    pairs
}

/// Emits `chain1…` (distinct chains, in order of first use), `dynamics1…` (the root dynamics of
/// arms whose chains differ, shared by two or more of them) and `arm1…` for every arm of `pair`.
pub fn arms_code(pair: &Pair) -> ArmsCode {
    // (kernels, arms using them), and the chain of each arm.
    let mut chains: Vec<(ChainKernels, Vec<usize>)> = Vec::new();
    let mut arm_chain = Vec::with_capacity(pair.arms.len());
    for (i, arm) in pair.arms.iter().enumerate() {
        let k = chain_kernels(arm, pair.gravity);
        match chains.iter().position(|(c, _)| c.key == k.key) {
            Some(c) => {
                chains[c].1.push(i);
                arm_chain.push(c);
            }
            None => {
                arm_chain.push(chains.len());
                chains.push((k, vec![i]));
            }
        }
    }
    let mut module = TokenStream::new();
    for (c, (kernels, users)) in chains.iter().enumerate() {
        module.extend(chain_module_code(c, kernels, &pair.arms, users));
    }
    let alone: Vec<bool> = arm_chain
        .iter()
        .map(|&c| !has_lanes(&chains[c].1))
        .collect();
    let (dynamics_modules, arm_dynamics) = shared_root_dynamics(pair, &alone);
    module.extend(dynamics_modules);
    let mut ops = Vec::new();
    let mut group = Vec::with_capacity(pair.arms.len());
    for (i, &c) in arm_chain.iter().enumerate() {
        let lanes = has_lanes(&chains[c].1);
        let dynamics = arm_dynamics[i];
        let code = arm_module_code(pair, i, c, &chains[c].0, lanes, dynamics);
        module.extend(code.module);
        ops.extend(code.ops.into_iter().map(|(k, o)| (i, k, o)));
        group.push(match (lanes, dynamics) {
            (true, _) => Some(c),
            (false, Some((k, _))) => Some(chains.len() + k),
            (false, None) => None,
        });
    }
    ArmsCode {
        module,
        ops,
        lane_pairs: lane_pairs(&group),
    }
}

/// One mount-step kernel: its name and operation count.
#[derive(Clone, Copy)]
struct Step {
    name: &'static str,
    ops: OpCount,
}

/// An arm's mount steps (`None`: that step is the identity and is not emitted).
struct Mount {
    pose: Option<Step>,
    jacobian: Option<Step>,
    motion: Option<Step>,
    fns: TokenStream,
}

fn v3_input(slot: u16, offset: usize) -> V3 {
    V3(core::array::from_fn(|k| input(slot, offset + k)))
}

/// The mount steps of arm `index` (`world <- base_link` = `base_pose`, literals): structural
/// zeros and ones of the rotation fold away, so a translation costs its additions, a yaw of π
/// sign changes, and a step that changes nothing is not emitted.
fn mount_code(arm: &Arm, index: usize) -> Mount {
    let n = arm.joints.len();
    let _scope = Scope::new();
    let mount = &arm.base_pose;
    let base = &arm.base_link;
    let what = format!(
        "`R` = {:?}, `t` = {:?}: the rotation and translation of this arm's `base_pose` (world <- `{base}`), as literals.",
        mount.rot, mount.xyz
    );
    let mut fns = TokenStream::new();
    let mut step = |k: Kernel, sig: Signature, identity: bool| -> Option<Step> {
        if identity {
            return None;
        }
        let (tokens, ops) = emit_with(&k, &sig);
        fns.extend(tokens);
        Some(Step { name: k.name, ops })
    };
    let arm_no = index + 1;

    // The arguments are the base-frame values, rewritten in place (`algo::mount`).
    let p_b = v3_input(0, 0);
    let r_b = M3(core::array::from_fn(|i| {
        core::array::from_fn(|j| input(1, 3 * i + j))
    }));
    let (p, r) = algo_mount::pose(mount, &p_b, &r_b);
    let pose_args = [("p", 3, 0), ("rot", 9, 1)];
    let pose = step(
        Kernel {
            name: "mount_pose",
            doc: vec![
                format!(
                    "Mount step of arm {arm_no}, in place: a tip pose `(p, rot)` from the chain's base frame (`{base}`) to the world frame, `p ← R p + t`, `rot ← R rot` (SPEC.md §1)."
                ),
                what.clone(),
            ],
            args: &pose_args,
            returns: vec![
                (Shape::Vector(3), p.0.to_vec()),
                (Shape::Matrix(3, 3), r.0.iter().flatten().copied().collect()),
            ],
        },
        Signature {
            matrix_args: &[(1, 3, 3)],
            inline: true,
            in_place: true,
            lanes: None,
        },
        p == p_b && r == r_b,
    );

    let j_b: Vec<Expr> = (0..6 * n).map(|k| input(0, k)).collect();
    let j_w = algo_mount::rows(mount, &j_b, n);
    let j_args = [("j", 6 * n, 0)];
    let jacobian = step(
        Kernel {
            name: "mount_jacobian",
            doc: vec![
                format!(
                    "Mount step of arm {arm_no}, in place: a base-frame `J` or `J̇` (6×{n}, rows `[v; ω]`) to world-aligned rows, `j ← blockdiag(R, R) j` (SPEC.md §1; the mount is fixed, so `J̇_w = blockdiag(R, R) J̇_b` too)."
                ),
                what.clone(),
            ],
            args: &j_args,
            returns: vec![(Shape::Matrix(6, n), j_w.clone())],
        },
        Signature {
            matrix_args: &[(0, 6, n)],
            inline: true,
            in_place: true,
            lanes: None,
        },
        j_w == j_b,
    );

    let a_b: [Expr; 6] = core::array::from_fn(|k| input(0, k));
    let a_w = algo_mount::motion(mount, &a_b);
    let motion_args = [("a", 6, 0)];
    let motion = step(
        Kernel {
            name: "mount_motion",
            doc: vec![
                format!(
                    "Mount step of arm {arm_no}, in place: a base-frame classical acceleration `J̇ q̇ = [a; α]` to world axes, `a ← [R a; R α]` (SPEC.md §1; the base does not move, so there is no transport term)."
                ),
                what,
            ],
            args: &motion_args,
            returns: vec![(Shape::Vector(6), a_w.to_vec())],
        },
        Signature {
            matrix_args: &[],
            inline: true,
            in_place: true,
            lanes: None,
        },
        a_w == a_b,
    );
    Mount {
        pose,
        jacobian,
        motion,
        fns,
    }
}

/// The emitted module of one arm and the operation count of each world-frame kernel.
struct ArmCode {
    module: TokenStream,
    ops: Vec<(&'static str, OpCount)>,
}

/// One world-frame kernel: its doc (the operation count appended) and its function.
struct Wrapper {
    name: &'static str,
    doc: Vec<String>,
    params: TokenStream,
    ret: TokenStream,
    body: TokenStream,
    /// The mount steps it applies.
    steps: Vec<Step>,
}

/// Emits `armK` for arm `index` of `pair`, whose chain is `chain_index` with kernels `chain`
/// (and its two-lane kernels when `lanes`).
fn arm_module_code(
    pair: &Pair,
    index: usize,
    chain_index: usize,
    chain: &ChainKernels,
    lanes: bool,
    dynamics: Option<(usize, [f64; 3])>,
) -> ArmCode {
    let arm: &Arm = &pair.arms[index];
    let n = arm.joints.len();
    let mount = mount_code(arm, index);
    let cm: Ident = chain_module(chain_index);
    let cname = cm.to_string();
    let dof = Literal::usize_unsuffixed(n);
    let tip = &arm.tip_link;
    let names: Vec<&str> = arm.joints.iter().map(|j| j.name.as_str()).collect();
    let joint_list = format!("Joints (argument order): {}.", names.join(", "));

    // How the chain's outputs are taken to the world frame: the mount steps rewrite them where
    // they lie (the call's result), and a step that is the identity is not called.
    let (has_pose, has_jac, has_motion) = (
        mount.pose.is_some(),
        mount.jacobian.is_some(),
        mount.motion.is_some(),
    );
    let pose_steps: Vec<Step> = mount.pose.into_iter().collect();
    let jac_steps: Vec<Step> = mount.jacobian.into_iter().collect();
    let motion_steps: Vec<Step> = mount.motion.into_iter().collect();
    let tk_steps: Vec<Step> = [mount.pose, mount.jacobian, mount.motion]
        .into_iter()
        .flatten()
        .collect();
    let identity = tk_steps.is_empty();
    // `let mut x = call; mount_x(&mut x); x`, or the call.
    let single = |call: TokenStream, step: bool, f: &str| {
        if !step {
            return call;
        }
        let f = ident(f);
        quote! {
            let mut out = #call;
            #f(&mut out);
            out
        }
    };
    let tip_kinematics_body = |call: TokenStream| {
        if identity {
            return call;
        }
        let mut steps = TokenStream::new();
        if has_pose {
            steps.extend(quote!(mount_pose(&mut p, &mut rot);));
        }
        if has_jac {
            steps.extend(quote!(mount_jacobian(&mut j);));
        }
        if has_motion {
            steps.extend(quote!(mount_motion(&mut a);));
        }
        let m = |on: bool| if on { quote!(mut) } else { quote!() };
        let (mp, mj, ma) = (m(has_pose), m(has_jac), m(has_motion));
        quote! {
            let (#mp p, #mp rot, #mj j, #ma a) = #call;
            #steps
            (p, rot, j, a)
        }
    };
    let tip_pose_body = if has_pose {
        quote! {
            let (mut p, mut rot) = super::#cm::tip_pose(q);
            mount_pose(&mut p, &mut rot);
            (p, rot)
        }
    } else {
        quote!(super::#cm::tip_pose(q))
    };
    let jac = |call: TokenStream| single(call, has_jac, "mount_jacobian");
    let motion = |call: TokenStream| single(call, has_motion, "mount_motion");

    let q = quote!(q: &[f64; #dof]);
    let qd = quote!(qd: &[f64; #dof]);
    let qdd = quote!(qdd: &[f64; #dof]);
    let sc = quote!(sin_q: &[f64; #dof], cos_q: &[f64; #dof]);
    let tk_ret = quote!(([f64; 3], [[f64; 3]; 3], [[f64; #dof]; 6], [f64; 6]));
    let mat = quote!([[f64; #dof]; #dof]);
    let vec_n = quote!([f64; #dof]);
    let world = |what: String| {
        if identity {
            format!(
                "{what} This arm's mount is the identity: `{cname}`'s base frame is the world frame."
            )
        } else {
            what
        }
    };
    let via = |kernel: &str, steps: &[Step]| -> String {
        if steps.is_empty() && !identity {
            format!(
                "Computed by `{cname}::{kernel}`: this arm's mount does not rotate, so the base frame's axes are the world's."
            )
        } else if steps.is_empty() {
            format!("Computed by `{cname}::{kernel}`.")
        } else {
            let s: Vec<String> = steps.iter().map(|s| format!("`{}`", s.name)).collect();
            format!(
                "Computed by `{cname}::{kernel}` (the chain's base frame), then {} (this arm's mount).",
                s.join(", ")
            )
        }
    };
    let joint_space = |kernel: &str| {
        format!("Joint space, the same in every frame: forwards to `{cname}::{kernel}`.")
    };
    let doc_pose = world(format!(
        "Tip pose of `{tip}` in the world frame: position `p` (m) and rotation `R` (world <- tip): `T = T_mount T_chain(q)`, the mount being the arm's `base_pose`."
    ));
    let doc_j = world(format!(
        "Geometric Jacobian `J` (6×{n}) of the `{tip}` origin, world-aligned, rows `[v; ω]` (SPEC.md §1)."
    ));
    let doc_jdot = world(format!(
        "`J̇` (6×{n}): time derivative of `J` along `q̇`, world-aligned: `J̇ = Σ_k (∂J/∂q_k) q̇_k`."
    ));
    let doc_jdqd = world(format!(
        "`J̇ q̇` (6): classical acceleration `[a; α]` of the `{tip}` origin at `q̈ = 0`, world frame (SPEC.md §1)."
    ));
    let doc_tk = world("Tip position, rotation, `J` and `J̇ q̇` in the world frame in one pass (shared forward kinematics), as `tip_pose`, `jacobian` and `jacobian_dot_qd`.".to_string());
    let doc_d =
        format!("Joint-space inertia `D(q)` ({n}×{n}), composite-rigid-body algorithm (U eq. 2).");
    let doc_c = format!(
        "`C(q, q̇)` ({n}): Coriolis, centrifugal and gravity torques, `τ = D q̈ + C` (U eq. 2, SPEC.md §1); gravity {:?} m/s² (world frame; {:?} in the base frame).",
        pair.gravity, chain.g_base
    );
    let doc_tau = format!(
        "Inverse dynamics `τ(q, q̇, q̈) = D q̈ + C` ({n}), recursive Newton–Euler in body frames; no contact wrench (add `Jᵀ f_c`, SPEC.md §1)."
    );
    let doc_trig = "`(sin q_k, cos q_k)` of every revolute joint (prismatic entries are unused: 0 and 1), for the `_trig` kernels.".to_string();
    let trig = |doc: &str| [doc.to_string(), TRIG_NOTE.to_string()];
    let wrappers = vec![
        Wrapper {
            name: "tip_pose",
            doc: vec![doc_pose, joint_list, via("tip_pose", &pose_steps)],
            params: quote!(#q),
            ret: quote!(([f64; 3], [[f64; 3]; 3])),
            body: tip_pose_body,
            steps: pose_steps.clone(),
        },
        Wrapper {
            name: "jacobian",
            doc: vec![doc_j, via("jacobian", &jac_steps)],
            params: quote!(#q),
            ret: quote!([[f64; #dof]; 6]),
            body: jac(quote!(super::#cm::jacobian(q))),
            steps: jac_steps.clone(),
        },
        Wrapper {
            name: "jacobian_dot",
            doc: vec![doc_jdot, via("jacobian_dot", &jac_steps)],
            params: quote!(#q, #qd),
            ret: quote!([[f64; #dof]; 6]),
            body: jac(quote!(super::#cm::jacobian_dot(q, qd))),
            steps: jac_steps,
        },
        Wrapper {
            name: "jacobian_dot_qd",
            doc: vec![doc_jdqd, via("jacobian_dot_qd", &motion_steps)],
            params: quote!(#q, #qd),
            ret: quote!([f64; 6]),
            body: motion(quote!(super::#cm::jacobian_dot_qd(q, qd))),
            steps: motion_steps,
        },
        Wrapper {
            name: "tip_kinematics",
            doc: vec![doc_tk.clone(), via("tip_kinematics", &tk_steps)],
            params: quote!(#q, #qd),
            ret: tk_ret.clone(),
            body: tip_kinematics_body(quote!(super::#cm::tip_kinematics(q, qd))),
            steps: tk_steps.clone(),
        },
        Wrapper {
            name: "mass_matrix",
            doc: vec![doc_d.clone(), joint_space("mass_matrix")],
            params: quote!(#q),
            ret: mat.clone(),
            body: quote!(super::#cm::mass_matrix(q)),
            steps: vec![],
        },
        Wrapper {
            name: "bias",
            doc: vec![doc_c.clone(), joint_space("bias")],
            params: quote!(#q, #qd),
            ret: vec_n.clone(),
            body: quote!(super::#cm::bias(q, qd)),
            steps: vec![],
        },
        Wrapper {
            name: "inverse_dynamics",
            doc: vec![doc_tau.clone(), joint_space("inverse_dynamics")],
            params: quote!(#q, #qd, #qdd),
            ret: vec_n.clone(),
            body: quote!(super::#cm::inverse_dynamics(q, qd, qdd)),
            steps: vec![],
        },
        Wrapper {
            name: "joint_trig",
            doc: vec![doc_trig, format!("Forwards to `{cname}::joint_trig`.")],
            params: quote!(#q),
            ret: quote!(([f64; #dof], [f64; #dof])),
            body: quote!(super::#cm::joint_trig(q)),
            steps: vec![],
        },
        Wrapper {
            name: "tip_kinematics_trig",
            doc: [
                trig(&doc_tk).to_vec(),
                vec![via("tip_kinematics_trig", &tk_steps)],
            ]
            .concat(),
            params: quote!(#q, #sc, #qd),
            ret: tk_ret,
            body: tip_kinematics_body(quote!(super::#cm::tip_kinematics_trig(q, sin_q, cos_q, qd))),
            steps: tk_steps,
        },
        Wrapper {
            name: "mass_matrix_trig",
            doc: [trig(&doc_d).to_vec(), vec![joint_space("mass_matrix_trig")]].concat(),
            params: quote!(#q, #sc),
            ret: mat,
            body: quote!(super::#cm::mass_matrix_trig(q, sin_q, cos_q)),
            steps: vec![],
        },
        Wrapper {
            name: "bias_trig",
            doc: [trig(&doc_c).to_vec(), vec![joint_space("bias_trig")]].concat(),
            params: quote!(#q, #sc, #qd),
            ret: vec_n.clone(),
            body: quote!(super::#cm::bias_trig(q, sin_q, cos_q, qd)),
            steps: vec![],
        },
        Wrapper {
            name: "inverse_dynamics_trig",
            doc: [
                trig(&doc_tau).to_vec(),
                vec![joint_space("inverse_dynamics_trig")],
            ]
            .concat(),
            params: quote!(#q, #sc, #qd, #qdd),
            ret: vec_n,
            body: quote!(super::#cm::inverse_dynamics_trig(q, sin_q, cos_q, qd, qdd)),
            steps: vec![],
        },
    ];
    debug_assert!(wrappers.iter().map(|w| w.name).eq(KERNELS));
    let mut fns = TokenStream::new();
    let mut ops = Vec::new();
    for (w, &(chain_name, chain_ops)) in wrappers.iter().zip(&chain.ops) {
        debug_assert_eq!(w.name, chain_name);
        let total = w.steps.iter().fold(chain_ops, |acc, s| acc + s.ops);
        let mut parts = vec![format!("`{cname}::{chain_name}` {}", chain_ops.total())];
        parts.extend(
            w.steps
                .iter()
                .map(|s| format!("`{}` {}", s.name, s.ops.total())),
        );
        let mut doc = w.doc.clone();
        doc.push(String::new());
        doc.push(format!("Operation count: {total}; {}.", parts.join(" + ")));
        let doc = doc.iter().map(|l| format!(" {l}"));
        let (name, params, ret, body) = (ident(w.name), &w.params, &w.ret, &w.body);
        fns.extend(quote! {
            #(#[doc = #doc])*
            #[inline]
            pub fn #name(#params) -> #ret {
                #body
            }
        });
        ops.push((w.name, total));
    }
    let mount_fns = mount.fns;
    let floating = pair
        .base
        .as_ref()
        .map(|_| super::floating::floating_code(arm, index));
    if let Some(f) = &floating {
        ops.extend(f.ops.iter().copied());
    }
    let floating = floating.map(|f| f.items);
    let module = arm_module(index);
    let model = arm_model(arm);
    let op_names = ops.iter().map(|(k, _)| *k);
    let op_totals = ops
        .iter()
        .map(|(_, o)| Literal::usize_unsuffixed(o.total()));
    let doc = [
        format!(
            " Arm {} of the pair: `{}` → `{}` of `{}`, {n} joints.",
            index + 1,
            arm.base_link,
            arm.tip_link,
            arm.urdf
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        ),
        String::new(),
        if identity {
            format!(" World-frame kernels: `{cname}`'s (its mount, `base_pose`, is the identity).")
        } else {
            format!(
                " World-frame kernels: `{cname}`'s base-frame kernels, then this arm's mount (`base_pose`, world <- `{}`) applied to the kinematic outputs by the `mount_*` steps.",
                arm.base_link
            )
        },
    ];
    let on_base = pair.base.as_ref().map(|_| {
        " On a moving base (`[base]`) \"world\" in these kernels is the base body frame (the base at the identity pose, at rest, gravity as there); `floating_inverse_dynamics_trig` and `base_coupling_trig` take the base's motion, and the runtime's moving-base layer applies the base pose and twist.".to_string()
    });
    let doc: Vec<String> = doc
        .into_iter()
        .chain(on_base.into_iter().flat_map(|d| [String::new(), d]))
        .collect();
    let impls = super::arm_impls::arm_impls(
        n,
        &cm,
        (has_pose, has_jac, has_motion),
        lanes,
        dynamics.map(|(k, root)| (dynamics_module(k), root)),
    );
    let module = quote! {
        #(#[doc = #doc])*
        pub mod #module {
            /// Number of joints.
            pub const DOF: usize = #dof;
            /// The resolved chain these kernels were generated from, with this arm's mount.
            pub const MODEL: ::coopdyn_runtime::model::ArmModel = #model;
            /// Generator operation counts of the world-frame kernels, `(kernel, total ops)` (the
            /// chain's kernel plus the mount step).
            pub const OP_COUNTS: &[(&str, usize)] = &[#((#op_names, #op_totals)),*];
            #fns
            #mount_fns
            #floating

            /// This arm's kernels, typed (`coopdyn_runtime::arm::Arm`) and slice-based
            /// (`coopdyn_runtime::kernels::ArmKernels`).
            pub struct Kernels;

            #impls
        }
    };
    ArmCode { module, ops }
}
