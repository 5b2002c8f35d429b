//! `J̇(q, q̇)` of a serial chain from the columns of `J` alone (no second kinematic pass).
//!
//! Column `c` of the tip Jacobian, `J_c = [v_c; ω_c]` (world-aligned, linear part at the tip
//! origin `p`), is the twist joint `c` gives the tip. Seen from a fixed frame at the current tip
//! position, the columns are those of a spatial Jacobian, for which `∂J_c/∂q_i = [J_i, J_c]`
//! (`i < c`, zero for `i ≥ c`; `[·,·]` the Lie bracket of twists,
//! `[(ω₁, v₁), (ω₂, v₂)] = (ω₁ × ω₂, ω₁ × v₂ − ω₂ × v₁)`). Moving the reference point with the
//! tip adds `ω_c × ṗ` to the linear part. With `Ω_c = Σ_{i<c} q̇_i ω_i` (angular velocity of link
//! `c − 1`) and `S_c = Σ_{i≥c} q̇_i v_i` (`ṗ` minus the velocity link `c − 1` gives the tip point):
//!
//! `ω̇_c = Ω_c × ω_c`,  `v̇_c = Ω_c × v_c + ω_c × S_c`.
//!
//! (For a revolute joint this is `(Ω × z) × (p − o) + z × (ṗ − ȯ)` rewritten with Jacobi's
//! identity; for a prismatic one, `ω_c = 0` and `v̇_c = Ω × z`.) About 42 flops per column (three
//! cross products and the two running sums): the tick of a redundant arm uses this for the
//! null-space rate instead of a straight-line `J̇` kernel (smaller code for the same work). The
//! generated `jacobian_dot` kernels are the independent check (`tests/trig_kernels.rs`).

/// `a × b`.
#[inline(always)]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Calls `column(c, J̇_c)` for every column `c` of `J̇(q, q̇)` (rows `[v; ω]`), given the tip
/// Jacobian `j` (6×N, as the `jacobian` kernels return it) and `q̇`.
#[inline(always)]
pub fn jacobian_dot_columns<const N: usize>(
    j: &[[f64; N]; 6],
    qd: &[f64; N],
    mut column: impl FnMut(usize, [f64; 6]),
) {
    let mut omega = [0.0; 3];
    let mut rest = [0.0; 3];
    for r in 0..3 {
        for c in 0..N {
            rest[r] += j[r][c] * qd[c];
        }
    }
    for c in 0..N {
        let v = [j[0][c], j[1][c], j[2][c]];
        let w = [j[3][c], j[4][c], j[5][c]];
        let wd = cross(omega, w);
        let a = cross(omega, v);
        let b = cross(w, rest);
        column(
            c,
            [a[0] + b[0], a[1] + b[1], a[2] + b[2], wd[0], wd[1], wd[2]],
        );
        for r in 0..3 {
            omega[r] += qd[c] * w[r];
            rest[r] -= qd[c] * v[r];
        }
    }
}

/// `J̇(q, q̇)` (6×N, rows `[v; ω]`) from `J` and `q̇` (see the module documentation).
#[inline]
pub fn jacobian_dot<const N: usize>(j: &[[f64; N]; 6], qd: &[f64; N]) -> [[f64; N]; 6] {
    let mut out = [[0.0; N]; 6];
    jacobian_dot_columns(j, qd, |c, col| {
        for r in 0..6 {
            out[r][c] = col[r];
        }
    });
    out
}

/// `J̇(q, q̇) x` (rows `[v; ω]`) without forming `J̇`.
#[inline]
pub fn jacobian_dot_times<const N: usize>(
    j: &[[f64; N]; 6],
    qd: &[f64; N],
    x: &[f64; N],
) -> [f64; 6] {
    let mut out = [0.0; 6];
    jacobian_dot_columns(j, qd, |c, col| {
        for r in 0..6 {
            out[r] += x[c] * col[r];
        }
    });
    out
}

/// `J̇(q, q̇) n` for a null vector of the whole 6-row `J` (`J n = 0`): then the moving reference
/// point adds nothing (`Σ n_c ω_c × ṗ = 0`) and `J̇ n = Σ_c [U_c, n_c J_c]` with
/// `U_c = Σ_{i<c} q̇_i J_i`, i.e. `Σ_c (Ω_c × n_c v_c − n_c ω_c × V_c; Ω_c × n_c ω_c)`
/// (`Ω_c`, `V_c` the sums of `q̇_i ω_i`, `q̇_i v_i` over `i < c`). No `ṗ` and nothing for column 0:
/// about 54 flops per column against 60 for [`jacobian_dot_times`]. Only for `J n = 0` on all six
/// rows (a planar task's null vector need not be one).
#[inline]
pub fn jacobian_dot_times_null<const N: usize>(
    j: &[[f64; N]; 6],
    qd: &[f64; N],
    n: &[f64; N],
) -> [f64; 6] {
    jacobian_dot_times_null_by(|r, c| j[r][c], qd, n)
}

