//! Pairs of three and four reference-backed arms (`Pair<M, 3>`, `Pair<M, 4>`) on the const models of
//! [`super::n_arm_models`] (the reference fixtures' N-arm groups, `reference_fixtures/n_arms.rs`),
//! with distribution kind `K` (see [`kind_n`]).

use super::n_arm_models::*;
use crate::reference_arm;
use coopdyn_runtime::closed_chain::{ClosedChain, Matrices, Member, Pair};
use coopdyn_runtime::model::{Distribution, PairModel};
use nalgebra::SVector;

const W3_UNIFORM: [f64; 3] = [1.0 / 3.0; 3];
const W3_UNEVEN: [f64; 3] = [1.0 / 6.0, 2.0 / 6.0, 3.0 / 6.0];
const W3_ZERO: [f64; 3] = [1.0 / 2.0, 1.0 / 2.0, 0.0];
const W4_UNIFORM: [f64; 4] = [1.0 / 4.0; 4];
const W4_UNEVEN: [f64; 4] = [1.0 / 10.0, 2.0 / 10.0, 3.0 / 10.0, 4.0 / 10.0];
const W4_ZERO: [f64; 4] = [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.0];

/// Distribution kind `k` for `n` (3 or 4) arms, in the order of the reference fixtures'
/// `kinds_for(n)` (same weights, bit for bit): 0 master_slave, 1 weighted uniform, 2 weighted
/// uneven (`c_i ∝ i`), 3 weighted with the last weight zero, 4 orthogonal, 5 no_squeeze.
pub const fn kind_n(n: usize, k: u8) -> Distribution {
    let three = n == 3;
    match k {
        0 => Distribution::MasterSlave,
        1 => Distribution::Weighted {
            c: if three { &W3_UNIFORM } else { &W4_UNIFORM },
        },
        2 => Distribution::Weighted {
            c: if three { &W3_UNEVEN } else { &W4_UNEVEN },
        },
        3 => Distribution::Weighted {
            c: if three { &W3_ZERO } else { &W4_ZERO },
        },
        4 => Distribution::Orthogonal,
        _ => Distribution::NoSqueeze,
    }
}

/// Every kind of [`kind_n`].
pub const KIND_IDS_N: [u8; 6] = [0, 1, 2, 3, 4, 5];

// ---- G3R ----
reference_arm!(G3rA1, 6, G3R_ARMS[0], G3R_GRAVITY);
reference_arm!(G3rA2, 6, G3R_ARMS[1], G3R_GRAVITY);
reference_arm!(G3rA3, 6, G3R_ARMS[2], G3R_GRAVITY);

/// Three non-redundant spatial arms, 6R + 6R + 6R (18 joints).
pub struct G3r<const K: u8>;
impl<const K: u8> Pair<6, 3> for G3r<K> {
    const MODEL: PairModel = PairModel {
        name: G3R_NAME,
        gravity: G3R_GRAVITY,
        planar: false,
        arms: &G3R_ARMS,
        object: G3R_OBJECT,
        distribution: kind_n(3, K),
        home: Some(&G3R_HOME),
        base: None,
    };
    type Arms = (
        Member<G3rA1, 6, 0>,
        Member<G3rA2, 6, 0>,
        Member<G3rA3, 6, 0>,
    );
    type Joints = [f64; 18];
    type Nu = SVector<f64, 6>;
    type Eps = SVector<f64, 12>;
    type Matrices = Matrices<18, 6, 12>;
}
pub type Cc3r<const K: u8> = ClosedChain<G3r<K>, 6, 3>;

// ---- G3S ----
reference_arm!(G3sA1, 6, G3S_ARMS[0], G3S_GRAVITY);
reference_arm!(G3sA2, 7, G3S_ARMS[1], G3S_GRAVITY);
reference_arm!(G3sA3, 7, G3S_ARMS[2], G3S_GRAVITY);

/// Three spatial arms, 6R + RRPRRRR + 7R (20 joints; two redundant arms, one with a prismatic joint).
pub struct G3s<const K: u8>;
impl<const K: u8> Pair<6, 3> for G3s<K> {
    const MODEL: PairModel = PairModel {
        name: G3S_NAME,
        gravity: G3S_GRAVITY,
        planar: false,
        arms: &G3S_ARMS,
        object: G3S_OBJECT,
        distribution: kind_n(3, K),
        home: Some(&G3S_HOME),
        base: None,
    };
    type Arms = (
        Member<G3sA1, 6, 0>,
        Member<G3sA2, 7, 1>,
        Member<G3sA3, 7, 1>,
    );
    type Joints = [f64; 20];
    type Nu = SVector<f64, 8>;
    type Eps = SVector<f64, 12>;
    type Matrices = Matrices<20, 8, 12>;
}
pub type Cc3s<const K: u8> = ClosedChain<G3s<K>, 6, 3>;

