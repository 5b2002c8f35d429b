//! The base's pose and twist and what they do to the arms (SPEC.md §6): the generated kernels of
//! a moving pair work in the base body frame; [`BaseFrame`] takes their outputs to the world
//! (tip pose, `J`, `J̇ q̇` with the base's twist included, `X_i v_b`), the base's world motion
//! into the base frame ([`BaseMotion`]), and the base's share of the inertia and the momentum.

use crate::arm::{BaseMotion, TipKinematics};
use crate::closed_chain::linalg::{expand_vec, restrict_vec, skew, task_index};
use crate::model::Inertia;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// The base's state (SPEC.md §6): position `p_b` and rotation `R_b` (world `<-` base), absolute,
/// and its twist `v_b = [v; ω]` world-aligned at the base CM (`[v_x, v_y, ω_z]` for planar pairs,
/// `M = 3`, whose base moves in the plane: `p_b = [x, y, 0]`, `R_b = Rz(θ)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseState<const M: usize> {
    pub p: [f64; 3],
    /// Row-major.
    pub rot: [[f64; 3]; 3],
    pub twist: SVector<f64, M>,
}

impl<const M: usize> BaseState<M> {
    /// At rest at pose `(p, rot)`.
    pub fn at_rest(p: [f64; 3], rot: [[f64; 3]; 3]) -> Self {
        BaseState {
            p,
            rot,
            twist: SVector::zeros(),
        }
    }

    /// Every entry finite.
    pub fn is_finite(&self) -> bool {
        self.p
            .iter()
            .chain(self.rot.iter().flatten())
            .all(|x| x.is_finite())
            && self.twist.iter().all(|x| x.is_finite())
    }
}

/// [`BaseState`] in the form the layer computes with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseFrame {
    pub p: Vector3<f64>,
    pub rot: Matrix3<f64>,
    /// Linear velocity of the base CM (world).
    pub v: Vector3<f64>,
    /// Angular velocity (world).
    pub w: Vector3<f64>,
}

impl BaseFrame {
    /// At the identity pose, at rest.
    pub const IDENTITY: BaseFrame = BaseFrame {
        p: Vector3::new(0.0, 0.0, 0.0),
        rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        v: Vector3::new(0.0, 0.0, 0.0),
        w: Vector3::new(0.0, 0.0, 0.0),
    };

    /// From a base state (a planar twist embedded: `[v_x, v_y, 0]`, `[0, 0, ω_z]`).
    pub fn of<const M: usize>(b: &BaseState<M>) -> BaseFrame {
        let t = expand_vec(&b.twist);
        BaseFrame {
            p: Vector3::from(b.p),
            rot: Matrix3::from_fn(|i, j| b.rot[i][j]),
            v: Vector3::new(t[0], t[1], t[2]),
            w: Vector3::new(t[3], t[4], t[5]),
        }
    }

    /// Takes an arm's tip kinematics from the base frame to the world, in place: `p ← p_b + R p`,
    /// `rot ← R rot`, `J ← blockdiag(R, R) J`, and `J̇ q̇` becomes the tip's classical acceleration
    /// with `q̈ = 0`, `v̇_b = 0` and the base moving with its twist (d = `p − p_b`, `u`, `ω_r` the
    /// tip's velocity and angular velocity relative to the base, world axes):
    /// `[R a + ω × (ω × d) + 2 ω × u; R α + ω × ω_r]`.
    #[inline(always)]
    pub fn place<const N: usize>(&self, kin: &mut TipKinematics<N>, qd: &[f64; N]) {
        let r = &self.rot;
        let p = self.p + r * Vector3::from(kin.p);
        let rot = r * Matrix3::from_fn(|i, j| kin.rot[i][j]);
        let (mut u, mut wr) = (Vector3::zeros(), Vector3::zeros());
        for c in 0..N {
            for half in [0, 3] {
                let col = r * Vector3::new(
                    kin.jacobian[half][c],
                    kin.jacobian[half + 1][c],
                    kin.jacobian[half + 2][c],
                );
                for k in 0..3 {
                    kin.jacobian[half + k][c] = col[k];
                }
                if half == 0 {
                    u += col * qd[c];
                } else {
                    wr += col * qd[c];
                }
            }
        }
        let d = p - self.p;
        let w = &self.w;
        let a = r * Vector3::new(
            kin.jacobian_dot_qd[0],
            kin.jacobian_dot_qd[1],
            kin.jacobian_dot_qd[2],
        ) + w.cross(&w.cross(&d))
            + w.cross(&u) * 2.0;
        let al = r * Vector3::new(
            kin.jacobian_dot_qd[3],
            kin.jacobian_dot_qd[4],
            kin.jacobian_dot_qd[5],
        ) + w.cross(&wr);
        kin.p = p.into();
        kin.rot = core::array::from_fn(|i| core::array::from_fn(|j| rot[(i, j)]));
        kin.jacobian_dot_qd = [a[0], a[1], a[2], al[0], al[1], al[2]];
    }

    /// `X_i v_b = [v + ω × (p − p_b); ω]`: the twist the base gives a point `p` (world), task
    /// coordinates.
    #[inline(always)]
    pub fn twist_at<const M: usize>(&self, p: &[f64; 3]) -> SVector<f64, M> {
        let d = Vector3::from(*p) - self.p;
        let v = self.v + self.w.cross(&d);
        restrict_vec(&Vector6::new(
            v[0], v[1], v[2], self.w[0], self.w[1], self.w[2],
        ))
    }

