//! The frozen model written out as `coopdyn_runtime::model` constants (`MODEL`).

use super::body::literal;
use crate::model::{Arm, BaseKind, Distribution, Inertia, JointKind, Pair, Pose};
use proc_macro2::TokenStream;
use quote::quote;

fn v3(v: &[f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(literal);
    quote!([#a, #b, #c])
}

fn m3(m: &[[f64; 3]; 3]) -> TokenStream {
    let [a, b, c] = [v3(&m[0]), v3(&m[1]), v3(&m[2])];
    quote!([#a, #b, #c])
}

fn pose(p: &Pose) -> TokenStream {
    let (rot, xyz) = (m3(&p.rot), v3(&p.xyz));
    quote!(::coopdyn_runtime::model::Pose { rot: #rot, xyz: #xyz })
}

fn inertia(b: &Inertia) -> TokenStream {
    let (m, com, i) = (literal(b.mass), v3(&b.com), m3(&b.inertia));
    quote!(::coopdyn_runtime::model::Inertia { mass: #m, com: #com, inertia: #i })
}

fn option(x: Option<f64>) -> TokenStream {
    match x {
        Some(v) => {
            let v = literal(v);
            quote!(Some(#v))
        }
        None => quote!(None),
    }
}

/// `ArmModel { .. }` literal.
pub fn arm_model(arm: &Arm) -> TokenStream {
    let joints = arm.joints.iter().map(|j| {
        let name = &j.name;
        let kind = match j.kind {
            JointKind::Revolute => quote!(::coopdyn_runtime::model::JointKind::Revolute),
            JointKind::Prismatic => quote!(::coopdyn_runtime::model::JointKind::Prismatic),
        };
        let origin = pose(&j.origin);
        let axis = v3(&j.axis);
        let limits = match j.limits {
            Some((lo, hi)) => {
                let (lo, hi) = (literal(lo), literal(hi));
                quote!(Some((#lo, #hi)))
            }
            None => quote!(None),
        };
        let (effort, velocity, body) = (option(j.effort), option(j.velocity), inertia(&j.body));
        quote! {
            ::coopdyn_runtime::model::JointModel {
                name: #name, kind: #kind, origin: #origin, axis: #axis, limits: #limits,
                effort: #effort, velocity: #velocity, body: #body,
            }
        }
    });
    let (base_link, tip_link) = (&arm.base_link, &arm.tip_link);
    let (base_pose, tip, grasp) = (pose(&arm.base_pose), pose(&arm.tip), pose(&arm.grasp));
    quote! {
        ::coopdyn_runtime::model::ArmModel {
            base_link: #base_link, tip_link: #tip_link, base_pose: #base_pose,
            joints: &[#(#joints),*], tip: #tip, grasp: #grasp,
        }
    }
}

/// `PairModel { .. }` literal; arms referenced as `armN::MODEL`.
pub fn pair_model(pair: &Pair, arm_paths: &[TokenStream]) -> TokenStream {
    let name = &pair.name;
    let g = v3(&pair.gravity);
    let planar = pair.planar;
    let object = inertia(&pair.object);
    let distribution = match &pair.distribution {
        Distribution::MasterSlave => quote!(::coopdyn_runtime::model::Distribution::MasterSlave),
        Distribution::Weighted { c } => {
            let c = c.iter().map(|&x| literal(x));
            quote!(::coopdyn_runtime::model::Distribution::Weighted { c: &[#(#c),*] })
        }
        Distribution::Orthogonal => quote!(::coopdyn_runtime::model::Distribution::Orthogonal),
        Distribution::NoSqueeze => quote!(::coopdyn_runtime::model::Distribution::NoSqueeze),
    };
    let home = match &pair.home {
        Some(h) => {
            let h = h.iter().map(|&x| literal(x));
            quote!(Some(&[#(#h),*]))
        }
        None => quote!(None),
    };
    let base = match &pair.base {
        Some(b) => {
            let kind = match b.kind {
                BaseKind::Fixed => quote!(Fixed),
                BaseKind::FreeFloating => quote!(FreeFloating),
                BaseKind::FreeFlying => quote!(FreeFlying),
            };
            let (body, lumped, pose) = (inertia(&b.body), inertia(&b.lumped), pose(&b.pose));
            quote!(Some(::coopdyn_runtime::model::BaseModel {
                kind: ::coopdyn_runtime::model::BaseKind::#kind,
                body: #body, lumped: #lumped, pose: #pose,
            }))
        }
        None => quote!(None),
    };
    quote! {
        ::coopdyn_runtime::model::PairModel {
            name: #name, gravity: #g, planar: #planar, arms: &[#(#arm_paths),*],
            object: #object, distribution: #distribution, home: #home, base: #base,
        }
    }
}