// ---- G4S ----
reference_arm!(G4sA1, 6, G4S_ARMS[0], G4S_GRAVITY);
reference_arm!(G4sA2, 7, G4S_ARMS[1], G4S_GRAVITY);
reference_arm!(G4sA3, 6, G4S_ARMS[2], G4S_GRAVITY);
reference_arm!(G4sA4, 7, G4S_ARMS[3], G4S_GRAVITY);

/// Four spatial arms, 6R + 7R + 6R + RRPRRRR (26 joints).
pub struct G4s<const K: u8>;
impl<const K: u8> Pair<6, 4> for G4s<K> {
    const MODEL: PairModel = PairModel {
        name: G4S_NAME,
        gravity: G4S_GRAVITY,
        planar: false,
        arms: &G4S_ARMS,
        object: G4S_OBJECT,
        distribution: kind_n(4, K),
        home: Some(&G4S_HOME),
        base: None,
    };
    type Arms = (
        Member<G4sA1, 6, 0>,
        Member<G4sA2, 7, 1>,
        Member<G4sA3, 6, 0>,
        Member<G4sA4, 7, 1>,
    );
    type Joints = [f64; 26];
    type Nu = SVector<f64, 8>;
    type Eps = SVector<f64, 18>;
    type Matrices = Matrices<26, 8, 18>;
}
pub type Cc4s<const K: u8> = ClosedChain<G4s<K>, 6, 4>;

// ---- G3P ----
reference_arm!(G3pA1, 4, G3P_ARMS[0], G3P_GRAVITY);
reference_arm!(G3pA2, 3, G3P_ARMS[1], G3P_GRAVITY);
reference_arm!(G3pA3, 3, G3P_ARMS[2], G3P_GRAVITY);

/// Three planar arms, 4R + 3R + 3R (10 joints; arm 1 redundant).
pub struct G3p<const K: u8>;
impl<const K: u8> Pair<3, 3> for G3p<K> {
    const MODEL: PairModel = PairModel {
        name: G3P_NAME,
        gravity: G3P_GRAVITY,
        planar: true,
        arms: &G3P_ARMS,
        object: G3P_OBJECT,
        distribution: kind_n(3, K),
        home: Some(&G3P_HOME),
        base: None,
    };
    type Arms = (
        Member<G3pA1, 4, 1>,
        Member<G3pA2, 3, 0>,
        Member<G3pA3, 3, 0>,
    );
    type Joints = [f64; 10];
    type Nu = SVector<f64, 4>;
    type Eps = SVector<f64, 6>;
    type Matrices = Matrices<10, 4, 6>;
}
pub type Cc3p<const K: u8> = ClosedChain<G3p<K>, 3, 3>;

// ---- G4P ----
reference_arm!(G4pA1, 4, G4P_ARMS[0], G4P_GRAVITY);
reference_arm!(G4pA2, 3, G4P_ARMS[1], G4P_GRAVITY);
reference_arm!(G4pA3, 3, G4P_ARMS[2], G4P_GRAVITY);
reference_arm!(G4pA4, 4, G4P_ARMS[3], G4P_GRAVITY);

/// Four planar arms, 4R + 3R + 3R + 4R (14 joints; arms 1 and 4 redundant).
pub struct G4p<const K: u8>;
impl<const K: u8> Pair<3, 4> for G4p<K> {
    const MODEL: PairModel = PairModel {
        name: G4P_NAME,
        gravity: G4P_GRAVITY,
        planar: true,
        arms: &G4P_ARMS,
        object: G4P_OBJECT,
        distribution: kind_n(4, K),
        home: Some(&G4P_HOME),
        base: None,
    };
    type Arms = (
        Member<G4pA1, 4, 1>,
        Member<G4pA2, 3, 0>,
        Member<G4pA3, 3, 0>,
        Member<G4pA4, 4, 1>,
    );
    type Joints = [f64; 14];
    type Nu = SVector<f64, 5>;
    type Eps = SVector<f64, 9>;
    type Matrices = Matrices<14, 5, 9>;
}
pub type Cc4p<const K: u8> = ClosedChain<G4p<K>, 3, 4>;
