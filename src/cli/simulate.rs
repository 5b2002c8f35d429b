//! `coopdyn simulate --pair NAME --scenario NAME --out DIR`: run a scenario on a bundled pair in
//! the closed-loop simulator, print a summary, write a CSV and PNG figures.

use super::moving_report::{moving_summary_lines, write_moving};
use super::print_line;
use super::scenario::{self, DECOUPLING_LOAD};
use super::scenario_report::{
    summarize, summary_lines, write_csv, write_decoupling_figure, write_figures,
};
use coopdyn_runtime::model::BaseKind;
use coopdyn_tools::sim::ControlHold;
use coopdyn_tools::sim::run::{Decoupling, Record, Scenario, SimDyn, decoupling};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;

/// Plant options of `coopdyn simulate`.
#[derive(Clone, Copy, Debug)]
pub struct PlantOptions {
    /// Object mass factor of the plant.
    pub mass_factor: f64,
    /// Object inertia factor of the plant.
    pub inertia_factor: f64,
    /// Torque noise standard deviation (N m).
    pub torque_noise: f64,
}

impl Default for PlantOptions {
    fn default() -> Self {
        PlantOptions {
            mass_factor: 1.0,
            inertia_factor: 1.0,
            torque_noise: 0.0,
        }
    }
}

fn progress_bar(label: &str) -> ProgressBar {
    let pb = ProgressBar::new(1000);
    let style =
        ProgressStyle::with_template("{msg:>28} [{bar:40.cyan/blue}] {percent:>3}% {elapsed}")
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    pb.set_style(style);
    pb.set_message(label.to_string());
    pb
}

fn run_with_bar(sim: &dyn SimDyn, sc: &Scenario) -> Result<Record, String> {
    let pb = progress_bar(&sc.name);
    let r = sim.run(sc, &mut |f| pb.set_position((f * 1000.0) as u64));
    pb.finish();
    r
}

fn decoupling_with_bar(sim: &dyn SimDyn, sc: &Scenario) -> Result<Decoupling, String> {
    let label = match sc.hold {
        ControlHold::PerStage => "decoupling (continuous law)",
        ControlHold::ZeroOrder => "decoupling (1 kHz hold)",
    };
    let pb = progress_bar(label);
    let (squeeze, pull) = DECOUPLING_LOAD;
    let r = decoupling(sim, sc, squeeze, pull, &mut |f| {
        pb.set_position((f * 1000.0) as u64)
    });
    pb.finish();
    r
}

fn create_dir(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))
}

/// Run the scenario and write one record's outputs; returns the record.
fn single(sim: &dyn SimDyn, sc: &Scenario, out: &Path) -> Result<Record, String> {
    let rec = run_with_bar(sim, sc)?;
    let s = summarize(&rec);
    for line in summary_lines(&rec, &s) {
        print_line(&line)?;
    }
    let csv = out.join(format!("{}.csv", sc.name));
    write_csv(&rec, &csv)?;
    let figs = write_figures(&rec, out, &format!("{}_", sc.name))?;
    print_line(&format!(
        "  wrote {} and {} figures to {}",
        csv.display(),
        figs.len(),
        out.display()
    ))?;
    Ok(rec)
}

/// Both decoupling runs (continuous-time law, then the 1 kHz zero-order hold for comparison),
/// their figure and their summary.
fn decoupling_experiment(sim: &dyn SimDyn, out: &Path) -> Result<(), String> {
    let base = scenario::decoupling_base(sim.model().planar);
    let exact = decoupling_with_bar(sim, &base)?;
    let mut zoh_sc = base.clone();
    zoh_sc.hold = ControlHold::ZeroOrder;
    let zoh = decoupling_with_bar(sim, &zoh_sc)?;
    let (squeeze, pull) = DECOUPLING_LOAD;
    print_line(&format!(
        "decoupling (U eq. 68-69), squeeze {squeeze} N / pull {pull} N vs eps = 0, same trajectory:"
    ))?;
    print_line(&format!(
        "  continuous-time law: max |dp| = {:.3e} m, max |dtheta| = {:.3e} rad, max |eps - eps_d| = {:.3e}",
        exact.max_position_diff, exact.max_rotation_diff, exact.max_eps_error
    ))?;
    print_line(&format!(
        "  1 kHz zero-order hold: max |dp| = {:.3e} m, max |dtheta| = {:.3e} rad (the held torque's A^T eps leaks into motion as A(q) moves within a step)",
        zoh.max_position_diff, zoh.max_rotation_diff
    ))?;
    let f = out.join("decoupling.png");
    write_decoupling_figure(&exact, Some(&zoh), &f)?;
    write_csv(&exact.loaded, &out.join("decoupling_loaded.csv"))?;
    write_csv(&exact.zero, &out.join("decoupling_zero.csv"))?;
    print_line(&format!("  wrote {}", f.display()))
}