/// [`jacobian_dot_times_null`] with `J`'s entries `j(r, c)` read from wherever it is stored (the
/// tick passes its stored task Jacobian instead of a copy). One pass over the columns, the
/// prefix sums and the result in registers (a version that formed the n-independent columns
/// `[U_c, J_c]` first and multiplied by `n` after was ≈ 400 instructions per dual_panda tick more).
#[inline(always)]
pub fn jacobian_dot_times_null_by<const N: usize>(
    j: impl Fn(usize, usize) -> f64,
    qd: &[f64; N],
    n: &[f64; N],
) -> [f64; 6] {
    let column = |c: usize| ([j(0, c), j(1, c), j(2, c)], [j(3, c), j(4, c), j(5, c)]);
    let mut out = [0.0; 6];
    if N == 0 {
        return out;
    }
    let (v0, w0) = column(0);
    let mut omega = [qd[0] * w0[0], qd[0] * w0[1], qd[0] * w0[2]];
    let mut vel = [qd[0] * v0[0], qd[0] * v0[1], qd[0] * v0[2]];
    for c in 1..N {
        let (v, w) = column(c);
        let a = [n[c] * w[0], n[c] * w[1], n[c] * w[2]];
        let b = [n[c] * v[0], n[c] * v[1], n[c] * v[2]];
        let (wb, av, wa) = (cross(omega, b), cross(a, vel), cross(omega, a));
        for r in 0..3 {
            out[r] += wb[r] - av[r];
            out[3 + r] += wa[r];
            omega[r] += qd[c] * w[r];
            vel[r] += qd[c] * v[r];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Planar two-link arm (unit links, joints about z at the origin and at the elbow): `J̇`
    /// written out by hand from `J = [[-s1 - s12, -s12], [c1 + c12, c12]]` (x, y rows).
    #[test]
    fn two_link_by_hand() {
        let (q1, q2, d1, d2): (f64, f64, f64, f64) = (0.3, -1.1, 0.7, -0.4);
        let (s1, c1) = (libm::sin(q1), libm::cos(q1));
        let (s12, c12) = (libm::sin(q1 + q2), libm::cos(q1 + q2));
        let j = [
            [-s1 - s12, -s12],
            [c1 + c12, c12],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [1.0, 1.0],
        ];
        let jd = jacobian_dot(&j, &[d1, d2]);
        let expect = [
            [-c1 * d1 - c12 * (d1 + d2), -c12 * (d1 + d2)],
            [-s1 * d1 - s12 * (d1 + d2), -s12 * (d1 + d2)],
        ];
        for r in 0..2 {
            for c in 0..2 {
                assert!((jd[r][c] - expect[r][c]).abs() < 1e-15, "{r},{c}: {jd:?}");
            }
        }
        for r in 2..6 {
            assert_eq!(jd[r], [0.0, 0.0]);
        }
        let x = [0.25, -2.0];
        let jx = jacobian_dot_times(&j, &[d1, d2], &x);
        for r in 0..6 {
            assert!((jx[r] - (jd[r][0] * x[0] + jd[r][1] * x[1])).abs() < 1e-15);
        }
    }

    /// `jacobian_dot_times_null` equals `jacobian_dot_times` for null vectors of random 6×7
    /// Jacobians built from random joint axes and points (revolute and prismatic columns).
    #[test]
    fn null_vector_form_matches_the_general_one() {
        use crate::closed_chain::linalg::cofactor_null_vector;
        let mut rnd = crate::test_uniform_source(0x9e37_79b9_u64);
        let mut worst = 0.0f64;
        for t in 0..2000 {
            let j = nalgebra::SMatrix::<f64, 6, 7>::from_fn(|r, c| {
                let x = rnd();
                if c == t % 7 && r >= 3 { 0.0 } else { x }
            });
            let Some(n) = cofactor_null_vector(&j) else {
                continue;
            };
            let j6: [[f64; 7]; 6] = core::array::from_fn(|r| core::array::from_fn(|c| j[(r, c)]));
            let qd: [f64; 7] = core::array::from_fn(|_| 2.0 * rnd());
            let n: [f64; 7] = core::array::from_fn(|c| n[c]);
            let general = jacobian_dot_times(&j6, &qd, &n);
            let null = jacobian_dot_times_null(&j6, &qd, &n);
            let scale = general.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for r in 0..6 {
                worst = worst.max((general[r] - null[r]).abs() / scale);
            }
        }
        assert!(worst < 1e-13, "worst relative difference {worst:e}");
    }

    /// A prismatic joint along x followed by a revolute joint about z: the slide moves the tip
    /// without turning anything, so only the revolute column rotates (`ω̇ = 0`, `J̇` of the
    /// prismatic column zero; revolute column `[-l c, -l s]` times `q̇₂`).
    #[test]
    fn prismatic_then_revolute() {
        let (q2, d1, d2, l): (f64, f64, f64, f64) = (0.8, 1.5, -0.6, 0.4);
        let (s, c) = (libm::sin(q2), libm::cos(q2));
        let j = [
            [1.0, -l * s],
            [0.0, l * c],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 1.0],
        ];
        let jd = jacobian_dot(&j, &[d1, d2]);
        let expect_col2 = [-l * c * d2, -l * s * d2, 0.0, 0.0, 0.0, 0.0];
        for r in 0..6 {
            assert!(
                jd[r][0].abs() < 1e-15,
                "prismatic column row {r}: {}",
                jd[r][0]
            );
            assert!((jd[r][1] - expect_col2[r]).abs() < 1e-15, "row {r}: {jd:?}");
        }
    }
}
