//! Per-arm part of the closed-chain state: task Jacobian, its (pseudo-)inverse and, for redundant
//! arms, a null-space basis with the rows of `B` that measure null-space motion.
//!
//! For arm i with `N` joints and task dimension `M` (`k = N − M` redundant degrees):
//! - `Z` (N×k, `K = k` is a type parameter: nothing is stored for a non-redundant arm): a basis
//!   of null(J);
//! - `T = [J; Zᵀ]` (N×N) is factorised once (partial-pivoting LU; for `k = 1` a partial-pivoting
//!   LU of `Jᵀ` serves instead, [`super::linalg::NullLu`]); since `J Z = 0`,
//!   `T⁻¹ = [J⁺, Wᵀ]` with `J⁺ = Jᵀ(JJᵀ)⁻¹` and `W = (ZᵀZ)⁻¹Zᵀ` (so `W Z = I`, `W J⁺ = 0`).
//!   For `k = 0` this is just `J⁻¹`. The LU pivot ratio is the conditioning estimate.
//! - `k = 1`: `Z = n = c/|c|` with `c_j = (−1)^j det(J without column j)` (the generalised cross
//!   product of the rows of J): an exact null vector that is a smooth function of `q` wherever J
//!   has full rank (no pivot choice, no sign flips); `ṅ = −J⁺ J̇ n` (from `J n = 0`, `nᵀn = 1`).
//! - `k ≥ 2`: `Z = P S`, `P = I − J⁺J`, with the k columns `S` picked by a pivoted Cholesky of
//!   `P` (largest remaining diagonal). Correct at every instant; smooth only while the pivot set
//!   stays the same (it may switch, changing the null-space coordinates discontinuously).
//!   `Ż = Ṗ S`, `Ṗ = −(P J̇ᵀ J⁺ᵀ + J⁺ J̇ P)`.
//! - In all cases `Ẇ q̇ = G⁻¹(Żᵀq̇ − (ŻᵀZ + ZᵀŻ) W q̇)` with `G⁻¹ = (ZᵀZ)⁻¹ = W Wᵀ`.

use super::bounds::all_finite;
use super::linalg::{Lu, NullLu, task_entries, task_rows, zeros};
use super::status::Config;
use crate::arm::{Arm, jacobian_rate};
use nalgebra::{SMatrix, SVector};

/// How `J` (or `T = [J; Zᵀ]`) was factorised, for the solves of the tick.
#[derive(Clone, Copy, Debug)]
pub enum Factor<const N: usize, const M: usize> {
    /// Not invertible or not finite: solves give zero.
    Singular,
    /// Partial-pivoting LU of `T = [J; Zᵀ]` (N×N; `J` itself when `N = M`).
    Square(Lu<N>),
    /// Partial-pivoting LU of `Jᵀ` (one redundant degree, `N = M + 1`).
    Null(NullLu<M, N>),
    /// The damped inverse `Jᵀ(JJᵀ + λ²I)⁻¹` (see [`ArmState::damped`]).
    Damped(SMatrix<f64, N, M>),
}

impl<const N: usize, const M: usize> Factor<N, M> {
    /// Nothing factorised yet: [`Factor::Singular`], or for one redundant joint an unfactorised
    /// [`Factor::Null`] (solves on it give zero as well), which the tick then factorises in place.
    pub const EMPTY: Self = if N == M + 1 {
        Factor::Null(NullLu::NONE)
    } else {
        Factor::Singular
    };
}

/// An arm's tip at one state: the part of [`ArmState`] that does not depend on the arm's size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipState<const M: usize> {
    /// Tip origin, world frame.
    pub p: [f64; 3],
    /// World ← tip rotation.
    pub rot: [[f64; 3]; 3],
    /// Tip twist `J q̇` (task coordinates).
    pub twist: SVector<f64, M>,
    /// Task `J̇ q̇` (classical tip acceleration at `q̈ = 0`).
    pub jdqd: SVector<f64, M>,
}

impl<const M: usize> TipState<M> {
    /// All zero (a placeholder).
    pub const ZERO: Self = TipState {
        p: [0.0; 3],
        rot: [[0.0; 3]; 3],
        twist: zeros(),
        jdqd: zeros(),
    };
}

