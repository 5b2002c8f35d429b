//! What a run leaves behind: the summary numbers, the CSV and the PNG figures.

use super::plots::{Line, PALETTE, Panel, figure};
use coopdyn_tools::sim::run::{Decoupling, Record};
use std::fmt::Write as _;
use std::path::Path;

/// Summary of a run.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Final and max `|p_d − p|` (m).
    pub pos_final: f64,
    pub pos_max: f64,
    /// Final and max `|log(R_d Rᵀ)|` (rad).
    pub rot_final: f64,
    pub rot_max: f64,
    /// Max `|ε − ε_d|∞` (N, N·m).
    pub eps_max: f64,
    /// Max closure errors at the samples: position (m), rotation (rad), velocity.
    pub closure_max: [f64; 3],
    /// Max integration drift per step before the projection (pose, twist).
    pub drift_max: [f64; 2],
    /// Tick latency percentiles (ns).
    pub tick_p50: u64,
    pub tick_p99: u64,
    /// Samples.
    pub samples: usize,
}

fn norm3(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Summarise a record.
pub fn summarize(rec: &Record) -> Summary {
    let mut s = Summary {
        samples: rec.samples.len(),
        ..Summary::default()
    };
    for x in &rec.samples {
        let (ep, er) = (norm3(&x.error[..3]), norm3(&x.error[3..]));
        s.pos_max = s.pos_max.max(ep);
        s.rot_max = s.rot_max.max(er);
        s.pos_final = ep;
        s.rot_final = er;
        for (e, e_d) in x.eps.iter().zip(&x.eps_d) {
            for i in 0..6 {
                s.eps_max = s.eps_max.max((e[i] - e_d[i]).abs());
            }
        }
        for i in 0..3 {
            s.closure_max[i] = s.closure_max[i].max(x.closure[i]);
        }
        for i in 0..2 {
            s.drift_max[i] = s.drift_max[i].max(x.drift[i]);
        }
    }
    let mut ns: Vec<u64> = rec.samples.iter().map(|x| x.tick_ns).collect();
    ns.sort_unstable();
    let pct = |p: f64| {
        ns.get(((ns.len() as f64 - 1.0) * p).round() as usize)
            .copied()
            .unwrap_or(0)
    };
    s.tick_p50 = pct(0.50);
    s.tick_p99 = pct(0.99);
    s
}

/// The summary as text lines.
pub fn summary_lines(rec: &Record, s: &Summary) -> Vec<String> {
    vec![
        format!(
            "pair {}, scenario {}: {} samples at a fixed step of {} ms",
            rec.pair,
            rec.scenario,
            s.samples,
            rec.dt * 1e3
        ),
        format!(
            "  tracking error   position: final {:.3e} m, max {:.3e} m; orientation: final {:.3e} rad, max {:.3e} rad",
            s.pos_final, s.pos_max, s.rot_final, s.rot_max
        ),
        format!(
            "  internal wrench  max |eps - eps_d| = {:.3e} (N, N m)",
            s.eps_max
        ),
        format!(
            "  closure error    max {:.3e} m, {:.3e} rad, |A qd| {:.3e}; drift per step before projection {:.3e} / {:.3e}",
            s.closure_max[0], s.closure_max[1], s.closure_max[2], s.drift_max[0], s.drift_max[1]
        ),
        format!(
            "  tick latency     p50 {:.2} us, p99 {:.2} us (track_tick, std::time::Instant)",
            s.tick_p50 as f64 / 1e3,
            s.tick_p99 as f64 / 1e3
        ),
    ]
}

fn axis_names(planar: bool) -> ([&'static str; 3], [&'static str; 3], [usize; 3], [usize; 3]) {
    if planar {
        (["x", "y", "z"], ["x", "y", "θz"], [0, 1, 2], [0, 1, 2])
    } else {
        (["x", "y", "z"], ["x", "y", "z"], [0, 1, 2], [0, 1, 2])
    }
}

/// Write the record as CSV (one row per sample).
pub fn write_csv(rec: &Record, path: &Path) -> Result<(), String> {
    let mut out = String::new();
    let mut head: Vec<String> = vec!["t_s".into()];
    for (pre, unit) in [("p", "m"), ("p_d", "m"), ("rot", "rad"), ("rot_d", "rad")] {
        for a in ["x", "y", "z"] {
            head.push(format!("{pre}_{a}_{unit}"));
        }
    }
    let arms = rec.arm_dofs.len();
    let mut groups = vec!["err".to_string()];
    for what in ["eps", "eps_d"] {
        // One block per arm after the first (two arms: just `eps`, `eps_d`).
        if arms == 2 {
            groups.push(what.into());
        } else {
            groups.extend((2..=arms).map(|k| format!("{what}{k}")));
        }
    }
    for what in ["motion", "internal"] {
        groups.extend((1..=arms).map(|i| format!("f{i}_{what}")));
    }
    for pre in &groups {
        for a in ["fx", "fy", "fz", "nx", "ny", "nz"] {
            head.push(format!("{pre}_{a}"));
        }
    }
    for j in &rec.joints {
        head.push(format!("tau_{j}"));
    }
    for h in [
        "closure_pos_m",
        "closure_rot_rad",
        "closure_vel",
        "drift_pose",
        "drift_twist",
        "tick_ns",
        "status",
    ] {
        head.push(h.into());
    }
    out.push_str(&head.join(","));
    out.push('\n');
    for s in &rec.samples {
        let mut row: Vec<String> = vec![format!("{}", s.t)];
        let mut push = |v: &[f64]| row.extend(v.iter().map(|x| format!("{x:e}")));
        push(&s.p);
        push(&s.p_d);
        push(&s.rot);
        push(&s.rot_d);
        push(&s.error);
        for w in s
            .eps
            .iter()
            .chain(&s.eps_d)
            .chain(&s.wrench_motion)
            .chain(&s.wrench_internal)
        {
            push(w);
        }
        push(&s.tau);
        push(&s.closure);
        push(&s.drift);
        row.push(s.tick_ns.to_string());
        row.push(s.status.to_string());
        let _ = writeln!(out, "{}", row.join(","));
    }
    std::fs::write(path, out).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn series(rec: &Record, f: impl Fn(&coopdyn_tools::sim::run::Sample) -> f64) -> Vec<(f64, f64)> {
    rec.samples.iter().map(|s| (s.t, f(s))).collect()
}

/// Write the run's figures into `dir` (file names prefixed with `prefix`); returns their paths.
pub fn write_figures(rec: &Record, dir: &Path, prefix: &str) -> Result<Vec<String>, String> {
    let (pos_names, rot_names, _, _) = axis_names(rec.planar);
    let mut files = Vec::new();
    let name = |f: &str| dir.join(format!("{prefix}{f}"));
    let title = |what: &str| {
        format!(
            "{}: {what} ({}, {} ms step)",
            rec.pair,
            rec.scenario,
            rec.dt * 1e3
        )
    };
    // Object pose vs desired.
    let mut panels = Vec::new();
    let pos_axes: &[usize] = if rec.planar { &[0, 1] } else { &[0, 1, 2] };
    let rot_axes: &[usize] = if rec.planar { &[2] } else { &[0, 1, 2] };
    for &i in pos_axes {
        panels.push(Panel::new(
            format!("object CM position {}", pos_names[i]),
            format!("{} (m)", pos_names[i]),
            vec![
                Line::new("actual", PALETTE[0], false, series(rec, |s| s.p[i])),
                Line::new("desired", PALETTE[1], true, series(rec, |s| s.p_d[i])),
            ],
        ));
    }
    for &i in rot_axes {
        let lbl = if rec.planar {
            "θz".to_string()
        } else {
            format!("rotation vector {}", rot_names[i])
        };
        panels.push(Panel::new(
            format!("object orientation, {lbl} (log(R R0ᵀ), world)"),
            format!("{lbl} (rad)"),
            vec![
                Line::new("actual", PALETTE[0], false, series(rec, |s| s.rot[i])),
                Line::new("desired", PALETTE[1], true, series(rec, |s| s.rot_d[i])),
            ],
        ));
    }
    let f = name("object_pose.png");
    let cols = if rec.planar { 1 } else { 2 };
    // Interleave so that the left column is position, the right orientation.
    let panels = if cols == 2 {
        let (p, r) = panels.split_at(3);
        let mut out = Vec::new();
        for (a, b) in p.iter().zip(r) {
            out.push(clone_panel(a));
            out.push(clone_panel(b));
        }
        out
    } else {
        panels
    };
    figure(
        &f,
        &title("object pose, actual (solid) vs desired (dashed)"),
        "time (s)",
        &panels,
        cols,
    )?;
    files.push(f.display().to_string());

    // Tracking error.
    let panels = vec![
        Panel::new(
            "position error |p_d − p|",
            "error (mm)",
            vec![Line::new(
                "position",
                PALETTE[0],
                false,
                series(rec, |s| 1e3 * norm3(&s.error[..3])),
            )],
        ),
        Panel::new(
            "orientation error |log(R_d Rᵀ)|",
            "error (mrad)",
            vec![Line::new(
                "orientation",
                PALETTE[2],
                false,
                series(rec, |s| 1e3 * norm3(&s.error[3..])),
            )],
        ),
    ];
    let f = name("tracking_error.png");
    figure(&f, &title("tracking error"), "time (s)", &panels, 1)?;
    files.push(f.display().to_string());

    // Joint torques.
    let mut panels = Vec::new();
    let mut at = 0;
    for (i, &dof) in rec.arm_dofs.iter().enumerate() {
        let (arm, range) = (i + 1, at..(at + dof).min(rec.joints.len()));
        at += dof;
        let lines = range
            .clone()
            .enumerate()
            .map(|(k, j)| {
                Line::new(
                    rec.joints[j].clone(),
                    PALETTE[k % PALETTE.len()],
                    false,
                    series(rec, |s| s.tau[j]),
                )
            })
            .collect();
        panels.push(Panel::new(
            format!("arm {arm} joint torques"),
            "torque (N m)",
            lines,
        ));
    }
    let f = name("joint_torques.png");
    figure(&f, &title("joint torques"), "time (s)", &panels, 1)?;
    files.push(f.display().to_string());

    // Contact wrenches: motion-inducing Φ_i Y (solid) and internal Ψ_i ε (dashed).
    let comps: &[(usize, &str)] = if rec.planar {
        &[(0, "fx"), (1, "fy")]
    } else {
        &[(0, "fx"), (1, "fy"), (2, "fz")]
    };
    let mcomps: &[(usize, &str)] = if rec.planar {
        &[(5, "nz")]
    } else {
        &[(3, "nx"), (4, "ny"), (5, "nz")]
    };
    let mut panels = Vec::new();
    let arms = rec.arm_dofs.len();
    for (what, cs, unit) in [
        ("force", comps, "N"),
        ("moment about the tip", mcomps, "N m"),
    ] {
        for arm in 0..arms {
            let mut lines = Vec::new();
            for (k, &(c, cname)) in cs.iter().enumerate() {
                lines.push(Line::new(
                    format!("{cname} motion ΦY"),
                    PALETTE[k],
                    false,
                    series(rec, |s| s.wrench_motion.get(arm).map_or(0.0, |w| w[c])),
                ));
                lines.push(Line::new(
                    format!("{cname} internal Ψε"),
                    PALETTE[k],
                    true,
                    series(rec, |s| s.wrench_internal.get(arm).map_or(0.0, |w| w[c])),
                ));
            }
            panels.push(Panel::new(
                format!("arm {} on the object: {what}", arm + 1),
                format!("{what} ({unit})"),
                lines,
            ));
        }
    }
    let f = name("contact_wrenches.png");
    figure(
        &f,
        &title("contact wrenches f_ci = Φ_i Y (solid) + Ψ_i ε (dashed)"),
        "time (s)",
        &panels,
        arms,
    )?;
    files.push(f.display().to_string());

    // ε vs its reference, one column per block (arm k against arm 1).
    let blocks = arms.saturating_sub(1);
    let mut panels = Vec::new();
    for (what, cs, unit) in [("force part", comps, "N"), ("moment part", mcomps, "N m")] {
        for b in 0..blocks {
            let mut lines = Vec::new();
            for (k, &(c, cname)) in cs.iter().enumerate() {
                lines.push(Line::new(
                    format!("ε {cname}"),
                    PALETTE[k],
                    false,
                    series(rec, |s| s.eps.get(b).map_or(0.0, |e| e[c])),
                ));
                lines.push(Line::new(
                    format!("ε_d {cname}"),
                    PALETTE[k + 3],
                    true,
                    series(rec, |s| s.eps_d.get(b).map_or(0.0, |e| e[c])),
                ));
            }
            let block = if blocks > 1 {
                format!(" (arm {} against arm 1)", b + 2)
            } else {
                String::new()
            };
            panels.push(Panel::new(
                format!("internal wrench ε{block}, {what}: plant (solid) vs reference (dashed)"),
                format!("ε ({unit})"),
                lines,
            ));
        }
    }
    let f = name("internal_wrench.png");
    figure(
        &f,
        &title("internal wrench parameter ε"),
        "time (s)",
        &panels,
        blocks.max(1),
    )?;
    files.push(f.display().to_string());
    Ok(files)
}

fn clone_panel(p: &Panel) -> Panel {
    Panel {
        title: p.title.clone(),
        y_label: p.y_label.clone(),
        lines: p
            .lines
            .iter()
            .map(|l| Line::new(l.label.clone(), l.color, l.dashed, l.points.clone()))
            .collect(),
        log_y: p.log_y,
    }
}

/// The decoupling experiment's figure: object position of both runs, their difference (log
/// scale; continuous-time law and, if given, the 1 kHz zero-order hold), ε of the loaded run.
pub fn write_decoupling_figure(
    d: &Decoupling,
    zoh: Option<&Decoupling>,
    path: &Path,
) -> Result<(), String> {
    let rec = &d.zero;
    let comps: &[usize] = if rec.planar { &[0, 1] } else { &[0, 1, 2] };
    let names = ["x", "y", "z"];
    let mut lines = Vec::new();
    for (k, &i) in comps.iter().enumerate() {
        lines.push(Line::new(
            format!("{} (ε_d = 0)", names[i]),
            PALETTE[k],
            false,
            series(&d.zero, |s| s.p[i]),
        ));
        lines.push(Line::new(
            format!("{} (load cycle)", names[i]),
            PALETTE[k + 3],
            true,
            series(&d.loaded, |s| s.p[i]),
        ));
    }
    let p1 = Panel::new(
        "object CM position, both runs (they coincide)",
        "position (m)",
        lines,
    );
    let diff = |d: &Decoupling, rot: bool| -> Vec<(f64, f64)> {
        d.zero
            .samples
            .iter()
            .zip(&d.loaded.samples)
            .map(|(a, b)| {
                let (x, y) = if rot { (&a.rot, &b.rot) } else { (&a.p, &b.p) };
                (a.t, norm3(&[x[0] - y[0], x[1] - y[1], x[2] - y[2]]))
            })
            .collect()
    };
    let mut lines = vec![
        Line::new(
            "|Δp| (m), continuous-time law",
            PALETTE[0],
            false,
            diff(d, false),
        ),
        Line::new(
            "|Δθ| (rad), continuous-time law",
            PALETTE[1],
            false,
            diff(d, true),
        ),
    ];
    if let Some(z) = zoh {
        lines.push(Line::new(
            "|Δp| (m), 1 kHz zero-order hold",
            PALETTE[0],
            true,
            diff(z, false),
        ));
        lines.push(Line::new(
            "|Δθ| (rad), 1 kHz zero-order hold",
            PALETTE[1],
            true,
            diff(z, true),
        ));
    }
    lines.push(Line::new(
        "1e-9: the test's bound",
        PALETTE[6],
        true,
        d.zero.samples.iter().map(|s| (s.t, 1e-9)).collect(),
    ));
    let mut p2 = Panel::new(
        "difference between the runs (log scale, exact zeros at 1e-17)",
        "difference (m, rad)",
        lines,
    );
    p2.log_y = true;
    let cs: &[(usize, &str)] = if rec.planar {
        &[(0, "fx"), (1, "fy")]
    } else {
        &[(0, "fx"), (1, "fy"), (2, "fz")]
    };
    let mut lines = Vec::new();
    for (k, &(c, n)) in cs.iter().enumerate() {
        lines.push(Line::new(
            format!("ε {n}"),
            PALETTE[k],
            false,
            series(&d.loaded, |s| s.eps.first().map_or(0.0, |e| e[c])),
        ));
        lines.push(Line::new(
            format!("ε_d {n}"),
            PALETTE[k + 3],
            true,
            series(&d.loaded, |s| s.eps_d.first().map_or(0.0, |e| e[c])),
        ));
    }
    let p3 = Panel::new(
        "loaded run: internal force ε (arm 2 against arm 1; plant, solid) vs reference (dashed)",
        "ε (N)",
        lines,
    );
    figure(
        path,
        &format!(
            "{}: decoupling (U eq. 68–69), same trajectory with ε_d = 0 and with a large load cycle",
            rec.pair
        ),
        "time (s)",
        &[p1, p2, p3],
        1,
    )
}