    /// `X_i x = [x_v + x_ω × (p − p_b); x_ω]` for a base twist or classical acceleration `x`
    /// (task coordinates): what the base's motion alone gives point `p`, without the
    /// velocity-product terms.
    #[inline(always)]
    pub fn transport_apply<const M: usize>(
        &self,
        p: &[f64; 3],
        x: &SVector<f64, M>,
    ) -> SVector<f64, M> {
        let t = expand_vec(x);
        let d = Vector3::from(*p) - self.p;
        let w = Vector3::new(t[3], t[4], t[5]);
        let v = Vector3::new(t[0], t[1], t[2]) + w.cross(&d);
        restrict_vec(&Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]))
    }

    /// `X_i` (M×M, task coordinates of `[[I, −S(p − p_b)], [0, I]]`): tip twist = `X_i v_b + J_i q̇_i`.
    pub fn transport<const M: usize>(&self, p: &[f64; 3]) -> SMatrix<f64, M, M> {
        let d = Vector3::from(*p) - self.p;
        let s = skew(&d);
        SMatrix::from_fn(|i, j| {
            let (a, b) = (task_index::<M>(i), task_index::<M>(j));
            let id = if a == b { 1.0 } else { 0.0 };
            if a < 3 && b >= 3 {
                -s[(a, b - 3)]
            } else if (a < 3) == (b < 3) {
                id
            } else {
                0.0
            }
        })
    }

    /// `X_iᵀ f = [f; n + (p − p_b) × f]`: a wrench about point `p` as one about the base CM.
    #[inline(always)]
    pub fn wrench_to_base<const M: usize>(
        &self,
        p: &[f64; 3],
        f: &SVector<f64, M>,
    ) -> SVector<f64, M> {
        let w = expand_vec(f);
        let (force, n) = (
            Vector3::new(w[0], w[1], w[2]),
            Vector3::new(w[3], w[4], w[5]),
        );
        let n = n + (Vector3::from(*p) - self.p).cross(&force);
        restrict_vec(&Vector6::new(
            force[0], force[1], force[2], n[0], n[1], n[2],
        ))
    }

    /// The base motion the floating kernels take, for a classical base acceleration `acc`
    /// (`[v̇; ω̇]`, world, task coordinates) and gravity `g`: `[Rᵀω; Rᵀω̇; Rᵀ(v̇ − g)]`.
    #[inline(always)]
    pub fn motion<const M: usize>(&self, acc: &SVector<f64, M>, g: &[f64; 3]) -> BaseMotion {
        let a = expand_vec(acc);
        let rt = self.rot.transpose();
        let w = rt * self.w;
        let wd = rt * Vector3::new(a[3], a[4], a[5]);
        let lin = rt * Vector3::new(a[0] - g[0], a[1] - g[1], a[2] - g[2]);
        BaseMotion {
            w: w.into(),
            wd: wd.into(),
            a: lin.into(),
        }
    }

    /// A base-axes wrench `[f; n]` (6) in world axes, task coordinates.
    #[inline(always)]
    pub fn wrench_to_world<const M: usize>(&self, w: &Vector6<f64>) -> SVector<f64, M> {
        let f = self.rot * Vector3::new(w[0], w[1], w[2]);
        let n = self.rot * Vector3::new(w[3], w[4], w[5]);
        restrict_vec(&Vector6::new(f[0], f[1], f[2], n[0], n[1], n[2]))
    }
}

/// A rigid body's inertia about a frame origin, `(m, h = m c, I_o)` (what CRBA composites are).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OriginInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub io: Matrix3<f64>,
}

impl OriginInertia {
    /// From mass properties about the CM (`com`, `inertia` in the body frame), parallel axis.
    pub fn from_model(b: &Inertia) -> OriginInertia {
        let c = Vector3::from(b.com);
        let ic = Matrix3::from_fn(|i, j| b.inertia[i][j]);
        OriginInertia {
            m: b.mass,
            h: c * b.mass,
            io: ic + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * b.mass,
        }
    }

    /// The sum of two bodies about the same origin.
    pub fn add(&self, o: &OriginInertia) -> OriginInertia {
        OriginInertia {
            m: self.m + o.m,
            h: self.h + o.h,
            io: self.io + o.io,
        }
    }

    /// The same body in axes rotated by `r` (new <- old), same origin.
    pub fn rotated(&self, r: &Matrix3<f64>) -> OriginInertia {
        OriginInertia {
            m: self.m,
            h: r * self.h,
            io: r * self.io * r.transpose(),
        }
    }

    /// The spatial inertia `[[m I, −S(h)], [S(h), I_o]]` (momentum `[p; L]` = it times `[v; ω]`),
    /// task coordinates.
    pub fn spatial<const M: usize>(&self) -> SMatrix<f64, M, M> {
        let s = skew(&self.h);
        SMatrix::from_fn(|i, j| {
            let (a, b) = (task_index::<M>(i), task_index::<M>(j));
            match (a < 3, b < 3) {
                (true, true) => {
                    if a == b {
                        self.m
                    } else {
                        0.0
                    }
                }
                (true, false) => -s[(a, b - 3)],
                (false, true) => s[(a - 3, b)],
                (false, false) => self.io[(a - 3, b - 3)],
            }
        })
    }

    /// The net wrench `[m a + ω̇ × h + ω × (ω × h); I_o ω̇ + ω × I_o ω + h × a]` that moves the body
    /// with angular velocity `w`, angular acceleration `wd` and origin acceleration `a` (minus
    /// gravity), same axes (Newton–Euler about the origin).
    pub fn wrench(&self, m: &BaseMotion) -> Vector6<f64> {
        let (w, wd, a) = (Vector3::from(m.w), Vector3::from(m.wd), Vector3::from(m.a));
        let f = a * self.m + wd.cross(&self.h) + w.cross(&w.cross(&self.h));
        let n = self.io * wd + w.cross(&(self.io * w)) + self.h.cross(&a);
        Vector6::new(f[0], f[1], f[2], n[0], n[1], n[2])
    }
}