/// Per-arm quantities of one state (`K = N − M` redundant degrees).
#[derive(Clone, Copy, Debug)]
pub struct ArmState<const N: usize, const M: usize, const K: usize> {
    /// Joint positions.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
    /// `sin q`, `cos q` (computed once, shared by every kernel of the tick).
    pub trig: crate::arm::Trig<N>,
    /// Tip pose, twist and `J̇ q̇` (what the object side of the chain reads).
    pub tip: TipState<M>,
    /// Task Jacobian (M×N; rows `[v; ω]` or `[v_x, v_y, ω_z]`).
    pub j: SMatrix<f64, M, N>,
    /// The factorisation the solves use ([`ArmState::solve_task`]); [`ArmState::jpinv`] forms
    /// `J⁺` when the matrices are wanted.
    pub factor: Factor<N, M>,
    /// Null-space basis `Z` (N×K).
    pub z: SMatrix<f64, N, K>,
    /// `W = (ZᵀZ)⁻¹Zᵀ` (K×N): null-space coordinates `W q̇`.
    pub w: SMatrix<f64, K, N>,
    /// `Ẇ q̇`.
    pub wdot_qd: SVector<f64, K>,
    /// LU pivot ratio of `[J; Zᵀ]` (0 when singular).
    pub pivot_ratio: f64,
    /// The Jacobian could not be inverted (zero pivot, no null vector, non-finite).
    pub singular: bool,
    /// `pivot_ratio < cond_threshold`.
    pub ill_conditioned: bool,
}

impl<const N: usize, const M: usize, const K: usize> ArmState<N, M, K> {
    /// `K = N − M`, checked at compile time wherever a state is built.
    const CHECK: () = assert!(K + M == N, "ArmState: K must be N - M");

    /// A placeholder for [`ArmState::update`] to fill (zeros, `cos q = 1`, flagged singular).
    pub const EMPTY: Self = ArmState {
        q: [0.0; N],
        qd: [0.0; N],
        trig: crate::arm::Trig {
            sin: [0.0; N],
            cos: [1.0; N],
        },
        tip: TipState::ZERO,
        j: zeros(),
        factor: Factor::EMPTY,
        z: zeros(),
        w: zeros(),
        wdot_qd: zeros(),
        pivot_ratio: 0.0,
        singular: true,
        ill_conditioned: true,
    };

    /// Compute the per-arm state of arm `A` at `(q, q̇)`.
    #[inline(always)]
    pub fn new<A: Arm<N>>(q: &[f64; N], qd: &[f64; N], cfg: &Config) -> Self {
        let mut st = Self::EMPTY;
        st.update::<A>(q, qd, cfg);
        st
    }

    /// [`ArmState::new`] in place: every field is overwritten (the tick keeps its state where it
    /// is instead of moving a kilobyte-sized value around).
    #[inline(always)]
    pub fn update<A: Arm<N>>(&mut self, q: &[f64; N], qd: &[f64; N], cfg: &Config) {
        self.update_factors::<A>(q, qd, cfg);
        self.update_null_rate();
    }

    /// [`ArmState::update`] without its last step, [`ArmState::update_null_rate`], which the tick
    /// runs later: for one redundant joint and a spatial task, `Ẇ q̇` is a chain of dependent
    /// operations on the factorisation (`J̇ n`, a dot product with `J⁺ᵀq̇`) that only the control
    /// law needs, so the tick puts the other arm's work and the object's kinematics in between,
    /// for the processor to overlap with it. Every other field (and `Ẇ q̇` in every other case)
    /// is final after this.
    #[inline(always)]
    pub fn update_factors<A: Arm<N>>(&mut self, q: &[f64; N], qd: &[f64; N], cfg: &Config) {
        let trig = A::trig(q);
        let kin = A::tip_kinematics_trig(q, &trig, qd);
        self.update_factors_from(q, qd, trig, kin, cfg, |_| {});
    }

