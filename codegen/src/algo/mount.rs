//! The mount step (SPEC.md §1): an arm's kinematic outputs from its chain's base frame
//! (`base_link`, `kinematics::forward_from(arm, &Pose::IDENTITY, ..)`) to the world frame, for the
//! arm's fixed mount `world <- base_link` (`base_pose`, `R`, `t`): `p = R p_b + t`, `R_w = R R_b`,
//! `J_w = blockdiag(R, R) J_b` (and `J̇_w` alike: the mount does not move), `J̇q̇_w = [R a; R α]`
//! (no transport terms for a fixed base). The mount's numbers are literals, so the structural
//! zeros and ones of `R` fold away (a translation costs its additions, a half turn sign changes).

use crate::model::Pose;
use crate::sym::{Expr, M3, V3};

/// `(R p + t, R rot)`: a base-frame point and rotation in the world frame.
pub fn pose(mount: &Pose, p: &V3, rot: &M3) -> (V3, M3) {
    let r = M3::from_f64(mount.rot);
    (r * *p + V3::from_f64(mount.xyz), r * *rot)
}

/// `blockdiag(R, R) m` for a 6×`n` matrix `m` given row-major (rows `[v; ω]`: `J` or `J̇`).
pub fn rows(mount: &Pose, m: &[Expr], n: usize) -> Vec<Expr> {
    let r = M3::from_f64(mount.rot);
    let mut out = m.to_vec();
    for col in 0..n {
        for half in [0, 3] {
            let w = r * V3(core::array::from_fn(|k| m[(half + k) * n + col]));
            for k in 0..3 {
                out[(half + k) * n + col] = w.0[k];
            }
        }
    }
    out
}

/// `[R a; R α]`: a base-frame 6-vector `[a; α]` (`J̇ q̇`, a twist) in world axes.
pub fn motion(mount: &Pose, v: &[Expr; 6]) -> [Expr; 6] {
    let r = M3::from_f64(mount.rot);
    let a = r * V3([v[0], v[1], v[2]]);
    let w = r * V3([v[3], v[4], v[5]]);
    [a.0[0], a.0[1], a.0[2], w.0[0], w.0[1], w.0[2]]
}
