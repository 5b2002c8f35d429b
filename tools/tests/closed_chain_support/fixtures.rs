//! Hand-written const arm and pair fixtures (made-up but physically valid numbers).
//! Arm 2's grasp of each pair was computed once from the home configuration
//! (`closed_chain_fixture_grasps` prints them) so that the chain closes at `home`.

use coopdyn_runtime::model::{
    ArmModel, Distribution, Inertia, JointKind, JointModel, PairModel, Pose,
};

pub const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// Rz(π).
pub const RZ_PI: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]];

pub const fn at(xyz: [f64; 3]) -> Pose {
    Pose { rot: I3, xyz }
}

pub const fn body(mass: f64, com: [f64; 3], d: [f64; 3], off: f64) -> Inertia {
    Inertia {
        mass,
        com,
        inertia: [[d[0], off, 0.0], [off, d[1], -off], [0.0, -off, d[2]]],
    }
}

pub const fn rev(name: &'static str, xyz: [f64; 3], axis: [f64; 3], b: Inertia) -> JointModel {
    JointModel {
        name,
        kind: JointKind::Revolute,
        origin: at(xyz),
        axis,
        limits: None,
        effort: None,
        velocity: None,
        body: b,
    }
}

pub const fn kind(k: u8) -> Distribution {
    match k {
        0 => Distribution::MasterSlave,
        1 => Distribution::Weighted { c: &[0.5, 0.5] },
        2 => Distribution::Weighted { c: &[0.3, 0.7] },
        3 => Distribution::Orthogonal,
        _ => Distribution::NoSqueeze,
    }
}

pub const KIND_IDS: [u8; 5] = [0, 1, 2, 3, 4];

pub const G_SPATIAL: [f64; 3] = [0.0, 0.0, -9.81];
pub const G_PLANAR: [f64; 3] = [0.0, -9.81, 0.0];

const A48: [f64; 3] = [0.48, 0.6, 0.64];
const A68: [f64; 3] = [0.6, 0.8, 0.0];
const A06: [f64; 3] = [0.0, 0.6, 0.8];

pub const JOINTS_6R: [JointModel; 6] = [
    rev(
        "j1",
        [0.0, 0.0, 0.15],
        [0.0, 0.0, 1.0],
        body(3.0, [0.0, 0.01, 0.05], [0.03, 0.03, 0.02], 0.002),
    ),
    rev(
        "j2",
        [0.0, 0.08, 0.12],
        [0.0, 1.0, 0.0],
        body(4.0, [0.0, 0.0, 0.2], [0.12, 0.11, 0.02], 0.003),
    ),
    rev(
        "j3",
        [0.02, 0.0, 0.40],
        A06,
        body(2.5, [0.15, 0.0, 0.0], [0.01, 0.05, 0.05], 0.001),
    ),
    rev(
        "j4",
        [0.35, 0.0, 0.03],
        [1.0, 0.0, 0.0],
        body(1.2, [0.03, 0.0, 0.0], [0.004, 0.005, 0.005], 0.0004),
    ),
    rev(
        "j5",
        [0.06, 0.01, 0.0],
        A68,
        body(0.8, [0.02, 0.0, 0.01], [0.002, 0.002, 0.002], 0.0002),
    ),
    rev(
        "j6",
        [0.08, 0.0, 0.02],
        A48,
        body(0.5, [0.01, 0.0, 0.0], [0.001, 0.001, 0.0012], 0.0001),
    ),
];

