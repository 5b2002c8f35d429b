//! Spatial vector algebra (Featherstone, RBDA ch. 2) in world Plücker coordinates about the
//! **world origin**, angular part first: a motion vector is `[ω; v_O]` (`v_O` the velocity of the
//! body point passing through the world origin), a force vector `[n_O; f]` (moment about the
//! world origin). With every body expressed in the same coordinates, the transforms between
//! bodies of a tree are the identity and a joint's motion subspace is a constant-in-body vector
//! whose world coordinates change with the pose.

use super::super::util::skew;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// `[a; b]`.
pub fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

/// The first three entries.
pub fn top(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// The last three entries.
pub fn bottom(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}

/// Motion cross product `m1 ×ₘ m2` (RBDA eq. 2.31): `[ω × ω₂; ω × v₂ + v × ω₂]`.
pub fn cross_motion(m1: &Vector6<f64>, m2: &Vector6<f64>) -> Vector6<f64> {
    let (w, v) = (top(m1), bottom(m1));
    let (w2, v2) = (top(m2), bottom(m2));
    stack(&w.cross(&w2), &(w.cross(&v2) + v.cross(&w2)))
}

/// Force cross product `m ×_f f` (RBDA eq. 2.32): `[ω × n + v × f; ω × f]`.
pub fn cross_force(m: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, v) = (top(m), bottom(m));
    let (n, fl) = (top(f), bottom(f));
    stack(&(w.cross(&n) + v.cross(&fl)), &w.cross(&fl))
}

/// Spatial inertia about the world origin (RBDA eq. 2.63) of a body of mass `m`, CM `c` and
/// rotational inertia `ic` about the CM (world axes):
/// `[[I_c + m S(c) S(c)ᵀ, m S(c)], [m S(c)ᵀ, m 1]]`.
pub fn spatial_inertia(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let sc = skew(c);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(ic + sc * sc.transpose() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(sc * m));
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(sc.transpose() * m));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    out
}

/// The 6×6 map from a twist `[v; ω]` given at point `p` (linear first, world axes) to its
/// Plücker motion vector `[ω; v + p × ω]` about the world origin. Its transpose maps a spatial
/// force `[n_O; f]` to the wrench `[f; n_O − p × f]` about `p` (linear first): the generalised
/// force conjugate to `[v; ω]`.
pub fn twist_to_plucker(p: &Vector3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    t.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&Matrix3::identity());
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(&skew(p));
    t
}

/// Velocity of the world point `p` moving with spatial velocity `m`: `v_O + ω × p`.
pub fn point_velocity(m: &Vector6<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    bottom(m) + top(m).cross(p)
}

/// Classical acceleration of the body point instantaneously at `p`, for spatial velocity `m` and
/// spatial acceleration `a` of its body: `a_O + ω̇ × p + ω × (v_O + ω × p)` (RBDA §2.11: the
/// spatial acceleration's linear part is the rate of the velocity *field* at a fixed point; the
/// classical acceleration adds the change due to the point's own motion).
pub fn point_acceleration(m: &Vector6<f64>, a: &Vector6<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    bottom(a) + top(a).cross(p) + top(m).cross(&point_velocity(m, p))
}
