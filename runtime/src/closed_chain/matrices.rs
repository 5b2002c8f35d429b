//! The closed-chain joint-space model (U eq. 36–47, 52–62; SPEC.md §3, §5) as dense matrices,
//! assembled blockwise from the per-arm quantities of a [`State`]: the paper form of the control
//! law, forward dynamics and the reduced-order model work on them (`closed_chain::dynamics`).
//!
//! Sizes: `NT = Σ N_i` joints, `NR = NT − M(N − 1)` pseudovelocities, `NE = M(N − 1)` internal
//! wrench entries. A pair names its [`Matrices`] type ([`Pair::Matrices`]); generic code (the
//! simulator, the tools) reaches it through [`ClosedChainMatrices`].

use super::arm_set::{ArmAt, ArmSet, ArmVisitor};
use super::arm_state::ArmState;
use super::flat::Flat;
use super::linalg::mat_from;
use super::state::State;
use super::status::Status;
use super::{ClosedChain, Pair};
use crate::arm::Arm;
use nalgebra::{SMatrix, SVector};

/// Closed-chain matrices of one state (`NT` joints, `NR` pseudovelocities, `NE = M(N − 1)`
/// constraint rows).
#[derive(Clone, Copy, Debug)]
pub struct Matrices<const NT: usize, const NR: usize, const NE: usize> {
    /// `A = ΨᵀJ` (NE×NT): velocity constraint `A q̇ = 0` (U eq. 38); block row `k − 1` pairs arm
    /// `k` with arm 1.
    pub a: SMatrix<f64, NE, NT>,
    /// `B` (NR×NT): rows `Φᵀ J` (object twist), then each redundant arm's `W_i` (its null-space
    /// coordinates, in its own columns).
    pub b: SMatrix<f64, NR, NT>,
    /// `Γ` (NT×NR): `[J⁺Lᵀ | Z_1 … Z_N]` (per arm `J_i⁺ L_iᵀ` stacked; null bases in their arm's
    /// rows). `[A; B]⁻¹ = [Υ, Γ]`, `q̇ = Γ ν` on closure-consistent states.
    pub gamma: SMatrix<f64, NT, NR>,
    /// `Υ = J⁺ Mᵀ` (NT×NE), per arm `J_i⁺ M_kiᵀ`.
    pub upsilon: SMatrix<f64, NT, NE>,
    /// Closed-chain inertia `D = blkdiag(D_i) + JᵀΦΛΦᵀJ` (U eq. 43).
    pub d: SMatrix<f64, NT, NT>,
    /// `C = [C_1; …; C_N]` (Coriolis, centrifugal, gravity; U eq. 44).
    pub c: SVector<f64, NT>,
    /// `H_m q̇ = JᵀΦΛ(ΦᵀJ̇ + Φ̇ᵀJ) q̇` (U eq. 45).
    pub hm_qd: SVector<f64, NT>,
    /// `H_v = JᵀΦ[−m g; ω × K_c ω]` (U eq. 46).
    pub hv: SVector<f64, NT>,
    /// `Ȧ q̇ = Ψ̇ᵀJ q̇ + ΨᵀJ̇ q̇`.
    pub adot_qd: SVector<f64, NE>,
    /// `Ḃ q̇`: `Φ̇ᵀJ q̇ + ΦᵀJ̇ q̇`, then `Ẇ_i q̇_i`.
    pub bdot_qd: SVector<f64, NR>,
    /// Pseudovelocities `ν = B q̇`.
    pub nu: SVector<f64, NR>,
}

/// A dense matrix of [`MatricesView`]: `rows × cols`, column-major.
#[derive(Clone, Copy, Debug)]
pub struct DenseView<'a> {
    pub rows: usize,
    pub cols: usize,
    pub data: &'a [f64],
}

impl DenseView<'_> {
    /// Entry `(r, c)` (0 outside).
    pub fn at(&self, r: usize, c: usize) -> f64 {
        self.data.get(c * self.rows + r).copied().unwrap_or(0.0)
    }
}

/// Every matrix and vector of [`Matrices`] by name, for tools that do not know the sizes.
#[derive(Clone, Copy, Debug)]
pub struct MatricesView<'a> {
    pub a: DenseView<'a>,
    pub b: DenseView<'a>,
    pub gamma: DenseView<'a>,
    pub upsilon: DenseView<'a>,
    pub d: DenseView<'a>,
    pub c: &'a [f64],
    pub hm_qd: &'a [f64],
    pub hv: &'a [f64],
    pub adot_qd: &'a [f64],
    pub bdot_qd: &'a [f64],
    pub nu: &'a [f64],
}