pub const JOINTS_7R: [JointModel; 7] = [
    rev(
        "j1",
        [0.0, 0.0, 0.12],
        [0.0, 0.0, 1.0],
        body(3.0, [0.0, 0.0, 0.05], [0.03, 0.03, 0.02], 0.002),
    ),
    rev(
        "j2",
        [0.0, 0.0, 0.10],
        [0.0, 1.0, 0.0],
        body(3.0, [0.0, 0.0, 0.1], [0.05, 0.05, 0.01], 0.002),
    ),
    rev(
        "j3",
        [0.0, 0.03, 0.25],
        [0.0, 0.0, 1.0],
        body(2.5, [0.0, 0.0, 0.1], [0.04, 0.04, 0.01], 0.001),
    ),
    rev(
        "j4",
        [0.05, 0.0, 0.22],
        A06,
        body(2.0, [0.1, 0.0, 0.0], [0.01, 0.03, 0.03], 0.001),
    ),
    rev(
        "j5",
        [0.25, 0.0, 0.02],
        [1.0, 0.0, 0.0],
        body(1.2, [0.05, 0.0, 0.0], [0.004, 0.006, 0.006], 0.0004),
    ),
    rev(
        "j6",
        [0.08, 0.0, 0.0],
        A68,
        body(0.8, [0.02, 0.0, 0.0], [0.002, 0.002, 0.002], 0.0002),
    ),
    rev(
        "j7",
        [0.07, 0.01, 0.0],
        A48,
        body(0.4, [0.01, 0.0, 0.01], [0.001, 0.001, 0.001], 0.0001),
    ),
];