/// The plant options are usable: factors finite and > 0, noise finite and ≥ 0 (a NaN would
/// otherwise switch the noise off silently or fail at t = 0 with a plant status).
fn check_plant(p: &PlantOptions) -> Result<(), String> {
    for (flag, v) in [
        ("--mass-factor", p.mass_factor),
        ("--inertia-factor", p.inertia_factor),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{flag} must be a finite number > 0 (got {v})"));
        }
    }
    let v = p.torque_noise;
    if !(v.is_finite() && v >= 0.0) {
        return Err(format!(
            "--torque-noise must be a finite number >= 0 (N m) (got {v})"
        ));
    }
    Ok(())
}

/// A run on a moving base (`--base`, or a pair with a moving `[base]`): its summary, CSVs and
/// figures.
fn moving(sim: &dyn SimDyn, sc: &Scenario, base: Option<&str>, out: &Path) -> Result<(), String> {
    let kind = match base {
        None => None,
        Some("fixed") => Some(BaseKind::Fixed),
        Some("free_floating") => Some(BaseKind::FreeFloating),
        Some("free_flying") => Some(BaseKind::FreeFlying),
        Some(other) => {
            return Err(format!(
                "--base {other}: expected fixed, free_floating or free_flying"
            ));
        }
    };
    let pb = progress_bar(&sc.name);
    let rec = sim.run_moving(sc, kind, &mut |f| pb.set_position((f * 1000.0) as u64));
    pb.finish();
    let rec = rec?;
    for line in moving_summary_lines(&rec) {
        print_line(&line)?;
    }
    let stem = format!("{}_{}", sc.name, rec.base_kind);
    let files = write_moving(&rec, out, &stem)?;
    print_line(&format!(
        "  wrote {} files ({} CSV, {} figures) to {}",
        files.len(),
        2,
        files.len() - 2,
        out.display()
    ))
}

/// `coopdyn simulate`.
pub fn run(
    pair: Option<&str>,
    scenario_name: &str,
    base: Option<&str>,
    out: &Path,
    plant: &PlantOptions,
) -> Result<(), String> {
    check_plant(plant)?;
    let nominal =
        plant.mass_factor == 1.0 && plant.inertia_factor == 1.0 && plant.torque_noise == 0.0;
    let moving_pair = pair
        .map(scenario::find_sim)
        .transpose()?
        .is_some_and(|s| s.model().base.is_some());
    if base.is_some() || moving_pair {
        let sim =
            scenario::find_sim(pair.ok_or("--base needs --pair (a pair with a moving [base])")?)?;
        if !nominal {
            return Err("a moving-base run uses the nominal plant (no --mass-factor, --inertia-factor or --torque-noise)".into());
        }
        if matches!(scenario_name, "decoupling" | "depascali_bar") {
            return Err(format!(
                "--base: the {scenario_name} experiment runs on a fixed base"
            ));
        }
        let sc = scenario::by_name(scenario_name, sim.model().planar)?;
        create_dir(out)?;
        return moving(sim, &sc, base, out);
    }
    if scenario_name == super::de_pascali::NAME {
        if plant.mass_factor != 1.0 || plant.inertia_factor != 1.0 || plant.torque_noise != 0.0 {
            return Err(format!(
                "{} runs on the nominal plant (no --mass-factor, --inertia-factor or --torque-noise)",
                super::de_pascali::NAME
            ));
        }
        let sim = pair.map(scenario::find_sim).transpose()?;
        return super::de_pascali::run(sim, out);
    }
    let sim = scenario::find_sim(pair.unwrap_or(super::demo::DEMO_PAIR))?;
    create_dir(out)?;
    if scenario_name == "decoupling" {
        if plant.mass_factor != 1.0 || plant.inertia_factor != 1.0 || plant.torque_noise != 0.0 {
            return Err("the decoupling experiment runs on the nominal plant (no --mass-factor, --inertia-factor or --torque-noise)".into());
        }
        return decoupling_experiment(sim, out);
    }
    let mut sc = scenario::by_name(scenario_name, sim.model().planar)?;
    sc.mass_factor = plant.mass_factor;
    sc.inertia_factor = plant.inertia_factor;
    sc.torque_noise = plant.torque_noise;
    single(sim, &sc, out).map(|_| ())
}

/// The default demo: `lift_translate_rotate` on `pair` with the load cycle, then the decoupling
/// experiment; everything into `out`.
pub fn demo(pair: &str, out: &Path) -> Result<(), String> {
    let sim = scenario::find_sim(pair)?;
    create_dir(out)?;
    print_line(&format!(
        "coopdyn demo: pair {pair}, the object lifts, translates and rotates for 6 s while the internal force squeezes and pulls (firmware-shaped loop at 1 kHz, track_tick)"
    ))?;
    let sc = if sim.model().planar {
        scenario::circle()
    } else {
        scenario::lift_translate_rotate()
    };
    single(sim, &sc, out)?;
    decoupling_experiment(sim, out)?;
    print_line(&format!("plots and CSV in {}/", out.display()))
}