/// The paper-form model of a pair, whatever its sizes: assembly from a [`State`], forward
/// dynamics (U eq. 48–50), the reduced-order model (eq. 64–65), the paper-form control law
/// (eq. 66–67). Implemented by [`Matrices`].
pub trait ClosedChainMatrices<const M: usize, const NA: usize>: Copy + core::fmt::Debug {
    /// The pair's joint vectors.
    type Joints: Flat;
    /// The pair's pseudovelocity vectors.
    type Nu: Flat;
    /// The pair's internal-wrench vectors.
    type Eps: Flat;
    /// Assemble the matrices of a state (calls the arms' mass matrix and bias kernels).
    fn assemble<P: Pair<M, NA>>(s: &State<P, M, NA>) -> Self;
    /// Forward dynamics: `(q̈, ε, status)` for joint torques `tau` ([`Matrices::forward_dynamics`]).
    fn forward_dynamics(&self, tau: &Self::Joints) -> (Self::Joints, Self::Eps, Status);
    /// Reduced-order model: `(ν̇, ε, status)` ([`Matrices::reduced_order`]).
    fn reduced_order(&self, tau: &Self::Joints) -> (Self::Nu, Self::Eps, Status);
    /// The paper-form control law ([`Matrices::control_paper`]).
    fn control_paper(&self, tau_p: &Self::Nu, tau_f: &Self::Eps) -> Self::Joints;
    /// `ν = B q̇`.
    fn nu(&self) -> Self::Nu;
    /// Every matrix by name.
    fn view(&self) -> MatricesView<'_>;
}

fn dense<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DenseView<'_> {
    DenseView {
        rows: R,
        cols: C,
        data: m.as_slice(),
    }
}

/// First pass of the assembly: every block but the arms' mass matrices, and each arm's terms of
/// `Φᵀ J̇ q̇`, `Φ̇ᵀ J q̇`, `Ψ̇ᵀ J q̇`, `Ψᵀ J̇ q̇` (summed afterwards in a fixed order).
struct Blocks<
    'a,
    const M: usize,
    const NA: usize,
    const NT: usize,
    const NR: usize,
    const NE: usize,
> {
    dist: &'a super::DistributionBlocks<M, NA>,
    out: &'a mut Matrices<NT, NR, NE>,
    /// `G = Φᵀ J` (M×NT).
    g: SMatrix<f64, M, NT>,
    phi_jdqd: [SVector<f64, M>; NA],
    phi_dot_twist: [SVector<f64, M>; NA],
    /// `[arm][block]`.
    psi_jdqd: [[SVector<f64, M>; NA]; NA],
    psi_dot_twist: [[SVector<f64, M>; NA]; NA],
}

impl<const M: usize, const NA: usize, const NT: usize, const NR: usize, const NE: usize>
    ArmVisitor<M> for Blocks<'_, M, NA, NT, NR, NE>
{
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let (i, o, z) = (at.index, at.joints, M + at.null);
        let dd = self.dist;
        let jp = s.jpinv();
        let out = &mut *self.out;
        let pb = dd.phi[i].transpose() * s.j;
        let gm = jp * dd.l[i].transpose();
        for c in 0..N {
            for r in 0..M {
                self.g[(r, o + c)] = pb[(r, c)];
                out.b[(r, o + c)] = pb[(r, c)];
            }
            for r in 0..K {
                out.b[(z + r, o + c)] = s.w[(r, c)];
            }
        }
        for r in 0..N {
            for c in 0..M {
                out.gamma[(o + r, c)] = gm[(r, c)];
            }
            for c in 0..K {
                out.gamma[(o + r, z + c)] = s.z[(r, c)];
            }
        }
        for k in 1..NA {
            let rows = M * (k - 1);
            let pa = dd.psi[i][k].transpose() * s.j;
            let u = jp * dd.m[k][i].transpose();
            for c in 0..N {
                for r in 0..M {
                    out.a[(rows + r, o + c)] = pa[(r, c)];
                }
            }
            for r in 0..N {
                for c in 0..M {
                    out.upsilon[(o + r, rows + c)] = u[(r, c)];
                }
            }
            self.psi_dot_twist[i][k] = dd.psi_dot[i][k].transpose() * s.tip.twist;
            self.psi_jdqd[i][k] = dd.psi[i][k].transpose() * s.tip.jdqd;
        }
        let c_i = A::bias_trig(&s.q, &s.trig, &s.qd);
        let wq = s.w * s.qd_vec();
        for r in 0..N {
            out.c[o + r] = c_i[r];
        }
        for r in 0..K {
            out.nu[z + r] = wq[r];
            out.bdot_qd[z + r] = s.wdot_qd[r];
        }
        self.phi_jdqd[i] = dd.phi[i].transpose() * s.tip.jdqd;
        self.phi_dot_twist[i] = dd.phi_dot[i].transpose() * s.tip.twist;
    }
}

/// Second pass: `D += blkdiag(D_i)`.
struct ArmInertias<'a, const NT: usize> {
    d: &'a mut SMatrix<f64, NT, NT>,
}

impl<const M: usize, const NT: usize> ArmVisitor<M> for ArmInertias<'_, NT> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let d_i: SMatrix<f64, N, N> = mat_from(&A::mass_matrix_trig(&s.q, &s.trig));
        let o = at.joints;
        for r in 0..N {
            for c in 0..N {
                self.d[(o + r, o + c)] += d_i[(r, c)];
            }
        }
    }
}

