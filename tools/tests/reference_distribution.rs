//! Load distribution matrices: the identities of SPEC.md §2 for every kind, and the physical
//! meaning of `L` (resultant wrench about the CM, velocity transport).

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::Distribution;
use coopdyn_tools::reference::{
    ReferenceError, XorShift64, distribution_matrices, l_block, pair_distribution,
};
use nalgebra::{DMatrix, DVector, Vector3};
use reference_fixtures::*;

fn rand_r(rng: &mut XorShift64) -> Vector3<f64> {
    Vector3::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    )
}

#[test]
fn identities_for_every_kind() {
    let mut rng = XorShift64::new(1);
    for planar in [false, true] {
        let k = if planar { 3 } else { 6 };
        for kind in KINDS {
            for _ in 0..500 {
                let r = [rand_r(&mut rng), rand_r(&mut rng)];
                let d = distribution_matrices(&kind, &r, planar).unwrap();
                let ik = DMatrix::<f64>::identity(k, k);
                let zk = DMatrix::<f64>::zeros(k, k);
                let tol = 1e-12;
                assert!((&d.l * &d.phi - &ik).amax() < tol, "LΦ = I ({kind:?})");
                assert!((&d.l * &d.psi - &zk).amax() < tol, "LΨ = 0 ({kind:?})");
                assert!((&d.m * &d.phi - &zk).amax() < tol, "MΦ = 0 ({kind:?})");
                assert!((&d.m * &d.psi - &ik).amax() < tol, "MΨ = I ({kind:?})");
                let i2k = DMatrix::<f64>::identity(2 * k, 2 * k);
                assert!(
                    (&d.phi * &d.l + &d.psi * &d.m - i2k).amax() < tol,
                    "ΦL + ΨM = I"
                );
                for i in 0..2 {
                    let li = &d.l_blocks[i];
                    let inv = l_block(&r[i], planar, true);
                    assert!((li * inv - &ik).amax() < 1e-15);
                }
                if kind == Distribution::Orthogonal {
                    assert!((d.phi.transpose() * &d.psi).amax() < tol, "ΦᵀΨ = 0");
                }
                if kind == Distribution::MasterSlave {
                    // ε = f_c2.
                    let f = DVector::from_fn(2 * k, |_, _| rng.uniform(-5.0, 5.0));
                    assert!((&d.m * &f - f.rows(k, k)).amax() < 1e-15);
                }
            }
        }
    }
}

#[test]
fn no_squeeze_is_weighted_one_half() {
    let mut rng = XorShift64::new(2);
    let r = [rand_r(&mut rng), rand_r(&mut rng)];
    let a = distribution_matrices(&Distribution::NoSqueeze, &r, false).unwrap();
    let b = distribution_matrices(&Distribution::Weighted { c: &[0.5, 0.5] }, &r, false).unwrap();
    assert_eq!(a.m, b.m);
    assert_eq!(a.phi, b.phi);
    assert_eq!(a.psi, b.psi);
}

#[test]
fn l_gives_the_resultant_wrench_about_the_cm() {
    // Force f_i applied at tip i = CM − r_i with moment n_i about the tip: the moment about the CM
    // is n_i + (−r_i) × f_i.
    let mut rng = XorShift64::new(3);
    for _ in 0..500 {
        let r = [rand_r(&mut rng), rand_r(&mut rng)];
        let d = distribution_matrices(&Distribution::Orthogonal, &r, false).unwrap();
        let fc = DVector::from_fn(12, |_, _| rng.uniform(-5.0, 5.0));
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        for i in 0..2 {
            let fi = Vector3::new(fc[6 * i], fc[6 * i + 1], fc[6 * i + 2]);
            let ni = Vector3::new(fc[6 * i + 3], fc[6 * i + 4], fc[6 * i + 5]);
            f += fi;
            n += ni + (-r[i]).cross(&fi);
        }
        let y = &d.l * &fc;
        assert!(
            (y - DVector::from_column_slice(&[f[0], f[1], f[2], n[0], n[1], n[2]])).amax() < 1e-13
        );
        // Planar: the same in [f_x, f_y, n_z] for in-plane forces and z moments.
        let rp = [
            Vector3::new(r[0][0], r[0][1], 0.0),
            Vector3::new(r[1][0], r[1][1], 0.0),
        ];
        let dp = distribution_matrices(&Distribution::Orthogonal, &rp, true).unwrap();
        let fp = DVector::from_fn(6, |_, _| rng.uniform(-5.0, 5.0));
        let mut nz = 0.0;
        let (mut fx, mut fy) = (0.0, 0.0);
        for i in 0..2 {
            let fi = Vector3::new(fp[3 * i], fp[3 * i + 1], 0.0);
            fx += fi[0];
            fy += fi[1];
            nz += fp[3 * i + 2] + (-rp[i]).cross(&fi)[2];
        }
        let yp = &dp.l * &fp;
        assert!((yp - DVector::from_column_slice(&[fx, fy, nz])).amax() < 1e-13);
    }
}

#[test]
fn l_transpose_transports_the_object_twist_to_the_tips() {
    // v_tip = v_c + ω × (p_tip − p_c) = v_c − ω × r_i.
    let mut rng = XorShift64::new(4);
    for _ in 0..500 {
        let r = rand_r(&mut rng);
        let v = rand_r(&mut rng);
        let w = rand_r(&mut rng);
        let nu = DVector::from_column_slice(&[v[0], v[1], v[2], w[0], w[1], w[2]]);
        let tip = l_block(&r, false, false).transpose() * nu;
        let vt = v - w.cross(&r);
        assert!(
            (tip - DVector::from_column_slice(&[vt[0], vt[1], vt[2], w[0], w[1], w[2]])).amax()
                < 1e-14
        );
        // Planar: w = (0, 0, w_z).
        let wz = w[2];
        let wp = Vector3::new(0.0, 0.0, wz);
        let vtp = Vector3::new(v[0], v[1], 0.0) - wp.cross(&r);
        let tipp =
            l_block(&r, true, false).transpose() * DVector::from_column_slice(&[v[0], v[1], wz]);
        assert!((tipp - DVector::from_column_slice(&[vtp[0], vtp[1], wz])).amax() < 1e-14);
    }
}

#[test]
fn bad_weights_are_an_error() {
    let r = [Vector3::new(0.1, 0.0, 0.0), Vector3::new(-0.1, 0.0, 0.0)];
    for c in [&[0.5, 0.6], &[f64::NAN, 0.5]] {
        assert!(matches!(
            distribution_matrices(&Distribution::Weighted { c }, &r, false),
            Err(ReferenceError::BadModel { .. })
        ));
    }
    let r_bad = [Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()];
    assert!(distribution_matrices(&Distribution::Orthogonal, &r_bad, false).is_err());
}

#[test]
fn pair_distribution_at_home() {
    // Swain–Morris start pose: r_1 = (−0.5, 0), r_2 = (0.5, 0).
    let pair = swain_morris(Distribution::NoSqueeze);
    let d = pair_distribution(pair, pair.home.unwrap()).unwrap();
    let l1 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 1.0]);
    let l2 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5, 1.0]);
    assert!((&d.l_blocks[0] - l1).amax() < 1e-15);
    assert!((&d.l_blocks[1] - l2).amax() < 1e-15);
}
