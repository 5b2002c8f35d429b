//! Mass properties: moving a link's `<inertial>` into a body frame and combining several with the
//! parallel-axis theorem.

use super::frames::{M3, compose, mat_mul, transpose};
use crate::model::{Inertia, Pose};
use crate::urdf::Inertial;

/// Accumulates point-free rigid bodies expressed in one common frame.
#[derive(Clone, Debug, Default)]
pub struct Lump {
    /// (mass, com, inertia about com), all in the common frame.
    parts: Vec<(f64, [f64; 3], M3)>,
}

impl Lump {
    /// Adds `inertial`, given in a link frame whose pose in the common frame is `frame_link`.
    pub fn add(&mut self, frame_link: &Pose, inertial: &Inertial) {
        if inertial.mass == 0.0 {
            return; // massless (zero inertia too: checked when the URDF was read)
        }
        let t = compose(frame_link, &inertial.origin);
        let rotated = mat_mul(&t.rot, &mat_mul(&inertial.inertia, &transpose(&t.rot)));
        self.parts.push((inertial.mass, t.xyz, rotated));
    }

    /// Adds a body's mass properties, given in a frame whose pose in the common frame is `frame`.
    pub fn add_body(&mut self, frame: &Pose, body: &crate::model::Inertia) {
        let origin = Pose {
            rot: Pose::IDENTITY.rot,
            xyz: body.com,
        };
        let inertial = Inertial {
            mass: body.mass,
            origin,
            inertia: body.inertia,
        };
        self.add(frame, &inertial);
    }

    /// The combined mass, centre of mass and inertia about it (zero for no mass).
    #[allow(clippy::needless_range_loop)]
    pub fn total(&self) -> Inertia {
        let mass: f64 = self.parts.iter().map(|p| p.0).sum();
        if mass == 0.0 {
            return Inertia {
                mass: 0.0,
                com: [0.0; 3],
                inertia: [[0.0; 3]; 3],
            };
        }
        let mut com = [0.0; 3];
        for (m, c, _) in &self.parts {
            for k in 0..3 {
                com[k] += m * c[k];
            }
        }
        let com = com.map(|v| v / mass);
        let mut inertia = [[0.0; 3]; 3];
        for (m, c, i) in &self.parts {
            let d = [c[0] - com[0], c[1] - com[1], c[2] - com[2]];
            let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            for r in 0..3 {
                for s in 0..3 {
                    let delta = if r == s { 1.0 } else { 0.0 };
                    inertia[r][s] += i[r][s] + m * (dd * delta - d[r] * d[s]);
                }
            }
        }
        // Exact symmetry (the rotations above can leave 1-ulp asymmetries).
        for r in 0..3 {
            for s in r + 1..3 {
                let v = 0.5 * (inertia[r][s] + inertia[s][r]);
                inertia[r][s] = v;
                inertia[s][r] = v;
            }
        }
        Inertia { mass, com, inertia }
    }
}
