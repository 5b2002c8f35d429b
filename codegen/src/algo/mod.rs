//! The algorithms, run symbolically over `sym` expressions, one file per algorithm. Each takes the
//! frozen model (`crate::model`) and symbolic joint variables and returns expressions; the URDF's
//! numbers enter as literals, so structural zeros fold away as the formulas are built.

pub mod closed_chain;
pub mod crba;
pub mod jacobian;
pub mod kinematics;
pub mod mount;
pub mod rnea;
pub mod spatial;

use crate::sym::{Expr, input};

/// Argument slots of the per-arm kernels.
pub const SLOT_Q: u16 = 0;
pub const SLOT_QD: u16 = 1;
pub const SLOT_QDD: u16 = 2;
/// `sin q_k` and `cos q_k` given as inputs (kernels that share one `sincos` per joint per tick).
pub const SLOT_SIN: u16 = 3;
pub const SLOT_COS: u16 = 4;

/// Symbolic joint variables of one arm: `q`, `q̇`, `q̈` (the kernel arguments `q`, `qd`, `qdd`)
/// and the sine and cosine of each joint angle, either computed from `q` or given as inputs.
#[derive(Clone, Debug)]
pub struct JointVars {
    pub q: Vec<Expr>,
    pub qd: Vec<Expr>,
    pub qdd: Vec<Expr>,
    pub sin: Vec<Expr>,
    pub cos: Vec<Expr>,
}

impl JointVars {
    /// Variables whose trigonometry is computed from `q` inside the kernel.
    pub fn new(n: usize) -> JointVars {
        let q: Vec<Expr> = (0..n).map(|k| input(SLOT_Q, k)).collect();
        JointVars {
            sin: q.iter().map(|x| x.sin()).collect(),
            cos: q.iter().map(|x| x.cos()).collect(),
            q,
            qd: (0..n).map(|k| input(SLOT_QD, k)).collect(),
            qdd: (0..n).map(|k| input(SLOT_QDD, k)).collect(),
        }
    }

    /// Variables whose `sin q_k`, `cos q_k` are kernel arguments (`sin_q`, `cos_q`).
    pub fn with_trig_inputs(n: usize) -> JointVars {
        JointVars {
            sin: (0..n).map(|k| input(SLOT_SIN, k)).collect(),
            cos: (0..n).map(|k| input(SLOT_COS, k)).collect(),
            ..JointVars::new(n)
        }
    }

    /// `d/dt` of an input: `q → q̇`, `sin q → cos q · q̇`, `cos q → −sin q · q̇`; `q̇` and `q̈`
    /// are treated as independent of time (the derivative is "along q̇").
    pub fn input_rate(&self, i: crate::sym::Input) -> Expr {
        let k = i.index as usize;
        match i.slot {
            SLOT_Q => self.qd[k],
            SLOT_SIN => self.cos[k] * self.qd[k],
            SLOT_COS => -(self.sin[k] * self.qd[k]),
            _ => crate::sym::c(0.0),
        }
    }
}
