//! The two-lane inverse dynamics of a chain from its first joint on, with the root's acceleration
//! an input: arms whose chains differ only in where their first joint sits on the base link (and so
//! in the direction gravity has there) share it. dual_panda's two Pandas start on the torso with
//! first-joint origins rolled by ±45°: their `chainK` modules differ (the origin and gravity are
//! literals there), their dynamics from joint 1 on do not.
//!
//! With the root at rest (`ω = ω̇ = 0`) every point of it has the same acceleration, so leaving
//! out the first joint's origin `(R₀, t₀)` changes only the frame the root's acceleration is given
//! in: `a₀ = R₀ᵀ(−g_base)`, a constant of each arm (`Arm::ROOT_ACCELERATION`). The torques are
//! those of the chain's `inverse_dynamics_trig` to rounding (a different order of the same
//! operations; tested).

use super::kernel::{Kernel, Shape, Signature, emit_with};
use crate::algo::{JointVars, SLOT_COS, SLOT_Q, SLOT_QD, SLOT_QDD, SLOT_SIN, kinematics, rnea};
use crate::model::{Arm, Pair, Pose};
use crate::sym::{Scope, V3, input};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// Argument slot of the root acceleration `root` (3).
const SLOT_ROOT: u16 = 5;

/// One arm's root dynamics: the lane kernel and the arm's root acceleration.
struct RootDynamics {
    /// The kernel's text without its documentation: arms with the same key share it.
    pub key: String,
    /// The kernel, documented.
    pub items: TokenStream,
    /// `R₀ᵀ(−g_base)`: the acceleration of the first joint's origin frame minus gravity, in its
    /// axes (m/s²).
    pub root_acceleration: [f64; 3],
}

/// `dynamicsK` (1-based) for distinct root dynamics `i` (0-based).
pub fn dynamics_module(i: usize) -> Ident {
    Ident::new(&format!("dynamics{}", i + 1), Span::call_site())
}

/// The root dynamics of `arm` (at least one joint) under `gravity` (world frame).
fn root_dynamics(arm: &Arm, gravity: [f64; 3]) -> RootDynamics {
    let n = arm.joints.len();
    let g_base = rnea::gravity_in_base(gravity, &arm.base_pose);
    let r0 = arm.joints[0].origin.rot;
    let root_acceleration = core::array::from_fn(|j| {
        let a = -(r0[0][j] * g_base[0] + r0[1][j] * g_base[1] + r0[2][j] * g_base[2]);
        if a == 0.0 { 0.0 } else { a } // no -0.0 in the literals
    });
    let mut from_first = arm.clone();
    from_first.joints[0].origin = Pose::IDENTITY;
    let _scope = Scope::new();
    let v = JointVars::with_trig_inputs(n);
    let kin = kinematics::forward_from(&from_first, &Pose::IDENTITY, &v);
    let root = rnea::RootMotion {
        w: V3::zero(),
        wd: V3::zero(),
        a: V3(core::array::from_fn(|i| input(SLOT_ROOT, i))),
    };
    let tau = rnea::newton_euler(&from_first, &kin, &root, &v.qd, &v.qdd).0;
    let args = [
        ("q", n, SLOT_Q),
        ("sin_q", n, SLOT_SIN),
        ("cos_q", n, SLOT_COS),
        ("qd", n, SLOT_QD),
        ("qdd", n, SLOT_QDD),
        ("root", 3, SLOT_ROOT),
    ];
    let sig = Signature {
        lanes: Some(2),
        ..Signature::default()
    };
    let first = &arm.joints[0].name;
    let kernel = |doc: Vec<String>| Kernel {
        name: "inverse_dynamics_root_trig_x2",
        doc,
        args: &args,
        returns: vec![(Shape::Vector(n), tau.clone())],
    };
    let doc = vec![
        format!(
            "Inverse dynamics `τ(q, q̇, q̈)` ({n}) of two arms in lanes, recursive Newton–Euler from the first joint on: the first joint's origin on the base link (`{first}`'s) left out, the root at rest with acceleration `root` (3: `Arm::ROOT_ACCELERATION`, gravity's opposite in the axes of that origin). The chain's `inverse_dynamics_trig` to rounding; no contact wrench (add `Jᵀ f_c`, SPEC.md §1)."
        ),
        super::chain::TRIG_NOTE.to_string(),
    ];
    RootDynamics {
        key: emit_with(&kernel(Vec::new()), &sig).0.to_string(),
        items: emit_with(&kernel(doc), &sig).0,
        root_acceleration,
    }
}

/// The root dynamics of `pair`'s arms that are alone in their chain (`alone[i]`), on a fixed base
/// (a moving base's tick runs the floating kernels instead): the `dynamicsK` modules of those two
/// or more arms share (numbered in order of first use), and per arm the module it uses with its
/// root acceleration (`None`: it shares none).
pub fn shared_root_dynamics(
    pair: &Pair,
    alone: &[bool],
) -> (TokenStream, Vec<Option<(usize, [f64; 3])>>) {
    let mut dynamics: Vec<(RootDynamics, Vec<usize>)> = Vec::new();
    let mut arm_dynamics = vec![None; pair.arms.len()];
    for (i, arm) in pair.arms.iter().enumerate() {
        if !alone.get(i).copied().unwrap_or(false) || pair.base.is_some() {
            continue;
        }
        let d = root_dynamics(arm, pair.gravity);
        let root = d.root_acceleration;
        let at = match dynamics.iter().position(|(e, _)| e.key == d.key) {
            Some(e) => e,
            None => {
                dynamics.push((d, Vec::new()));
                dynamics.len() - 1
            }
        };
        dynamics[at].1.push(i);
        arm_dynamics[i] = Some((at, root));
    }
    // Only dynamics that two or more arms share are emitted, numbered in that order.
    let shared: Vec<usize> = (0..dynamics.len())
        .filter(|&e| super::chain::has_lanes(&dynamics[e].1))
        .collect();
    let mut modules = TokenStream::new();
    for (k, &e) in shared.iter().enumerate() {
        modules.extend(dynamics_module_code(k, &dynamics[e].0, &dynamics[e].1));
    }
    let per_arm = arm_dynamics
        .into_iter()
        .map(|d| {
            let (e, root) = d?;
            shared.iter().position(|&s| s == e).map(|k| (k, root))
        })
        .collect();
    (modules, per_arm)
}

/// `pub mod dynamicsK { .. }` for distinct root dynamics `index`, used by the arms `users`
/// (0-based).
fn dynamics_module_code(index: usize, dynamics: &RootDynamics, users: &[usize]) -> TokenStream {
    let who: Vec<String> = users.iter().map(|i| format!("arm {}", i + 1)).collect();
    let doc = format!(
        " Dynamics {}: the inverse dynamics from the first joint on that {} share (their chains differ only in the first joint's origin on the base link), two arms in lanes.",
        index + 1,
        who.join(" and ")
    );
    let module = dynamics_module(index);
    let id = Literal::u64_suffixed(super::fnv1a(super::FNV_START, dynamics.key.as_bytes()));
    let items = &dynamics.items;
    quote! {
        #[doc = #doc]
        pub mod #module {
            /// These dynamics' identity (a hash of the kernel's text): the `Arm::DYNAMICS` of the
            /// arms using them.
            pub const DYNAMICS: u64 = #id;
            #items
        }
    }
}