impl<const M: usize, const NA: usize, const NT: usize, const NR: usize, const NE: usize>
    ClosedChainMatrices<M, NA> for Matrices<NT, NR, NE>
{
    type Joints = [f64; NT];
    type Nu = SVector<f64, NR>;
    type Eps = SVector<f64, NE>;

    fn assemble<P: Pair<M, NA>>(s: &State<P, M, NA>) -> Self {
        let () = ClosedChain::<P, M, NA>::CHECK;
        let z = SVector::<f64, M>::zeros();
        let mut out = Matrices {
            a: SMatrix::zeros(),
            b: SMatrix::zeros(),
            gamma: SMatrix::zeros(),
            upsilon: SMatrix::zeros(),
            d: SMatrix::zeros(),
            c: SVector::zeros(),
            hm_qd: SVector::zeros(),
            hv: SVector::zeros(),
            adot_qd: SVector::zeros(),
            bdot_qd: SVector::zeros(),
            nu: SVector::zeros(),
        };
        let mut blocks = Blocks {
            dist: &s.dist,
            out: &mut out,
            g: SMatrix::zeros(),
            phi_jdqd: [z; NA],
            phi_dot_twist: [z; NA],
            psi_jdqd: [[z; NA]; NA],
            psi_dot_twist: [[z; NA]; NA],
        };
        <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut blocks);
        let Blocks {
            g,
            phi_jdqd,
            phi_dot_twist,
            psi_jdqd,
            psi_dot_twist,
            ..
        } = blocks;
        let gl = g.transpose() * s.lambda;
        out.d = gl * g;
        <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut ArmInertias { d: &mut out.d });
        // Sums in the order of the two-arm formulas: the arms' `Φᵀ J̇ q̇`, then their `Φ̇ᵀ J q̇`.
        let x = phi_jdqd
            .iter()
            .chain(&phi_dot_twist)
            .skip(1)
            .fold(phi_jdqd[0], |acc, t| acc + t);
        out.hm_qd = gl * x;
        out.hv = g.transpose() * s.y_bias;
        for k in 1..NA {
            let terms = psi_dot_twist
                .iter()
                .chain(&psi_jdqd)
                .map(|per_arm| per_arm[k]);
            let adot = terms.skip(1).fold(psi_dot_twist[0][k], |acc, t| acc + t);
            for r in 0..M {
                out.adot_qd[M * (k - 1) + r] = adot[r];
            }
        }
        for r in 0..M {
            out.bdot_qd[r] = x[r];
            out.nu[r] = s.nu_obj[r];
        }
        out
    }

    fn forward_dynamics(&self, tau: &[f64; NT]) -> ([f64; NT], SVector<f64, NE>, Status) {
        let (qdd, eps, status) = Matrices::forward_dynamics(self, &SVector::from(*tau));
        (qdd.into(), eps, status)
    }
    fn reduced_order(&self, tau: &[f64; NT]) -> (SVector<f64, NR>, SVector<f64, NE>, Status) {
        Matrices::reduced_order(self, &SVector::from(*tau))
    }
    fn control_paper(&self, tau_p: &SVector<f64, NR>, tau_f: &SVector<f64, NE>) -> [f64; NT] {
        Matrices::control_paper(self, tau_p, tau_f).into()
    }
    fn nu(&self) -> SVector<f64, NR> {
        self.nu
    }
    fn view(&self) -> MatricesView<'_> {
        MatricesView {
            a: dense(&self.a),
            b: dense(&self.b),
            gamma: dense(&self.gamma),
            upsilon: dense(&self.upsilon),
            d: dense(&self.d),
            c: self.c.as_slice(),
            hm_qd: self.hm_qd.as_slice(),
            hv: self.hv.as_slice(),
            adot_qd: self.adot_qd.as_slice(),
            bdot_qd: self.bdot_qd.as_slice(),
            nu: self.nu.as_slice(),
        }
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// Assemble the closed-chain matrices of a state ([`ClosedChainMatrices::assemble`]).
    pub fn matrices(s: &State<P, M, NA>) -> P::Matrices {
        <P::Matrices as ClosedChainMatrices<M, NA>>::assemble(s)
    }

    /// Forward dynamics on the matrices of a state (U eq. 48–50): `(q̈, ε, status)`.
    pub fn forward_dynamics(mats: &P::Matrices, tau: &P::Joints) -> (P::Joints, P::Eps, Status) {
        mats.forward_dynamics(tau)
    }

    /// The reduced-order model (U eq. 64–65): `(ν̇, ε, status)`.
    pub fn reduced_order(mats: &P::Matrices, tau: &P::Joints) -> (P::Nu, P::Eps, Status) {
        mats.reduced_order(tau)
    }

    /// The control law in the paper's form (U eq. 66–67), on the matrices of a state.
    pub fn control_paper(mats: &P::Matrices, tau_p: &P::Nu, tau_f: &P::Eps) -> P::Joints {
        mats.control_paper(tau_p, tau_f)
    }
}
