//! The named scenarios, and the simulator of a compiled-in pair.

use coopdyn_tools::sim::ControlHold;
use coopdyn_tools::sim::run::{PathKind, Scenario, SimDyn};

/// The simulator of the compiled-in pair `name` (every pair of the registry has one).
pub fn find_sim(name: &str) -> Result<&'static dyn SimDyn, String> {
    super::find_pair(name).map(|p| p as &dyn SimDyn)
}

/// Scenario names `coopdyn simulate` accepts.
pub const NAMES: [&str; 6] = [
    "lift_translate_rotate",
    "hold",
    "decoupling",
    "circle",
    "egeland_sagli",
    "depascali_bar",
];

/// The load cycle of the demo (N): squeeze to 20, pull to 10.
pub const DEMO_LOAD: (f64, f64) = (20.0, 10.0);
/// The "large" load cycle of the decoupling experiment (N): squeeze to 150, pull to 100.
pub const DECOUPLING_LOAD: (f64, f64) = (150.0, 100.0);

/// The main trajectory of a pair: lift/translate/rotate (6 s, Kp = 64, Kd = 16, firmware
/// zero-order hold at 1 kHz) with the demo load cycle.
pub fn lift_translate_rotate() -> Scenario {
    let mut sc = Scenario::new("lift_translate_rotate", PathKind::LiftTranslateRotate, 6.0);
    (sc.squeeze, sc.pull) = DEMO_LOAD;
    sc
}

/// Hold the home pose from an initial error of (2, −1, 1.5) cm and (20, 0, −10) mrad, with the
/// demo load cycle.
pub fn hold() -> Scenario {
    let mut sc = Scenario::new("hold", PathKind::Hold, 6.0);
    sc.reference_offset = [0.02, -0.01, 0.015, 0.02, 0.0, -0.01];
    (sc.squeeze, sc.pull) = DEMO_LOAD;
    sc
}

/// Swain–Morris circle (SPEC.md §4): Kp = 16, Kd = 10, 1 ms, two revolutions, ε_d = 0.
pub fn circle() -> Scenario {
    let mut sc = Scenario::new("circle", PathKind::Circle, 4.0);
    sc.kp = 16.0;
    sc.kd = 10.0;
    sc
}

/// Swain–Morris augmented Egeland–Sagli (SPEC.md §4): Kp = 16, Kd = 10, 1 ms, 6 s (the step of
/// 0.2 m in y at 4 s), ε_d = 0.
pub fn egeland_sagli() -> Scenario {
    let mut sc = Scenario::new("egeland_sagli", PathKind::EgelandSagli, 6.0);
    sc.kp = 16.0;
    sc.kd = 10.0;
    sc
}

/// The decoupling experiment's base scenario for a pair: its main trajectory under the
/// continuous-time control law (re-evaluated at every RK4 stage, where U eq. 68–69 hold exactly),
/// ε_d = 0 (the experiment sets the load).
pub fn decoupling_base(planar: bool) -> Scenario {
    let mut sc = if planar {
        circle()
    } else {
        lift_translate_rotate()
    };
    sc.name = "decoupling".into();
    sc.hold = ControlHold::PerStage;
    sc.squeeze = 0.0;
    sc.pull = 0.0;
    sc
}

/// The scenario `name` (not `decoupling`, which is two runs) for a pair.
pub fn by_name(name: &str, planar: bool) -> Result<Scenario, String> {
    match name {
        "lift_translate_rotate" => Ok(lift_translate_rotate()),
        "hold" => Ok(hold()),
        "circle" if planar => Ok(circle()),
        "circle" => Err("the circle scenario is for planar pairs (SPEC.md §4)".into()),
        "egeland_sagli" if planar => Ok(egeland_sagli()),
        "egeland_sagli" => {
            Err("the egeland_sagli scenario is for planar pairs (SPEC.md §4)".into())
        }
        _ => Err(format!(
            "unknown scenario '{name}' (scenarios: {})",
            NAMES.join(", ")
        )),
    }
}
