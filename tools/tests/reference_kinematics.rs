//! Reference kinematics: closed forms, and finite differences of the tip pose against the
//! Jacobian and `J̇q̇`.

mod reference_fixtures;
use coopdyn_runtime::model::JointKind;
use coopdyn_tools::reference::util::{log_so3, rpy_to_rot};
use coopdyn_tools::reference::{ReferenceError, XorShift64, jacobian, jacobian_dot_qd, tip_pose};
use nalgebra::{DVector, Matrix3, Vector3};
use reference_fixtures::*;

fn twist_fd(
    arm: &coopdyn_runtime::model::ArmModel,
    q: &DVector<f64>,
    dq: &DVector<f64>,
    h: f64,
) -> DVector<f64> {
    // Central differences of the tip pose along direction dq: [ṗ; ω].
    let (pp, rp) = tip_pose(arm, (q + dq * h).as_slice()).unwrap();
    let (pm, rm) = tip_pose(arm, (q - dq * h).as_slice()).unwrap();
    let v = (pp - pm) / (2.0 * h);
    let w = log_so3(&(rp * rm.transpose())) / (2.0 * h);
    DVector::from_column_slice(&[v[0], v[1], v[2], w[0], w[1], w[2]])
}

#[test]
fn planar_2r_tip_pose_closed_form() {
    let arm = planar_2r([1.0, 0.8], [0.45, 0.3], [2.0, 1.5], [0.2, 0.1]);
    let mut rng = XorShift64::new(7);
    for _ in 0..200 {
        let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let (p, r) = tip_pose(&arm, &[a, b]).unwrap();
        let expect = Vector3::new(
            a.cos() + 0.8 * (a + b).cos(),
            a.sin() + 0.8 * (a + b).sin(),
            0.0,
        );
        assert!((p - expect).amax() < 1e-14, "{p} vs {expect}");
        let (s, c) = (a + b).sin_cos();
        let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        assert!((r - rz).amax() < 1e-14);
        // Closed-form Jacobian of the 2R arm (Craig eq. 5.66, world frame).
        let j = jacobian(&arm, &[a, b]).unwrap();
        let j11 = -a.sin() - 0.8 * (a + b).sin();
        let j12 = -0.8 * (a + b).sin();
        let j21 = a.cos() + 0.8 * (a + b).cos();
        let j22 = 0.8 * (a + b).cos();
        let expect_j = [
            [j11, j12],
            [j21, j22],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [1.0, 1.0],
        ];
        for (row, e) in expect_j.iter().enumerate() {
            for col in 0..2 {
                assert!((j[(row, col)] - e[col]).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn rpy_convention_is_urdf() {
    // R = Rz(yaw) Ry(pitch) Rx(roll): a pure yaw of 90° maps x to y.
    let r = rpy_to_rot(0.0, 0.0, std::f64::consts::FRAC_PI_2);
    assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
    // roll then pitch applied in the fixed frame: pitch 90° after roll 90° maps y to ... z→x.
    let r = rpy_to_rot(
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        0.0,
    );
    // Rx(90) y = z; Ry(90) z = x.
    assert!((r * Vector3::y() - Vector3::x()).norm() < 1e-15);
}

#[test]
fn prismatic_tip_translates_along_axis() {
    let arm = random_arm(
        4,
        &[JointKind::Prismatic; 3],
        coopdyn_runtime::model::Pose::IDENTITY,
    );
    let (p0, r0) = tip_pose(&arm, &[0.0, 0.0, 0.0]).unwrap();
    let (p1, r1) = tip_pose(&arm, &[0.0, 0.0, 0.37]).unwrap();
    // Only the last joint moved: the tip moved by 0.37 along that joint's world axis, no rotation.
    let j = jacobian(&arm, &[0.0, 0.0, 0.0]).unwrap();
    let axis = Vector3::new(j[(0, 2)], j[(1, 2)], j[(2, 2)]);
    assert!(((p1 - p0) - axis * 0.37).amax() < 1e-14);
    assert!((r1 - r0).amax() < 1e-15);
    assert!((axis.norm() - 1.0).abs() < 1e-14);
}

#[test]
fn jacobian_matches_finite_differences_of_tip_pose() {
    let mut rng = XorShift64::new(99);
    let h = 1e-5;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let j = jacobian(&arm, q.as_slice()).unwrap();
            for k in 0..n {
                let mut e = DVector::zeros(n);
                e[k] = 1.0;
                let fd = twist_fd(&arm, &q, &e, h);
                let col = j.column(k).into_owned();
                let err = (fd - &col).amax();
                assert!(err < 1e-8, "column {k}: err {err:e}");
            }
        }
    }
}

/// `arm::jacobian_rate` (J̇ from the Lie brackets of J's columns, what the tick uses for a
/// redundant arm's null-space rate) against central differences of the reference J along q̇, on
/// every fixture arm (revolute and prismatic joints, arbitrary axes and offsets).
#[test]
fn jacobian_rate_matches_finite_differences_of_j() {
    use coopdyn_runtime::arm::jacobian_rate;
    const N: usize = 7;
    let mut rng = XorShift64::new(17);
    let h = 1e-5;
    let mut checked = 0;
    for arm in all_arms().into_iter().filter(|a| a.dof() <= N) {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let x = rand_vec(&mut rng, n, 1.0);
            let jp = jacobian(&arm, (&q + &qd * h).as_slice()).unwrap();
            let jm = jacobian(&arm, (&q - &qd * h).as_slice()).unwrap();
            let fd = (jp - jm) / (2.0 * h);
            // Padded to N columns with zero joint rates (a zero column adds nothing).
            let j = jacobian(&arm, q.as_slice()).unwrap();
            let j6: [[f64; N]; 6] = core::array::from_fn(|r| {
                core::array::from_fn(|c| if c < n { j[(r, c)] } else { 0.0 })
            });
            let pad = |v: &DVector<f64>| -> [f64; N] {
                core::array::from_fn(|c| if c < n { v[c] } else { 0.0 })
            };
            let jd = jacobian_rate::jacobian_dot(&j6, &pad(&qd));
            let jdx = jacobian_rate::jacobian_dot_times(&j6, &pad(&qd), &pad(&x));
            let scale = fd.amax().max(1.0);
            let fdx = &fd * &x;
            for r in 0..6 {
                for c in 0..n {
                    let err = (jd[r][c] - fd[(r, c)]).abs() / scale;
                    assert!(err < 1e-8, "J̇[{r}][{c}]: err {err:e}\n{fd}");
                }
                let err = (jdx[r] - fdx[r]).abs() / scale;
                assert!(err < 1e-8, "(J̇ x)[{r}]: err {err:e}");
            }
            checked += 1;
        }
    }
    assert!(checked >= 900, "only {checked} states checked");
}

#[test]
fn jdot_qd_matches_finite_differences_of_j_qd() {
    let mut rng = XorShift64::new(5);
    let h = 1e-5;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let jp = jacobian(&arm, (&q + &qd * h).as_slice()).unwrap();
            let jm = jacobian(&arm, (&q - &qd * h).as_slice()).unwrap();
            let fd = (jp * &qd - jm * &qd) / (2.0 * h);
            let a = jacobian_dot_qd(&arm, q.as_slice(), qd.as_slice()).unwrap();
            let err = (&fd - &a).amax() / fd.amax().max(1.0);
            assert!(err < 1e-8, "err {err:e}\n{fd}\n{a}");
        }
    }
}

