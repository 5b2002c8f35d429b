//! The simulated plant: the closed chain of the pair with optional mismatch against the model the
//! controller uses (object mass and inertia scaled), torque noise and a disturbance wrench on the
//! object.
//!
//! Design: the object enters the closed-chain model only through `Λ = blkdiag(m I, K_c)` and
//! `[−m g; ω × K_c ω]` (U eq. 43–46), both linear in `(m, K_c)` and both stored in the
//! [`State`] (`lambda`, `y_bias`). The plant therefore evaluates the
//! pair's own state and rescales those two fields (and `k_c`) before assembling the matrices, at
//! run time, with no second set of generated constants. A disturbance wrench `w` on the object
//! (at its CM, world) turns the object equation into `Λẍ + y_bias = L f_c + w`, i.e.
//! `y_bias ← y_bias − w`.

use coopdyn_runtime::closed_chain::{Pair, State};
use nalgebra::SVector;

/// Plant parameters (what differs from the controller's model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantParams<const M: usize> {
    /// Factor on the object mass (1 = nominal).
    pub mass_factor: f64,
    /// Factor on the object rotational inertia (1 = nominal).
    pub inertia_factor: f64,
    /// Constant disturbance wrench on the object `[f; n]` at its CM (world, task coordinates).
    pub disturbance: SVector<f64, M>,
    /// Standard deviation of white torque noise added to every joint (N·m or N), drawn once per
    /// step (held with the torque); 0 disables it.
    pub torque_noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl<const M: usize> PlantParams<M> {
    /// The nominal plant: identical to the controller's model, no noise, no disturbance.
    pub fn nominal() -> Self {
        PlantParams {
            mass_factor: 1.0,
            inertia_factor: 1.0,
            disturbance: SVector::zeros(),
            torque_noise: 0.0,
            seed: 1,
        }
    }

    /// `true` when the plant equals the model (no factor, no disturbance, no noise).
    pub fn is_nominal(&self) -> bool {
        self.mass_factor == 1.0
            && self.inertia_factor == 1.0
            && self.disturbance.iter().all(|x| *x == 0.0)
            && self.torque_noise == 0.0
    }

    /// Rescale the object quantities of a state computed with the nominal model into the
    /// plant's, and apply the disturbance. Linear task coordinates are the first 3 (2 when
    /// planar, `M = 3`), angular the rest.
    pub fn apply<P: Pair<M, NA>, const NA: usize>(&self, s: &mut State<P, M, NA>) {
        if self.mass_factor == 1.0
            && self.inertia_factor == 1.0
            && self.disturbance.iter().all(|x| *x == 0.0)
        {
            return;
        }
        let lin = if M == 3 { 2 } else { 3 };
        let f = |i: usize| {
            if i < lin {
                self.mass_factor
            } else {
                self.inertia_factor
            }
        };
        for r in 0..M {
            for c in 0..M {
                // Λ is block diagonal; the blocks scale with their own factor.
                s.lambda[(r, c)] *= if (r < lin) == (c < lin) { f(r) } else { 0.0 };
            }
            s.y_bias[r] = s.y_bias[r] * f(r) - self.disturbance[r];
        }
        s.k_c *= self.inertia_factor;
    }
}

/// Small seeded Gaussian generator (xorshift64* and Box–Muller), `no_std`.
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    state: u64,
    spare: Option<f64>,
}

impl Noise {
    /// New generator (a zero seed is replaced by a fixed constant).
    pub fn new(seed: u64) -> Self {
        Noise {
            state: if seed == 0 {
                0x9E37_79B9_7F4A_7C15
            } else {
                seed
            },
            spare: None,
        }
    }

    fn next_f64(&mut self) -> f64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal sample.
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let u1 = 1.0 - self.next_f64(); // (0, 1]
        let u2 = self.next_f64();
        let r = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = (
            libm::sin(core::f64::consts::TAU * u2),
            libm::cos(core::f64::consts::TAU * u2),
        );
        self.spare = Some(r * s);
        r * c
    }
}
