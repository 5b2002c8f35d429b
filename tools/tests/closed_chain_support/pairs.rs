//! Reference-backed arm types and the pair instantiations of `ClosedChain`.

use super::fixtures::*;
use crate::reference_arm;
use coopdyn_runtime::closed_chain::{ClosedChain, Matrices, Member, Pair};
use coopdyn_runtime::model::PairModel;
use nalgebra::SVector;

reference_arm!(Arm6A, 6, ARM_6A, G_SPATIAL);
reference_arm!(Arm6B, 6, ARM_6B, G_SPATIAL);
reference_arm!(Arm7A, 7, ARM_7A, G_SPATIAL);
reference_arm!(Arm7B, 7, ARM_7B, G_SPATIAL);
reference_arm!(ArmSm1, 3, ARM_SM1, G_PLANAR);
reference_arm!(ArmSm2, 3, ARM_SM2, G_PLANAR);
reference_arm!(Arm5, 5, ARM_5, G_PLANAR);
reference_arm!(Arm3, 3, ARM_3, G_PLANAR);

/// 6R + 6R spatial pair with distribution kind `K` (see `fixtures::kind`).
pub struct P66<const K: u8>;
impl<const K: u8> Pair<6, 2> for P66<K> {
    const MODEL: PairModel = pair(
        "p66",
        G_SPATIAL,
        false,
        &[ARM_6A, ARM_6B],
        OBJECT,
        K,
        &HOME_66,
    );
    type Arms = (Member<Arm6A, 6, 0>, Member<Arm6B, 6, 0>);
    type Joints = [f64; 12];
    type Nu = SVector<f64, 6>;
    type Eps = SVector<f64, 6>;
    type Matrices = Matrices<12, 6, 6>;
}
pub type Cc66<const K: u8> = ClosedChain<P66<K>, 6, 2>;

/// 7R + 7R redundant spatial pair.
pub struct P77<const K: u8>;
impl<const K: u8> Pair<6, 2> for P77<K> {
    const MODEL: PairModel = pair(
        "p77",
        G_SPATIAL,
        false,
        &[ARM_7A, ARM_7B],
        OBJECT,
        K,
        &HOME_77,
    );
    type Arms = (Member<Arm7A, 7, 1>, Member<Arm7B, 7, 1>);
    type Joints = [f64; 14];
    type Nu = SVector<f64, 8>;
    type Eps = SVector<f64, 6>;
    type Matrices = Matrices<14, 8, 6>;
}
pub type Cc77<const K: u8> = ClosedChain<P77<K>, 6, 2>;

/// Swain–Morris planar 3R + 3R.
pub struct PSm<const K: u8>;
impl<const K: u8> Pair<3, 2> for PSm<K> {
    const MODEL: PairModel = pair(
        "swain_morris",
        G_PLANAR,
        true,
        &[ARM_SM1, ARM_SM2],
        OBJECT_SM,
        K,
        &HOME_SM,
    );
    type Arms = (Member<ArmSm1, 3, 0>, Member<ArmSm2, 3, 0>);
    type Joints = [f64; 6];
    type Nu = SVector<f64, 3>;
    type Eps = SVector<f64, 3>;
    type Matrices = Matrices<6, 3, 3>;
}
pub type CcSm<const K: u8> = ClosedChain<PSm<K>, 3, 2>;

/// Planar 5R + 3R (arm 1 has two redundant degrees).
pub struct P53<const K: u8>;
impl<const K: u8> Pair<3, 2> for P53<K> {
    const MODEL: PairModel = pair(
        "p53",
        G_PLANAR,
        true,
        &[ARM_5, ARM_3],
        OBJECT_P,
        K,
        &HOME_53,
    );
    type Arms = (Member<Arm5, 5, 2>, Member<Arm3, 3, 0>);
    type Joints = [f64; 8];
    type Nu = SVector<f64, 5>;
    type Eps = SVector<f64, 3>;
    type Matrices = Matrices<8, 5, 3>;
}
pub type Cc53<const K: u8> = ClosedChain<P53<K>, 3, 2>;

/// Run `$body` with `$cc` bound to every pair type for distribution kind `$k` (a const u8).
#[macro_export]
macro_rules! for_each_pair {
    ($k:literal, |$cc:ident| $body:block) => {{
        {
            type $cc = $crate::closed_chain_support::pairs::Cc66<$k>;
            $body
        }
        {
            type $cc = $crate::closed_chain_support::pairs::Cc77<$k>;
            $body
        }
        {
            type $cc = $crate::closed_chain_support::pairs::CcSm<$k>;
            $body
        }
        {
            type $cc = $crate::closed_chain_support::pairs::Cc53<$k>;
            $body
        }
    }};
}