#[test]
fn jdot_qd_is_the_classical_acceleration_of_the_tip() {
    // Second central difference of the tip position along q(t) = q + t q̇ (q̈ = 0).
    let mut rng = XorShift64::new(6);
    let h = 1e-4;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..200 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let p = |t: f64| tip_pose(&arm, (&q + &qd * t).as_slice()).unwrap().0;
            let fd = (p(h) - p(0.0) * 2.0 + p(-h)) / (h * h);
            let a = jacobian_dot_qd(&arm, q.as_slice(), qd.as_slice()).unwrap();
            let err = (fd - Vector3::new(a[0], a[1], a[2])).amax() / a.amax().max(1.0);
            assert!(err < 1e-6, "err {err:e}");
        }
    }
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let arm = random_arm(
        1,
        &[JointKind::Revolute; 6],
        coopdyn_runtime::model::Pose::IDENTITY,
    );
    assert!(matches!(
        tip_pose(&arm, &[0.0; 5]),
        Err(ReferenceError::Dimension {
            expected: 6,
            got: 5,
            ..
        })
    ));
    assert!(matches!(
        jacobian(&arm, &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]),
        Err(ReferenceError::NonFinite { .. })
    ));
    assert!(matches!(
        jacobian_dot_qd(&arm, &[0.0; 6], &[0.0; 7]),
        Err(ReferenceError::Dimension { .. })
    ));
    let msg = tip_pose(&arm, &[0.0; 2]).unwrap_err().to_string();
    assert!(msg.contains("`q` has length 2, expected 6"), "{msg}");
}

#[test]
fn log_so3_round_trips_including_near_pi() {
    use coopdyn_tools::reference::util::axis_angle;
    let mut rng = XorShift64::new(3);
    for i in 0..2000 {
        let axis = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        )
        .normalize();
        let angle = match i % 4 {
            0 => rng.uniform(0.0, 1e-9),
            1 => std::f64::consts::PI - rng.uniform(0.0, 1e-6),
            _ => rng.uniform(0.0, std::f64::consts::PI),
        };
        let r = axis_angle(&axis, angle);
        let w = log_so3(&r);
        let r2 = axis_angle(&(w / w.norm().max(1e-300)), w.norm());
        assert!((r - r2).amax() < 1e-14, "angle {angle}");
        if angle < 3.0 {
            assert!((w - axis * angle).amax() < 1e-14);
        }
    }
}