const fn planar_link(name: &'static str, x: f64, len: f64, mass: f64, izz: f64) -> JointModel {
    rev(
        name,
        [x, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        Inertia {
            mass,
            com: [len * 0.5, 0.0, 0.0],
            inertia: [[0.01, 0.0, 0.0], [0.0, izz, 0.0], [0.0, 0.0, izz]],
        },
    )
}

/// Swain–Morris link (SPEC.md §4): 1 m, 1 kg, 0.33 kg·m², CoM mid-link.
pub const JOINTS_SM: [JointModel; 3] = [
    planar_link("j1", 0.0, 1.0, 1.0, 0.33),
    planar_link("j2", 1.0, 1.0, 1.0, 0.33),
    planar_link("j3", 1.0, 1.0, 1.0, 0.33),
];

pub const JOINTS_5R: [JointModel; 5] = [
    planar_link("j1", 0.0, 0.5, 1.0, 0.03),
    planar_link("j2", 0.5, 0.5, 0.9, 0.025),
    planar_link("j3", 0.5, 0.45, 0.8, 0.02),
    planar_link("j4", 0.45, 0.4, 0.6, 0.015),
    planar_link("j5", 0.4, 0.3, 0.4, 0.01),
];

pub const JOINTS_3R: [JointModel; 3] = [
    planar_link("j1", 0.0, 0.8, 1.2, 0.07),
    planar_link("j2", 0.8, 0.7, 1.0, 0.05),
    planar_link("j3", 0.7, 0.5, 0.7, 0.02),
];

pub const fn arm(base: Pose, joints: &'static [JointModel], tip: Pose, grasp: Pose) -> ArmModel {
    ArmModel {
        base_link: "base",
        tip_link: "tip",
        base_pose: base,
        joints,
        tip,
        grasp,
    }
}

pub const OBJECT: Inertia = Inertia {
    mass: 2.0,
    com: [0.0; 3],
    inertia: [
        [0.03, 0.001, -0.002],
        [0.001, 0.025, 0.0015],
        [-0.002, 0.0015, 0.01],
    ],
};

pub const fn pair(
    name: &'static str,
    gravity: [f64; 3],
    planar: bool,
    arms: &'static [ArmModel],
    object: Inertia,
    k: u8,
    home: &'static [f64],
) -> PairModel {
    PairModel {
        name,
        gravity,
        planar,
        arms,
        object,
        distribution: kind(k),
        home: Some(home),
        base: None,
    }
}

// ---- 6R + 6R spatial -------------------------------------------------------------------------
pub const HOME_66: [f64; 12] = [
    0.3, 0.5, -0.8, 0.4, 0.6, -0.3, -0.2, 0.6, -0.7, 0.5, -0.4, 0.5,
];
pub const ARM_6A: ArmModel = arm(
    at([-0.45, 0.0, 0.0]),
    &JOINTS_6R,
    at([0.1, 0.0, 0.0]),
    at([0.12, 0.02, 0.05]),
);
pub const GRASP_6B: Pose = Pose {
    rot: [
        [
            -9.293305127219519e-1,
            -8.983187775801803e-2,
            -3.5815503886225347e-1,
        ],
        [
            -1.5537671094143835e-1,
            -7.847656807238739e-1,
            6.000007533787068e-1,
        ],
        [
            -3.3496697720965635e-1,
            6.132479597165112e-1,
            7.153489107299753e-1,
        ],
    ],
    xyz: [
        -7.97391804305617e-1,
        1.278962424774049e-1,
        -5.158237193766224e-2,
    ],
};
pub const ARM_6B: ArmModel = arm(
    Pose {
        rot: RZ_PI,
        xyz: [0.45, 0.05, 0.0],
    },
    &JOINTS_6R,
    at([0.1, 0.0, 0.0]),
    GRASP_6B,
);

// ---- 7R + 7R spatial (redundant) ------------------------------------------------------------
pub const HOME_77: [f64; 14] = [
    0.2, 0.5, -0.3, -0.9, 0.4, 0.6, -0.2, -0.1, 0.6, 0.4, -0.8, -0.3, 0.5, 0.3,
];
pub const ARM_7A: ArmModel = arm(
    at([-0.45, 0.0, 0.0]),
    &JOINTS_7R,
    at([0.08, 0.0, 0.0]),
    at([0.1, -0.02, 0.04]),
);
pub const GRASP_7B: Pose = Pose {
    rot: [
        [
            -5.277667587034283e-1,
            -6.713241303184911e-1,
            -5.203711756619489e-1,
        ],
        [
            3.340357418507668e-1,
            -7.273192914440917e-1,
            5.995221192412103e-1,
        ],
        [
            -7.809496600766821e-1,
            1.4258527394294887e-1,
            6.081011988811804e-1,
        ],
    ],
    xyz: [
        -5.819340823916302e-1,
        2.839661068490382e-1,
        -2.856884340158402e-1,
    ],
};
pub const ARM_7B: ArmModel = arm(
    Pose {
        rot: RZ_PI,
        xyz: [0.45, 0.0, 0.0],
    },
    &JOINTS_7R,
    at([0.08, 0.0, 0.0]),
    GRASP_7B,
);

// ---- Swain–Morris planar 3R + 3R (SPEC.md §4) ------------------------------------------------
const DEG: f64 = core::f64::consts::PI / 180.0;
pub const HOME_SM: [f64; 6] = [
    -60.0 * DEG,
    -60.0 * DEG,
    -60.0 * DEG,
    -120.0 * DEG,
    60.0 * DEG,
    60.0 * DEG,
];
pub const ARM_SM1: ArmModel = arm(
    at([1.5, 0.0, 0.0]),
    &JOINTS_SM,
    at([1.0, 0.0, 0.0]),
    Pose {
        rot: RZ_PI,
        xyz: [0.5, 0.0, 0.0],
    },
);
pub const ARM_SM2: ArmModel = arm(
    at([-1.5, 0.0, 0.0]),
    &JOINTS_SM,
    at([1.0, 0.0, 0.0]),
    at([0.5, 0.0, 0.0]),
);
pub const OBJECT_SM: Inertia = Inertia {
    mass: 2.0,
    com: [0.0; 3],
    inertia: [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.5]],
};

// ---- planar 5R + 3R (arm 1 doubly redundant) -------------------------------------------------
pub const HOME_53: [f64; 8] = [-1.3, -0.4, -0.5, -0.3, -0.4, -2.0, 0.9, 0.7];
pub const ARM_5: ArmModel = arm(
    at([1.2, 0.0, 0.0]),
    &JOINTS_5R,
    at([0.3, 0.0, 0.0]),
    at([0.25, 0.05, 0.0]),
);
pub const GRASP_3: Pose = Pose {
    rot: [
        [-8.01143615546934e-1, 5.984721441039565e-1, 0.0],
        [-5.984721441039565e-1, -8.01143615546934e-1, 0.0],
        [0.0, 0.0, 1.0],
    ],
    xyz: [9.28186104998991e-1, 1.5904069692875028e-1, 0.0],
};
pub const ARM_3: ArmModel = arm(
    at([-1.2, 0.0, 0.0]),
    &JOINTS_3R,
    at([0.5, 0.0, 0.0]),
    GRASP_3,
);
pub const OBJECT_P: Inertia = Inertia {
    mass: 1.5,
    com: [0.0; 3],
    inertia: [[0.05, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.2]],
};
