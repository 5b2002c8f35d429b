//! De Pascali et al.'s formation quantities of the runtime (`coopdyn_runtime::formation`: the
//! Woodbury-form solves of eq. 23a and 30, the interaction dynamics of eq. 10–12, the stiffness of
//! eq. 27) against the reference's dense formulas (`coopdyn_tools::reference::de_pascali`) and the
//! paper's theorems, on random geometries with N = 2, 3, 4 end effectors, spatial and planar.

use coopdyn_runtime::closed_chain::linalg::task_index;
use coopdyn_runtime::formation::{EeInertias, EeWrenches, Formation, Impedance, stiffness_wrench};
use coopdyn_tools::reference::XorShift64;
use coopdyn_tools::reference::de_pascali::{
    DePascaliGeometry, interaction_wrenches, internal_wrenches,
};
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3};

const TRIALS: usize = 300;

fn dvec<const M: usize, const NA: usize>(h: &EeWrenches<M, NA>) -> DVector<f64> {
    DVector::from_iterator(M * NA, h.0.iter().flat_map(|v| v.iter().copied()))
}

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

struct Case<const M: usize, const NA: usize> {
    formation: Formation<M, NA>,
    reference: DePascaliGeometry,
    inertia: EeInertias<M, NA>,
    m_dense: Vec<DMatrix<f64>>,
}

/// A random SPD `M×M` matrix with eigenvalues in about [0.5, 20].
fn spd<const M: usize>(u: &mut impl FnMut() -> f64) -> SMatrix<f64, M, M> {
    let a = SMatrix::<f64, M, M>::from_fn(|_, _| u());
    a * a.transpose() * 2.0 + SMatrix::identity() * (0.5 + 5.0 * (u() + 1.0))
}

fn case<const M: usize, const NA: usize>(xs: &mut XorShift64) -> Case<M, NA> {
    let planar = M == 3;
    let mut u = || xs.uniform(-1.0, 1.0);
    let flat = |v: Vector3<f64>| {
        if planar {
            Vector3::new(v[0], v[1], 0.0)
        } else {
            v
        }
    };
    let p_o = flat(Vector3::new(u(), u(), u()));
    let p: [Vector3<f64>; NA] = core::array::from_fn(|_| flat(Vector3::new(u(), u(), u()) * 0.6));
    let omega = if planar {
        Vector3::new(0.0, 0.0, 2.0 * u())
    } else {
        Vector3::new(2.0 * u(), 2.0 * u(), 2.0 * u())
    };
    let tips = p.map(|v| [v[0], v[1], v[2]]);
    let formation = Formation::<M, NA>::new(&tips, &[p_o[0], p_o[1], p_o[2]], &omega, planar);
    let reference = DePascaliGeometry::new(p_o, p.to_vec(), omega, planar).unwrap();
    let m: [SMatrix<f64, M, M>; NA] = core::array::from_fn(|_| spd::<M>(&mut u));
    let m_dense = m
        .iter()
        .map(|mi| DMatrix::from_fn(M, M, |r, c| mi[(r, c)]))
        .collect();
    Case {
        formation,
        reference,
        inertia: EeInertias::new(m).unwrap(),
        m_dense,
    }
}

fn wrenches<const M: usize, const NA: usize>(xs: &mut XorShift64, scale: f64) -> EeWrenches<M, NA> {
    EeWrenches(core::array::from_fn(|_| {
        SVector::from_fn(|_, _| xs.uniform(-scale, scale))
    }))
}

