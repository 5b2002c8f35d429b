//! Outputs of a run on a moving base (`coopdyn simulate --base …`): the fixed-pair outputs of the
//! object and the arms ([`super::scenario_report`]), and the base's: CSV columns, the base's
//! motion, its applied and interaction wrenches, the total momentum (cf. S figures 6–18).

use super::plots::{Line, PALETTE, Panel, figure};
use super::scenario_report::{summarize, summary_lines, write_csv, write_figures};
use coopdyn_tools::sim::moving_run::{BaseSample, MovingRecord};
use std::io::Write;
use std::path::Path;

fn base_series(rec: &MovingRecord, f: impl Fn(&BaseSample) -> f64) -> Vec<(f64, f64)> {
    rec.record
        .samples
        .iter()
        .zip(&rec.base)
        .map(|(s, b)| (s.t, f(b)))
        .collect()
}

/// The entries of a spatial 6-vector that a pair uses, with names.
fn entries(planar: bool, force: bool) -> Vec<(usize, &'static str)> {
    match (planar, force) {
        (true, true) => vec![(0, "fx"), (1, "fy"), (5, "nz")],
        (false, true) => vec![
            (0, "fx"),
            (1, "fy"),
            (2, "fz"),
            (3, "nx"),
            (4, "ny"),
            (5, "nz"),
        ],
        (true, false) => vec![(0, "x"), (1, "y"), (5, "θz")],
        (false, false) => vec![
            (0, "x"),
            (1, "y"),
            (2, "z"),
            (3, "rx"),
            (4, "ry"),
            (5, "rz"),
        ],
    }
}

/// The base's CSV: per sample the base pose, twist, applied and interaction wrenches, momentum.
pub fn write_base_csv(rec: &MovingRecord, path: &Path) -> Result<(), String> {
    let err = |e: std::io::Error| format!("{}: {e}", path.display());
    let f = std::fs::File::create(path).map_err(err)?;
    let mut w = std::io::BufWriter::new(f);
    let mut head = vec!["t".to_string()];
    for what in ["p", "rot"] {
        for a in ["x", "y", "z"] {
            head.push(format!("base_{what}_{a}"));
        }
    }
    for what in ["twist", "f_b", "interaction", "momentum"] {
        for a in ["0", "1", "2", "3", "4", "5"] {
            head.push(format!("base_{what}_{a}"));
        }
    }
    writeln!(w, "{}", head.join(",")).map_err(err)?;
    for (s, b) in rec.record.samples.iter().zip(&rec.base) {
        let mut row = vec![s.t];
        row.extend(b.p);
        row.extend(b.rot);
        row.extend(b.twist);
        row.extend(b.f_b);
        row.extend(b.interaction);
        row.extend(b.momentum);
        let row: Vec<String> = row.iter().map(|x| format!("{x:.9e}")).collect();
        writeln!(w, "{}", row.join(",")).map_err(err)?;
    }
    w.flush().map_err(err)
}