    /// [`ArmState::update_factors`] from the joints' trigonometry and tip kinematics computed
    /// already (`A::trig(q)`, `A::tip_kinematics_trig`; the tick computes those of two arms of one
    /// chain together, [`Arm::tip_kinematics_x2`]), the kinematics rewritten by `place` before
    /// anything reads them: the moving-base layer takes them from the base frame to the world
    /// there (`moving_base::BaseFrame::place`); `tip.twist` is then `J q̇` of the rewritten `J`.
    #[inline(always)]
    pub fn update_factors_from(
        &mut self,
        q: &[f64; N],
        qd: &[f64; N],
        trig: crate::arm::Trig<N>,
        mut kin: crate::arm::TipKinematics<N>,
        cfg: &Config,
        place: impl FnOnce(&mut crate::arm::TipKinematics<N>),
    ) {
        let () = Self::CHECK;
        let st = self;
        st.q = *q;
        st.qd = *qd;
        st.trig = trig;
        place(&mut kin);
        st.tip.p = kin.p;
        st.tip.rot = kin.rot;
        st.j = task_rows(&kin.jacobian);
        st.tip.jdqd = task_entries(&kin.jacobian_dot_qd);
        st.tip.twist = st.j * SVector::<f64, N>::from_fn(|i, _| qd[i]);
        if K != 1 {
            // With the old value dropped first the compiler builds the square LU in place
            // (140 fewer instructions per ur5_pair tick than without); `NullLu` is factorised
            // into the `Factor::Null` already there.
            st.factor = Factor::Singular;
        }
        st.z = SMatrix::zeros();
        st.w = SMatrix::zeros();
        st.wdot_qd = SVector::zeros();
        st.pivot_ratio = 0.0;
        let finite = all_finite(&[st.j.as_slice()]);
        // Null-space basis (and pivot columns for k >= 2), then the factorisation.
        let mut pivots = [0usize; N];
        let lu_ok = finite
            && match K {
                0 => st.factor_square(),
                1 => st.factor_null(),
                _ => st.projector_null_basis(&mut pivots) && st.factor_square(),
            };
        st.singular = !lu_ok;
        st.ill_conditioned = !lu_ok || st.pivot_ratio < cfg.cond_threshold;
        if st.ill_conditioned && cfg.damping > 0.0 && finite {
            st.damped_inverse(cfg.damping);
            return;
        }
        if !lu_ok {
            st.factor = Factor::Singular;
            st.z = SMatrix::zeros();
            st.w = SMatrix::zeros();
            return;
        }
        if K > 0 && !Self::LATE_NULL_RATE {
            st.null_rates(&kin.jacobian, &pivots[..K.min(N)]);
        }
    }

    /// `Ẇ q̇` is left to [`ArmState::update_null_rate`]: one redundant joint and a spatial task
    /// (the stored task Jacobian is then the whole 6-row `J`; a planar task keeps three rows, and
    /// `k ≥ 2` would have to keep the pivot columns as well).
    const LATE_NULL_RATE: bool = K == 1 && M == 6;

    /// The last step of [`ArmState::update`] after [`ArmState::update_factors`]: `Ẇ q̇ = ṅᵀq̇`
    /// for one redundant joint and a spatial task (nothing in other cases, where
    /// `update_factors` did it, nor when the factorisation failed or the damped fallback is in
    /// use: `Ẇ q̇` stays zero).
    #[inline(always)]
    pub fn update_null_rate(&mut self) {
        if !Self::LATE_NULL_RATE || !matches!(self.factor, Factor::Null(_)) {
            return;
        }
        // The stored task Jacobian is the whole 6-row J here (M = 6).
        let jdot_n = jacobian_rate::jacobian_dot_times_null_by(
            |r, c| self.j.get((r, c)).copied().unwrap_or(0.0),
            &self.qd,
            &self.null_vector(),
        );
        self.set_null_rate(&jdot_n);
    }

    /// `k = 0` or `k ≥ 2`: LU of `T = [J; Zᵀ]`; `W` = rows `M..` of `T⁻¹` (one solve per redundant
    /// degree). `false` when `T` is singular.
    fn factor_square(&mut self) -> bool {
        let rows: [[f64; N]; N] = core::array::from_fn(|r| {
            core::array::from_fn(|c| {
                if r < M {
                    self.j[(r, c)]
                } else {
                    self.z[(c, r - M)]
                }
            })
        });
        // Factorised where it is kept (the caller resets `factor` when this fails).
        self.factor = Factor::Square(Lu::from_rows(&rows));
        let Factor::Square(lu) = &self.factor else {
            return false;
        };
        self.pivot_ratio = lu.pivot_ratio;
        if !lu.ok {
            return false;
        }
        for r in 0..K {
            let mut e = SVector::<f64, N>::zeros();
            e[M + r] = 1.0;
            self.w.set_row(r, &lu.solve(&e).transpose());
        }
        true
    }