fn theorems<const M: usize, const NA: usize>(seed: u64) {
    let mut xs = XorShift64::new(seed);
    let (mut geometry, mut int, mut kernel, mut lemma2, mut thm4, mut motion) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..TRIALS {
        let c = case::<M, NA>(&mut xs);
        let f = &c.formation;
        // The structure against the reference's dense G, Ā, b̄, b.
        let y: [SVector<f64, M>; NA] = core::array::from_fn(|k| {
            if k == 0 {
                SVector::zeros()
            } else {
                SVector::from_fn(|_, _| xs.uniform(-1.0, 1.0))
            }
        });
        let y_dense =
            DVector::from_iterator(M * (NA - 1), y[1..].iter().flat_map(|v| v.iter().copied()));
        let at_y = dvec(&f.a_bar_t_times(&y));
        geometry = geometry.max(rel(&at_y, &(c.reference.a_bar().transpose() * &y_dense)));
        let x = wrenches::<M, NA>(&mut xs, 1.0);
        let ax: Vec<f64> = f.a_bar_times(&x.0)[1..]
            .iter()
            .flat_map(|v| v.iter().copied())
            .collect();
        geometry = geometry.max(rel(
            &DVector::from_vec(ax),
            &(c.reference.a_bar() * dvec(&x)),
        ));
        let bbar: Vec<f64> = f.b_bar()[1..]
            .iter()
            .flat_map(|v| v.iter().copied())
            .collect();
        geometry = geometry.max(rel(&DVector::from_vec(bbar), &c.reference.b_bar()));
        let b = DVector::from_iterator(M * NA, f.b().iter().flat_map(|v| v.iter().copied()));
        geometry = geometry.max(rel(&b, &c.reference.b()));
        geometry = geometry.max(rel(
            &DVector::from_column_slice(f.grasp_times(&x).as_slice()),
            &(c.reference.grasp_matrix() * dvec(&x)),
        ));
        // Theorem 3 / eq. 24: G Āᵀ = 0.
        kernel = kernel.max(f.grasp_times(&f.a_bar_t_times(&y)).amax());
        // Eq. 23a against the dense solve; h^int ∈ Ker G.
        let h_sigma = wrenches::<M, NA>(&mut xs, 20.0);
        let h_int = f.internal_wrenches(&c.inertia, &h_sigma).unwrap();
        let dense = internal_wrenches(
            &c.reference.a_bar(),
            &c.reference.b_bar(),
            &c.m_dense,
            &dvec(&h_sigma),
        )
        .unwrap();
        int = int.max(rel(&dvec(&h_int), &dense));
        kernel = kernel.max(f.grasp_times(&h_int).amax() / h_int.amax().max(1.0));
        // Lemma 2: constraint-compatible non-interaction wrenches h^Σ = M(Gᵀẍ_o + b).
        let xdd_o = SVector::<f64, M>::from_fn(|_, _| xs.uniform(-3.0, 3.0));
        let compatible = EeWrenches(core::array::from_fn(|i| {
            c.inertia.m[i] * (f.grasp_block(i).transpose() * xdd_o + f.b()[i])
        }));
        let h0 = f.internal_wrenches(&c.inertia, &compatible).unwrap();
        lemma2 = lemma2.max(h0.amax() / compatible.amax().max(1.0));
        // Theorem 4: the allocator makes h^int = h^{int,d} and does not touch the object (G h_w = 0).
        let h_x = wrenches::<M, NA>(&mut xs, 20.0);
        let h_int_d = f.kernel_part(&wrenches::<M, NA>(&mut xs, 30.0)).unwrap();
        let h_w = f.allocate(&c.inertia, &h_x, &h_int_d).unwrap();
        let got = f.internal_wrenches(&c.inertia, &h_x.plus(&h_w)).unwrap();
        thm4 = thm4.max(rel(&dvec(&got), &dvec(&h_int_d)));
        thm4 = thm4.max(f.grasp_times(&h_w).amax() / h_w.amax().max(1.0));
        // Eq. 10–12 against the dense Gauss-principle solution; the internal part of the
        // interaction wrenches is eq. 23a's h^int.
        let m_o = spd::<M>(&mut || xs.uniform(-1.0, 1.0));
        let m_o_dense = DMatrix::from_fn(M, M, |r, c| m_o[(r, c)]);
        let h_o_sigma = SVector::<f64, M>::from_fn(|_, _| xs.uniform(-10.0, 10.0));
        let (xdd, h) = f
            .interaction(&c.inertia, &m_o, &h_o_sigma, &h_sigma)
            .unwrap();
        let (h_o_ref, h_ref) = interaction_wrenches(
            &c.reference.grasp_matrix(),
            &c.reference.b(),
            &m_o_dense,
            &c.m_dense,
            &DVector::from_column_slice(h_o_sigma.as_slice()),
            &dvec(&h_sigma),
        )
        .unwrap();
        motion = motion.max(rel(&dvec(&h), &h_ref));
        let xdd_ref = m_o_dense
            .clone()
            .lu()
            .solve(&(DVector::from_column_slice(h_o_sigma.as_slice()) + h_o_ref))
            .unwrap();
        motion = motion.max(rel(&DVector::from_column_slice(xdd.as_slice()), &xdd_ref));
        let part = f.internal_part(&c.inertia, &h).unwrap();
        int = int.max(rel(&dvec(&part), &dvec(&h_int)));
    }
    let label = format!("M = {M}, N = {NA}");
    assert!(
        geometry <= 1e-14,
        "{label}: Ā, b̄, b, G differ from the reference by {geometry:e}"
    );
    assert!(
        kernel <= 1e-13,
        "{label}: G Āᵀ or G h^int not zero: {kernel:e}"
    );
    assert!(
        int <= 1e-11,
        "{label}: eq. 23a differs from the dense solve by {int:e}"
    );
    assert!(lemma2 <= 1e-12, "{label}: Lemma 2 violated by {lemma2:e}");
    assert!(thm4 <= 1e-11, "{label}: Theorem 4 violated by {thm4:e}");
    assert!(
        motion <= 1e-11,
        "{label}: eq. 10–12 differ from the dense solution by {motion:e}"
    );
}

