//! `coopdyn simulate --scenario depascali_bar [--pair NAME] --out DIR`: De Pascali et al.'s
//! experiment (P §IV) — on P's own set-up (the bar held by two impedance-controlled end-effector
//! bodies) or, with `--pair`, on a pair's URDF arms — run with and without the load cycle; CSV
//! and the figures that correspond to the paper's figures 5–7, and, on a pair, the comparison
//! with the report's decoupled law. The last line on stdout is exactly
//! `internal wrench error max <x> N, object trajectory difference max <y> m`.

use super::plots::{Line, PALETTE, Panel, figure};
use super::print_line;
use coopdyn_runtime::closed_chain::ImpedanceGains;
use coopdyn_tools::sim::de_pascali::{Bar, DpRecord, DpSample, DpScenario, run_bar};
use coopdyn_tools::sim::run::SimDyn;
use std::fmt::Write as _;
use std::path::Path;

/// The scenario's name.
pub const NAME: &str = "depascali_bar";

fn series(rec: &DpRecord, f: impl Fn(&DpSample) -> f64) -> Vec<(f64, f64)> {
    rec.samples.iter().map(|s| (s.t, f(s))).collect()
}

/// The run's CSV: one row per sample (time, object pose/twist/acceleration actual and desired,
/// tips, internal wrenches measured and desired, the allocator's wrenches).
fn write_csv(rec: &DpRecord, path: &Path) -> Result<(), String> {
    let arms = rec.samples.first().map_or(0, |s| s.tips.len());
    let mut head = vec!["t_s".to_string()];
    for (pre, n) in [
        ("p", 3),
        ("p_d", 3),
        ("rot", 3),
        ("rot_d", 3),
        ("twist", 6),
        ("twist_d", 6),
        ("accel", 6),
        ("accel_d", 6),
    ] {
        head.extend((0..n).map(|k| format!("{pre}_{k}")));
    }
    for i in 1..=arms {
        head.extend((0..3).map(|k| format!("tip{i}_{k}")));
    }
    for pre in ["h_int", "h_int_d", "h_w"] {
        for i in 1..=arms {
            head.extend(["fx", "fy", "fz", "nx", "ny", "nz"].map(|c| format!("{pre}{i}_{c}")));
        }
    }
    let mut out = head.join(",") + "\n";
    for s in &rec.samples {
        let mut row = vec![format!("{}", s.t)];
        let mut push = |v: &[f64]| row.extend(v.iter().map(|x| format!("{x:e}")));
        for v in [
            &s.p[..],
            &s.p_d,
            &s.rot,
            &s.rot_d,
            &s.twist,
            &s.twist_d,
            &s.accel,
            &s.accel_d,
        ] {
            push(v);
        }
        for v in s.tips.iter().map(|t| &t[..]) {
            push(v);
        }
        for group in [&s.h_int, &s.h_int_d, &s.h_w] {
            for v in group.iter() {
                push(v);
            }
        }
        let _ = writeln!(out, "{}", row.join(","));
    }
    std::fs::write(path, out).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Figures 5–7 of the paper (4 is its sketch of the frames): the trajectory of the object CM and
/// of the end effectors, the internal wrenches (measured vs desired) through the load cycle, and
/// the object's z motion and rotation about z with and without the load cycle.
fn write_figures(loaded: &DpRecord, free: &DpRecord, out: &Path) -> Result<Vec<String>, String> {
    let mut files = Vec::new();
    let name = |f: &str| out.join(format!("{NAME}_{f}"));
    let axes = ["x", "y", "z"];
    // Fig. 5: trajectory.
    let mut panels = Vec::new();
    for (a, ax) in axes.iter().enumerate() {
        let mut lines = vec![
            Line::new("object CM", PALETTE[0], false, series(loaded, |s| s.p[a])),
            Line::new("desired", PALETTE[0], true, series(loaded, |s| s.p_d[a])),
        ];
        let arms = loaded.samples.first().map_or(0, |s| s.tips.len());
        for i in 0..arms {
            lines.push(Line::new(
                format!("end effector {}", i + 1),
                PALETTE[(i + 1) % PALETTE.len()],
                false,
                series(loaded, |s| s.tips.get(i).map_or(0.0, |p| p[a])),
            ));
        }
        panels.push(Panel::new(format!("{ax} (world)"), "position (m)", lines));
    }
    let f = name("trajectory.png");
    figure(
        &f,
        &format!(
            "{}: object CM and end effectors (cf. P fig. 5)",
            loaded.name
        ),
        "time (s)",
        &panels,
        3,
    )?;
    files.push(f.display().to_string());
    // Fig. 6: internal forces along each grasp line, measured vs desired.
    let arms = loaded.samples.first().map_or(0, |s| s.h_int.len());
    let axial = |s: &DpSample, i: usize, h: &[[f64; 6]]| -> (f64, f64) {
        let (Some(t), Some(w)) = (s.tips.get(i), h.get(i)) else {
            return (0.0, 0.0);
        };
        let u = [t[0] - s.p[0], t[1] - s.p[1], t[2] - s.p[2]];
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt().max(1e-12);
        let along = (w[0] * u[0] + w[1] * u[1] + w[2] * u[2]) / n;
        let total = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        (along, (total * total - along * along).max(0.0).sqrt())
    };
    let mut panels = Vec::new();
    for i in 0..arms {
        panels.push(Panel::new(
            format!(
                "end effector {}: internal force on it along CM → tip (< 0: traction)",
                i + 1
            ),
            "force (N)",
            vec![
                Line::new(
                    "measured",
                    PALETTE[0],
                    false,
                    series(loaded, |s| axial(s, i, &s.h_int).0),
                ),
                Line::new(
                    "desired",
                    PALETTE[3],
                    true,
                    series(loaded, |s| axial(s, i, &s.h_int_d).0),
                ),
                Line::new(
                    "measured, across the line",
                    PALETTE[1],
                    false,
                    series(loaded, |s| axial(s, i, &s.h_int).1),
                ),
            ],
        ));
    }
    let f = name("internal_wrenches.png");
    figure(
        &f,
        &format!(
            "{}: traction/compression load cycle (cf. P fig. 6)",
            loaded.name
        ),
        "time (s)",
        &panels,
        arms.max(1),
    )?;
    files.push(f.display().to_string());
    // Fig. 7: z motion and rotation about z, both runs.
    let comp: [(&str, &str, fn(&DpSample) -> f64, fn(&DpSample) -> f64); 6] = [
        ("z position", "m", |s| s.p[2], |s| s.p_d[2]),
        ("z velocity", "m/s", |s| s.twist[2], |s| s.twist_d[2]),
        ("z acceleration", "m/s²", |s| s.accel[2], |s| s.accel_d[2]),
        ("rotation about z", "rad", |s| s.rot[2], |s| s.rot_d[2]),
        (
            "angular velocity about z",
            "rad/s",
            |s| s.twist[5],
            |s| s.twist_d[5],
        ),
        (
            "angular acceleration about z",
            "rad/s²",
            |s| s.accel[5],
            |s| s.accel_d[5],
        ),
    ];
    let panels = comp
        .iter()
        .map(|(title, unit, act, des)| {
            Panel::new(
                *title,
                format!("{title} ({unit})"),
                vec![
                    Line::new("with load cycle", PALETTE[0], false, series(loaded, act)),
                    Line::new("without", PALETTE[1], true, series(free, act)),
                    Line::new("desired", PALETTE[6], true, series(loaded, des)),
                ],
            )
        })
        .collect::<Vec<_>>();
    let f = name("object_motion.png");
    figure(
        &f,
        &format!(
            "{}: object motion along and about world z (cf. P fig. 7)",
            loaded.name
        ),
        "time (s)",
        &panels,
        3,
    )?;
    files.push(f.display().to_string());
    Ok(files)
}

/// The internal-force tracking of both laws on one pair: the largest internal force component per
/// end effector, P's measured `h^int` vs the decoupled law's internal contact wrenches, against the
/// common reference.
fn write_comparison(p: &DpRecord, u: &DpRecord, out: &Path) -> Result<String, String> {
    let arms = p.samples.first().map_or(0, |s| s.h_int.len());
    let mut panels = Vec::new();
    for i in 0..arms {
        let pick = |h: &[[f64; 6]]| {
            h.get(i)
                .map_or(0.0, |w| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt())
        };
        panels.push(Panel::new(
            format!("end effector {}: |internal force|", i + 1),
            "force (N)",
            vec![
                Line::new(
                    "impedance + allocator (P)",
                    PALETTE[0],
                    false,
                    series(p, |s| pick(&s.h_int)),
                ),
                Line::new(
                    "decoupled law (U)",
                    PALETTE[1],
                    false,
                    series(u, |s| pick(&s.h_int)),
                ),
                Line::new("desired", PALETTE[6], true, series(p, |s| pick(&s.h_int_d))),
            ],
        ));
    }
    let f = out.join(format!("{NAME}_laws.png"));
    figure(
        &f,
        &format!(
            "{}: internal forces under both laws, same trajectory and load cycle",
            p.name
        ),
        "time (s)",
        &panels,
        arms.max(1),
    )?;
    Ok(f.display().to_string())
}

/// The gains on URDF arms: P's impedance (the apparent mass is the arm's own `Λ_i`).
fn arm_gains(sc: &DpScenario) -> ImpedanceGains {
    ImpedanceGains {
        impedance: sc.impedance,
        k_null: 10.0,
    }
}

/// Both laws' internal-force tracking on one pair: nominal, and with the plant's object 20 %
/// heavier than the controllers' model.
struct Comparison {
    u_nominal: f64,
    p_heavy: DpRecord,
    u_heavy: f64,
    u_heavy_record: DpRecord,
}

fn compare_laws(
    p: &dyn SimDyn,
    sc: &DpScenario,
    gains: &ImpedanceGains,
) -> Result<Comparison, String> {
    let (u_nominal, _) = p.run_de_pascali_decoupled(sc)?;
    let heavy = DpScenario {
        object_factor: 1.2,
        ..sc.clone()
    };
    let p_heavy = p.run_de_pascali(&heavy, gains)?;
    let (u_heavy, u_heavy_record) = p.run_de_pascali_decoupled(&heavy)?;
    Ok(Comparison {
        u_nominal,
        p_heavy,
        u_heavy,
        u_heavy_record,
    })
}

/// Run the experiment (on P's set-up when `pair` is `None`), write CSV and figures to `out`,
/// print the summary and the final line.
pub fn run(pair: Option<&dyn SimDyn>, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let (loaded, free, decoupled) = match pair {
        None => {
            let (bar, sc) = (Bar::paper(), DpScenario::bar());
            (
                run_bar(&bar, &sc)?,
                run_bar(&bar, &sc.without_load())?,
                None,
            )
        }
        Some(p) => {
            let sc = DpScenario::arms();
            let gains = arm_gains(&sc);
            let loaded = p.run_de_pascali(&sc, &gains)?;
            let free = p.run_de_pascali(&sc.without_load(), &gains)?;
            (loaded, free, Some(compare_laws(p, &sc, &gains)?))
        }
    };
    let x = loaded.internal_error();
    let y = loaded.position_difference(&free);
    print_line(&format!(
        "De Pascali et al. (P §IV) on {}: {} samples, impedance + static allocator, load cycle ±20 N",
        loaded.name,
        loaded.samples.len()
    ))?;
    print_line(&format!(
        "  object tracking error max {:.3e} m (with the load cycle), {:.3e} m (without)",
        loaded.tracking_error(),
        free.tracking_error()
    ))?;
    let csv = out.join(format!("{NAME}.csv"));
    write_csv(&loaded, &csv)?;
    write_csv(&free, &out.join(format!("{NAME}_no_load.csv")))?;
    let mut files = write_figures(&loaded, &free, out)?;
    if let Some(c) = &decoupled {
        for (what, p_err, u_err) in [
            ("nominal plant", loaded.internal_error(), c.u_nominal),
            (
                "plant object 20 % heavier",
                c.p_heavy.internal_error(),
                c.u_heavy,
            ),
        ] {
            print_line(&format!(
                "  internal-force tracking, {what}: impedance + allocator max |h_int - h_int_d| = {p_err:.3e} N; decoupled law (U eq. 66-69) max |eps - eps_d| = {u_err:.3e} (N, N m)"
            ))?;
        }
        files.push(write_comparison(&c.p_heavy, &c.u_heavy_record, out)?);
    }
    print_line(&format!(
        "  wrote {} and {} figures to {}",
        csv.display(),
        files.len(),
        out.display()
    ))?;
    print_line(&format!(
        "internal wrench error max {x:.3e} N, object trajectory difference max {y:.3e} m"
    ))
}
