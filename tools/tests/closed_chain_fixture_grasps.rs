//! Helper (ignored): print arm 2's grasp that closes each fixture chain at its home pose.
mod closed_chain_support;
use closed_chain_support::fixtures::*;
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::reference::{
    kinematics::tip_pose,
    task_jacobian,
    util::{pose_rot, pose_xyz},
};

fn grasp2(a1: &ArmModel, a2: &ArmModel, home: &[f64], planar: bool) {
    let n1 = a1.dof();
    let (p1, r1) = tip_pose(a1, &home[..n1]).unwrap();
    let (p2, r2) = tip_pose(a2, &home[n1..]).unwrap();
    let ro = r1 * pose_rot(&a1.grasp);
    let po = p1 + r1 * pose_xyz(&a1.grasp);
    let gr = r2.transpose() * ro;
    let gx = r2.transpose() * (po - p2);
    println!("tips {p1:?} {p2:?}");
    println!(
        "rot: [[{:e}, {:e}, {:e}], [{:e}, {:e}, {:e}], [{:e}, {:e}, {:e}]], xyz: [{:e}, {:e}, {:e}]",
        gr[(0, 0)],
        gr[(0, 1)],
        gr[(0, 2)],
        gr[(1, 0)],
        gr[(1, 1)],
        gr[(1, 2)],
        gr[(2, 0)],
        gr[(2, 1)],
        gr[(2, 2)],
        gx[0],
        gx[1],
        gx[2]
    );
    for (a, q) in [(a1, &home[..n1]), (a2, &home[n1..])] {
        let j = task_jacobian(a, q, planar).unwrap();
        let sv = j.svd(false, false).singular_values;
        println!("  sv {:?}", sv.as_slice());
    }
}

#[test]
#[ignore]
fn print_grasps() {
    grasp2(&ARM_6A, &ARM_6B, &HOME_66, false);
    grasp2(&ARM_7A, &ARM_7B, &HOME_77, false);
    grasp2(&ARM_SM1, &ARM_SM2, &HOME_SM, true);
    grasp2(&ARM_5, &ARM_3, &HOME_53, true);
}