    /// `k = 1`: the partial-pivoting LU of `Jᵀ` gives the unit cofactor null vector `n` (see
    /// [`super::linalg::cofactor_null_vector`]) and minimum-norm solves, so `T⁻¹ = [J⁺, n]` needs
    /// no second factorisation and `W = nᵀ` exactly. `false` when J is rank deficient.
    fn factor_null(&mut self) -> bool {
        // Factorised where it is kept; the placeholder only when the variant changes
        // (`NullLu::factor` overwrites what its solves read; on failure `ok` is false, `null`
        // zero, and the caller replaces the variant).
        if !matches!(self.factor, Factor::Null(_)) {
            self.factor = Factor::Null(NullLu::NONE);
        }
        let Factor::Null(f) = &mut self.factor else {
            return false;
        };
        f.factor(&self.j);
        self.pivot_ratio = f.pivot_ratio;
        if !f.ok {
            return false;
        }
        for c in 0..N {
            self.z[(c, 0)] = f.null[c];
            self.w[(0, c)] = f.null[c];
        }
        true
    }

    /// `k ≥ 2`: `Z = P S` from a pivoted Cholesky of `P = I − J⁺J` (J⁺ via `JJᵀ`).
    fn projector_null_basis(&mut self, pivots: &mut [usize; N]) -> bool {
        let Some(chol) = (self.j * self.j.transpose()).cholesky() else {
            return false;
        };
        let jp = self.j.transpose() * chol.inverse();
        let p = SMatrix::<f64, N, N>::identity() - jp * self.j;
        let mut res = p;
        let mut used = [false; N];
        for t in 0..K {
            let mut best = 0usize;
            let mut val = -1.0;
            for i in 0..N {
                if !used[i] && res[(i, i)] > val {
                    val = res[(i, i)];
                    best = i;
                }
            }
            if !(val > 1e-12) {
                return false;
            }
            used[best] = true;
            pivots[t] = best;
            let col = res.column(best).into_owned();
            res -= col * col.transpose() / val;
            self.z.set_column(t, &p.column(best));
        }
        true
    }

    /// `n` (`Z`'s one column) as an array.
    fn null_vector(&self) -> [f64; N] {
        core::array::from_fn(|c| self.z.get((c, 0)).copied().unwrap_or(0.0))
    }

    /// One redundant joint: `W = nᵀ` with `|n| = 1`, so `Ẇ q̇ = ṅᵀ q̇` with `ṅ = −J⁺ J̇ n` (the general
    /// formula of [`ArmState::null_rates`] reduces to this since `ṅᵀn = 0` and `(ZᵀZ)⁻¹ = 1`):
    /// `Ẇ q̇ = −q̇ᵀ J⁺ (J̇ n) = −(J⁺ᵀq̇) · J̇ n`, where the solve for `J⁺ᵀq̇` does not wait for `J̇ n`.
    fn set_null_rate(&mut self, jdot_n: &[f64; 6]) {
        let b = task_entries(jdot_n);
        let rate = match &self.factor {
            Factor::Null(f) => -f.pinv_transpose_times(&self.qd).dot(&b),
            _ => -self.solve_task(&b).dot(&self.qd_vec()),
        };
        if let Some(w) = self.wdot_qd.get_mut(0) {
            *w = rate;
        }
    }

    /// `Ż` and `Ẇ q̇`, with `J̇` from the columns of the (6-row) tip Jacobian `j6`
    /// ([`jacobian_rate`]).
    fn null_rates(&mut self, j6: &[[f64; N]; 6], pivots: &[usize]) {
        let qd = self.qd_vec();
        if K == 1 {
            // A planar task (a spatial one is `update_null_rate`'s): J̇ n without forming J̇.
            let jdot_n = jacobian_rate::jacobian_dot_times(j6, &self.qd, &self.null_vector());
            self.set_null_rate(&jdot_n);
            return;
        }
        let jdot: SMatrix<f64, M, N> = task_rows(&jacobian_rate::jacobian_dot(j6, &self.qd));
        let jpinv = self.jpinv();
        let p = SMatrix::<f64, N, N>::identity() - jpinv * self.j;
        let pd = -(p * jdot.transpose() * jpinv.transpose() + jpinv * jdot * p);
        let mut zd = SMatrix::<f64, N, K>::zeros();
        for (t, &s) in pivots.iter().enumerate() {
            zd.set_column(t, &pd.column(s));
        }
        let u = zd.transpose() * qd;
        let hm = zd.transpose() * self.z + self.z.transpose() * zd;
        let ginv = self.w * self.w.transpose();
        self.wdot_qd = ginv * (u - hm * (self.w * qd));
    }

