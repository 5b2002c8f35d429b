//! The `home` check: its length (Σ N_i), and that the closed chain closes there: the object CM
//! frame reached through every arm k ≥ 2 is the one reached through arm 1.

use super::{CLOSURE_TOL, fmt_point, object_pose};
use crate::config::PairConfig;
use crate::error::Errors;
use crate::model::Arm;

/// `a, b then c` (`a then b` for two items).
fn then_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} then {last}", init.join(", ")),
    }
}

pub(super) fn check_home(cfg: &PairConfig, arms: &[Arm], home: &[f64], errs: &mut Errors) {
    if arms.len() < 2 {
        return;
    }
    let n: Vec<usize> = arms.iter().map(|a| a.joints.len()).collect();
    let total: usize = n.iter().sum();
    if home.len() != total {
        let names: Vec<String> = (1..=n.len()).map(|i| format!("N{i}")).collect();
        let counts: Vec<String> = n.iter().map(usize::to_string).collect();
        let per_arm: Vec<String> = n
            .iter()
            .enumerate()
            .map(|(i, k)| format!("arm {}: {k} joints", i + 1))
            .collect();
        let msg = format!(
            "home has {} entries; {} = {} = {total} are needed ({})",
            home.len(),
            names.join(" + "),
            counts.join(" + "),
            per_arm.join(", ")
        );
        let order: Vec<String> = n
            .iter()
            .enumerate()
            .map(|(i, k)| format!("arm {}'s {k}", i + 1))
            .collect();
        let fix = format!("give {total} joint positions, {}", then_list(&order));
        errs.push(&cfg.path, cfg.element("home"), msg, fix);
        return;
    }
    let mut at = 0;
    let q: Vec<&[f64]> = n
        .iter()
        .map(|&k| {
            let s = &home[at..at + k];
            at += k;
            s
        })
        .collect();
    let o1 = object_pose(&arms[0], q[0]);
    for k in 1..arms.len() {
        let ok = object_pose(&arms[k], q[k]);
        let (dp, dr) = super::pose_distance(&o1, &ok);
        if dp <= CLOSURE_TOL && dr <= CLOSURE_TOL && dp.is_finite() && dr.is_finite() {
            continue;
        }
        let arm = k + 1;
        let (what, fix) = if arms.len() == 2 {
            (
                "the chain does not close at home".to_string(),
                "give joint positions where both arms hold the object (check base_pose, grasp \
                 and the joint order: arm 1's joints then arm 2's)"
                    .to_string(),
            )
        } else {
            let order: Vec<String> = (1..=arms.len()).map(|i| format!("arm {i}'s")).collect();
            (
                format!("the chain does not close at home through arm {arm}"),
                format!(
                    "give joint positions where every arm holds the object (check arm {arm}'s \
                     base_pose and grasp, and the joint order: {} joints)",
                    then_list(&order)
                ),
            )
        };
        let msg = format!(
            "{what}: the object CM is at {} through arm 1 and at {} through arm {arm} (position \
             error {dp:.3e} m, rotation error {dr:.3e} rad; tolerance {CLOSURE_TOL:e})",
            fmt_point(o1.xyz),
            fmt_point(ok.xyz)
        );
        errs.push(&cfg.path, cfg.element("home"), msg, fix);
    }
}