#[test]
fn theorems_hold_for_two_three_and_four_end_effectors() {
    theorems::<6, 2>(1);
    theorems::<6, 3>(2);
    theorems::<6, 4>(3);
    theorems::<3, 2>(4);
    theorems::<3, 3>(5);
    theorems::<3, 4>(6);
}

#[test]
fn orientation_stiffness_is_the_quaternion_form() {
    let mut xs = XorShift64::new(7);
    let imp = Impedance {
        d: 0.0,
        delta: 0.0,
        k: 300.0,
        kappa: 50.0,
    };
    let rows = |m: &Matrix3<f64>| core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
    for _ in 0..2000 {
        let axis = Vector3::new(
            xs.uniform(-1.0, 1.0),
            xs.uniform(-1.0, 1.0),
            xs.uniform(-1.0, 1.0),
        )
        .normalize();
        let theta = xs.uniform(-3.1, 3.1);
        let rd = nalgebra::Rotation3::from_scaled_axis(Vector3::new(
            xs.uniform(-2.0, 2.0),
            xs.uniform(-2.0, 2.0),
            xs.uniform(-2.0, 2.0),
        ));
        let r =
            nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta) * rd;
        let dp = Vector3::new(
            xs.uniform(-1.0, 1.0),
            xs.uniform(-1.0, 1.0),
            xs.uniform(-1.0, 1.0),
        );
        let h = stiffness_wrench::<6>(
            &imp,
            &[dp[0], dp[1], dp[2]],
            &rows(r.matrix()),
            &[0.0; 3],
            &rows(rd.matrix()),
        );
        // 2Δη Δε = sin θ · axis for the relative rotation R R_dᵀ = exp(θ axis).
        let want = axis * (imp.kappa * theta.sin());
        for i in 0..3 {
            assert!((h[i] - imp.k * dp[i]).abs() <= 1e-12);
            assert!(
                (h[3 + i] - want[i]).abs() <= 1e-12 * imp.kappa,
                "θ = {theta}: {h} vs {want}"
            );
        }
    }
    // Planar: only the rotation about z.
    let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7);
    let h = stiffness_wrench::<3>(
        &imp,
        &[0.1, 0.2, 0.0],
        &rows(r.matrix()),
        &[0.0; 3],
        &rows(&Matrix3::identity()),
    );
    assert!((h[2] - imp.kappa * 0.7f64.sin()).abs() <= 1e-12);
    assert_eq!(task_index::<3>(2), 5);
}