/// The base's figures: motion, wrenches, momentum; the file names.
pub fn write_base_figures(
    rec: &MovingRecord,
    dir: &Path,
    prefix: &str,
) -> Result<Vec<String>, String> {
    let planar = rec.record.planar;
    let title = |what: &str| {
        format!(
            "{}: {what} ({}, base {}, {} ms step)",
            rec.record.pair,
            rec.record.scenario,
            rec.base_kind,
            rec.record.dt * 1e3
        )
    };
    let mut files = Vec::new();
    // Base motion: position, orientation, twist.
    let pose_lines = |rot: bool| -> Vec<Line> {
        entries(planar, false)
            .into_iter()
            .filter(|(i, _)| (*i >= 3) == rot)
            .enumerate()
            .map(|(k, (i, n))| {
                let f = move |b: &BaseSample| if i < 3 { b.p[i] } else { b.rot[i - 3] };
                Line::new(n, PALETTE[k], false, base_series(rec, f))
            })
            .collect()
    };
    let twist_lines = |ang: bool| -> Vec<Line> {
        entries(planar, false)
            .into_iter()
            .filter(|(i, _)| (*i >= 3) == ang)
            .enumerate()
            .map(|(k, (i, n))| Line::new(n, PALETTE[k], false, base_series(rec, |b| b.twist[i])))
            .collect()
    };
    let panels = vec![
        Panel::new("base CM position (world)", "m", pose_lines(false)),
        Panel::new("base orientation log(R_b R_b0ᵀ)", "rad", pose_lines(true)),
        Panel::new("base velocity v", "m/s", twist_lines(false)),
        Panel::new("base angular velocity ω", "rad/s", twist_lines(true)),
    ];
    let f = dir.join(format!("{prefix}base_motion.png"));
    figure(&f, &title("base motion"), "time (s)", &panels, 2)?;
    files.push(f.display().to_string());

    // Wrenches on the base: by the arms, and the applied thrust.
    let wrench_lines = |get: fn(&BaseSample) -> &[f64; 6], moment: bool| -> Vec<Line> {
        entries(planar, true)
            .into_iter()
            .filter(|(i, _)| (*i >= 3) == moment)
            .enumerate()
            .map(|(k, (i, n))| {
                Line::new(n, PALETTE[k], false, base_series(rec, move |b| get(b)[i]))
            })
            .collect()
    };
    let mut panels = vec![
        Panel::new(
            "force of the arms on the base",
            "N",
            wrench_lines(|b| &b.interaction, false),
        ),
        Panel::new(
            "moment of the arms on the base (about its CM)",
            "N m",
            wrench_lines(|b| &b.interaction, true),
        ),
    ];
    if rec.base_kind == "free_flying" {
        panels.push(Panel::new(
            "thrust force f_b",
            "N",
            wrench_lines(|b| &b.f_b, false),
        ));
        panels.push(Panel::new(
            "thrust moment n_b",
            "N m",
            wrench_lines(|b| &b.f_b, true),
        ));
    }
    let f = dir.join(format!("{prefix}base_forces.png"));
    figure(
        &f,
        &title("base interaction forces"),
        "time (s)",
        &panels,
        2,
    )?;
    files.push(f.display().to_string());

    // Total momentum, as the change from t = 0.
    let m0 = rec.base.first().map(|b| b.momentum).unwrap_or([0.0; 6]);
    let momentum_lines = |ang: bool| -> Vec<Line> {
        entries(planar, true)
            .into_iter()
            .filter(|(i, _)| (*i >= 3) == ang)
            .enumerate()
            .map(|(k, (i, n))| {
                let name = if ang {
                    n.replace('n', "L")
                } else {
                    n.replace('f', "p")
                };
                Line::new(
                    name,
                    PALETTE[k],
                    false,
                    base_series(rec, |b| b.momentum[i] - m0[i]),
                )
            })
            .collect()
    };
    let panels = vec![
        Panel::new(
            "total linear momentum P(t) − P(0)",
            "N s",
            momentum_lines(false),
        ),
        Panel::new(
            "total angular momentum L(t) − L(0), world origin",
            "N m s",
            momentum_lines(true),
        ),
    ];
    let f = dir.join(format!("{prefix}momentum.png"));
    figure(
        &f,
        &title("total momentum of base, arms and object"),
        "time (s)",
        &panels,
        1,
    )?;
    files.push(f.display().to_string());
    Ok(files)
}

/// Summary lines of a moving-base run (after the fixed pair's).
pub fn moving_summary_lines(rec: &MovingRecord) -> Vec<String> {
    let mut lines = summary_lines(&rec.record, &summarize(&rec.record));
    let (lin, ang) = rec.momentum_drift();
    let err_at = |t: f64| {
        rec.record
            .samples
            .iter()
            .find(|s| s.t >= t - 1e-9)
            .or(rec.record.samples.last())
            .map(|s| (s.error[0].hypot(s.error[1]).hypot(s.error[2]), s.t))
    };
    if let (Some((e2, t2)), Some((e_end, t_end))) = (err_at(2.0), err_at(f64::INFINITY)) {
        lines.push(format!(
            "  position error {:.3e} m at t = {t2:.3} s, {:.3e} m at the end (t = {t_end:.3} s)",
            e2, e_end
        ));
    }
    let max_interaction = rec
        .base
        .iter()
        .map(|b| {
            b.interaction[0]
                .hypot(b.interaction[1])
                .hypot(b.interaction[2])
        })
        .fold(0.0f64, f64::max);
    if let Some(why) = &rec.stopped {
        lines.push(format!("  STOPPED EARLY at {why}"));
    }
    lines.push(format!(
        "  base {}: max |force of the arms on the base| {max_interaction:.3e} N, momentum change max |dP| {lin:.3e} N s, |dL| {ang:.3e} N m s, max |R_bᵀR_b − I| {:.1e}",
        rec.base_kind, rec.rotation_drift
    ));
    lines
}

/// CSVs and figures of a moving-base run into `dir`; the files written.
pub fn write_moving(rec: &MovingRecord, dir: &Path, stem: &str) -> Result<Vec<String>, String> {
    let csv = dir.join(format!("{stem}.csv"));
    write_csv(&rec.record, &csv)?;
    let base_csv = dir.join(format!("{stem}_base.csv"));
    write_base_csv(rec, &base_csv)?;
    let mut files = vec![csv.display().to_string(), base_csv.display().to_string()];
    files.extend(write_figures(&rec.record, dir, &format!("{stem}_"))?);
    files.extend(write_base_figures(rec, dir, &format!("{stem}_"))?);
    Ok(files)
}