    /// Damped least squares `J⁺ = Jᵀ(JJᵀ + λ²I)⁻¹`; no null-space coordinates.
    fn damped_inverse(&mut self, lambda: f64) {
        self.z = SMatrix::zeros();
        self.w = SMatrix::zeros();
        self.wdot_qd = SVector::zeros();
        let g = self.j * self.j.transpose() + SMatrix::<f64, M, M>::identity() * (lambda * lambda);
        match g.cholesky() {
            Some(ch) => {
                self.factor = Factor::Damped(self.j.transpose() * ch.inverse());
            }
            None => {
                self.factor = Factor::Singular;
                self.singular = true;
            }
        }
    }

    /// `J⁺ b` (`J⁻¹ b` when N = M): one solve with the factors (for `T`: `T⁻¹[b; 0]`), or the
    /// damped inverse; zero when singular.
    pub fn solve_task(&self, b: &SVector<f64, M>) -> SVector<f64, N> {
        match &self.factor {
            Factor::Singular => SVector::zeros(),
            Factor::Square(lu) => {
                lu.solve(&SVector::from_fn(|i, _| if i < M { b[i] } else { 0.0 }))
            }
            Factor::Null(f) => f.solve_min_norm(b),
            Factor::Damped(jpinv) => jpinv * b,
        }
    }

    /// [`Self::solve_task`] for `C` right-hand sides (the columns of `b`); with the square LU the
    /// columns are solved side by side ([`Lu::solve_columns`]), bit-identical to one solve each.
    pub fn solve_task_columns<const C: usize>(&self, b: &SMatrix<f64, M, C>) -> SMatrix<f64, N, C> {
        match &self.factor {
            Factor::Square(lu) => lu.solve_columns(&SMatrix::<f64, N, C>::from_fn(|i, c| {
                if i < M { b[(i, c)] } else { 0.0 }
            })),
            _ => {
                let mut out = SMatrix::<f64, N, C>::zeros();
                for c in 0..C {
                    out.set_column(c, &self.solve_task(&b.column(c).into_owned()));
                }
                out
            }
        }
    }

    /// `J⁺ b + Z ξ`: the joint accelerations of the inverse-dynamics law for a task acceleration
    /// `b` and null-space accelerations `ξ` (one redundant joint: a single pass,
    /// [`NullLu::solve_min_norm_plus`]).
    pub fn task_and_null_accel(
        &self,
        b: &SVector<f64, M>,
        xi: &SVector<f64, K>,
    ) -> SVector<f64, N> {
        match &self.factor {
            Factor::Null(f) if K == 1 => {
                f.solve_min_norm_plus(b, xi.get(0).copied().unwrap_or(0.0))
            }
            _ => self.solve_task(b) + self.z * xi,
        }
    }

    /// `J⁻¹` (N = M), `J⁺ = Jᵀ(JJᵀ)⁻¹` (N > M) or the damped inverse (see [`ArmState::damped`]),
    /// formed column by column (M solves); zero when singular.
    pub fn jpinv(&self) -> SMatrix<f64, N, M> {
        let mut out = SMatrix::<f64, N, M>::zeros();
        for c in 0..M {
            let mut e = SVector::<f64, M>::zeros();
            e[c] = 1.0;
            out.set_column(c, &self.solve_task(&e));
        }
        out
    }

    /// The damped-least-squares fallback is in use (`z`, `w`, `wdot_qd` are zero).
    pub fn damped(&self) -> bool {
        matches!(self.factor, Factor::Damped(_))
    }

    /// Joint velocities as a vector.
    pub fn qd_vec(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.qd[i])
    }

    /// Tip rotation (world ← tip).
    pub fn tip_rot(&self) -> nalgebra::Matrix3<f64> {
        super::linalg::mat3(&self.tip.rot)
    }

    /// Tip origin (world).
    pub fn tip_pos(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::from(self.tip.p)
    }
}
