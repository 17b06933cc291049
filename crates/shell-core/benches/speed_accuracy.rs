//! Speed against accuracy: every reference problem of `shell_core::reference` over a matrix
//! of integrator × dt × mesh edge length × factorisation reuse, recording wall time,
//! iterations, factorisations, peak memory and the error against the reference.
//!
//! `cargo bench -p shell-core --bench speed_accuracy [-- quick]` writes
//! `bench/results/speed_accuracy.{csv,json}` (machine and commit in the JSON) and the charts
//! `bench/charts/pareto-<problem>.png` (error against wall time, Pareto front joined),
//! `bench/charts/stability.png` (dt against edge length per integrator on the swing) and
//! `bench/charts/accuracy-vs-dofs.png`. `quick` (or `SPEED_ACCURACY_QUICK=1`) runs a
//! subset and writes `*_quick.*` results and `bench/charts/quick/` (neither is committed). Charts need a TrueType font: DejaVu Sans from the system, or the file named by
//! `SPEED_ACCURACY_FONT`; without one the charts are skipped.

#[path = "../../../bench/chart_files.rs"]
mod chart_files;
#[path = "../../../bench/machine.rs"]
mod machine;

use std::f64::consts::TAU;
use std::fmt::Write as _;

use plotters::prelude::*;
use shell_core::reference::{cantilever, crease, rollup, swing, Config, Outcome, Run};
use shell_core::{BendingModel, Integrator};

const INTEGRATORS: [Integrator; 6] = [
    Integrator::QuasiStatic,
    Integrator::BackwardEuler,
    Integrator::NEWMARK,
    Integrator::NEWMARK_DAMPED,
    Integrator::ExplicitEuler,
    Integrator::SymplecticEuler,
];

fn colour(i: Integrator) -> RGBColor {
    match INTEGRATORS.iter().position(|&j| j == i).unwrap_or(0) {
        0 => RGBColor(0, 114, 178),
        1 => RGBColor(213, 94, 0),
        2 => RGBColor(0, 158, 115),
        3 => RGBColor(204, 121, 167),
        4 => RGBColor(230, 159, 0),
        _ => RGBColor(86, 180, 233),
    }
}

/// The bending models every physical problem runs with.
const BENDINGS: [BendingModel; 2] = [BendingModel::Hinge, BendingModel::Midedge];

fn cfg(
    integrator: Integrator,
    dt: f64,
    edge_length: f64,
    reuse: bool,
    bending: BendingModel,
) -> Config {
    Config {
        integrator,
        dt,
        edge_length,
        reuse,
        bending,
    }
}

fn report(r: &Run) {
    println!(
        "{:<22} {:>7} {:>16} {:>9.2e} {:>8.5} {:>5} {:>11} {:>10.3e} {:>8.3} {:>6} {:>6} {:>5} {:>6} {:>7.1}",
        r.problem,
        r.config.bending.name(),
        r.config.integrator.name(),
        r.config.dt,
        r.config.edge_length,
        r.config.reuse,
        r.outcome.name(),
        r.error,
        r.wall_seconds,
        r.newton,
        r.cg,
        r.factorizations,
        r.dofs,
        r.peak_rss.unwrap_or(0) as f64 / 1048576.0
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick")
        || std::env::var("SPEED_ACCURACY_QUICK").is_ok_and(|v| v == "1");
    let t0 = std::time::Instant::now();
    println!(
        "{:<22} {:>7} {:>16} {:>9} {:>8} {:>5} {:>11} {:>10} {:>8} {:>6} {:>6} {:>5} {:>6} {:>7}",
        "problem",
        "bending",
        "integrator",
        "dt",
        "edge",
        "reuse",
        "outcome",
        "error",
        "wall_s",
        "newton",
        "cg",
        "facts",
        "dofs",
        "rss_MiB"
    );
    let mut runs: Vec<Run> = Vec::new();
    let push = |r: Run, runs: &mut Vec<Run>| {
        report(&r);
        runs.push(r);
    };
    let qs = Integrator::QuasiStatic;
    let be = Integrator::BackwardEuler;

    let swing_edges: &[f64] = if quick { &[0.01] } else { &[0.02, 0.01] };
    let swing_dts: &[f64] = if quick {
        &[0.01]
    } else {
        &[
            1.0 / 25.0,
            1.0 / 50.0,
            1.0 / 100.0,
            1.0 / 200.0,
            1.0 / 400.0,
        ]
    };
    let dt_ref = swing_dts.iter().copied().fold(f64::INFINITY, f64::min) / 16.0;
    let fine_edge = swing_edges.iter().copied().fold(f64::INFINITY, f64::min) / 4.0;
    let explicit_dts = [1e-6, 4e-6, 1.6e-5, 6.4e-5, 2.56e-4, 1e-3];
    let implicit = [be, Integrator::NEWMARK, Integrator::NEWMARK_DAMPED];
    let explicit = [Integrator::ExplicitEuler, Integrator::SymplecticEuler];
    let explicit_horizon = |dt: f64| swing::HORIZON.min(4000.0 * dt);
    // The reference on the stiffness map's mesh at full stiffness, kept from this loop.
    let map_edge = 0.01;
    let mut same_at_map_edge = None;
    // Every physical problem with each bending model; the stability maps (explicit steps,
    // scaled stiffness) with hinges only.
    for bending in BENDINGS {
        let cfg =
            |integrator, dt, edge_length, reuse| cfg(integrator, dt, edge_length, reuse, bending);
        // Roll-up to a circle: quasi-static increments, mesh, reuse; backward Euler settling.
        let ns: &[f64] = if quick {
            &[20.0]
        } else {
            &[10.0, 20.0, 30.0, 40.0]
        };
        for &n in ns {
            for dt in [0.25, 0.125] {
                for reuse in [true, false] {
                    let r = rollup::run(TAU, &cfg(qs, dt, rollup::LENGTH / n, reuse));
                    push(r, &mut runs);
                }
            }
        }
        if !quick {
            for integ in [be, Integrator::NEWMARK_DAMPED] {
                let r = rollup::run(TAU, &cfg(integ, 1.0 / 30.0, rollup::LENGTH / 20.0, true));
                push(r, &mut runs);
            }
        }

        // Cantilevers.
        let loads: &[cantilever::Load] = if quick {
            &[cantilever::Load::Weight(5.0)]
        } else {
            &[
                cantilever::Load::Weight(1.0),
                cantilever::Load::Weight(5.0),
                cantilever::Load::Weight(10.0),
                cantilever::Load::Tip(1.0),
                cantilever::Load::Tip(4.0),
                cantilever::Load::Tip(10.0),
            ]
        };
        let ns: &[f64] = if quick { &[16.0] } else { &[8.0, 16.0, 32.0] };
        for &load in loads {
            let l = cantilever::length(load);
            for &n in ns {
                for dt in [1.0, 0.25] {
                    for reuse in [true, false] {
                        if !reuse && dt == 1.0 {
                            continue;
                        }
                        push(cantilever::run(load, &cfg(qs, dt, l / n, reuse)), &mut runs);
                    }
                }
            }
            if !quick {
                let c = cfg(be, 1.0 / 30.0, l / 16.0, true);
                push(cantilever::run(load, &c), &mut runs);
            }
        }

        // A single crease to 90°: each integrator's equilibrium angle and settling time.
        let edges: &[f64] = if quick { &[0.01] } else { &[0.02, 0.01, 0.005] };
        let dts: &[f64] = if quick {
            &[1.0 / 60.0]
        } else {
            &[1.0 / 15.0, 1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0]
        };
        for &edge in edges {
            for &dt in dts {
                for integ in [qs, be, Integrator::NEWMARK, Integrator::NEWMARK_DAMPED] {
                    push(crease::run(90.0, &cfg(integ, dt, edge, true)), &mut runs);
                }
                if edge == 0.01 {
                    push(crease::run(90.0, &cfg(be, dt, edge, false)), &mut runs);
                }
            }
        }

        // The swing: implicit methods over the horizon, against references with the same
        // bending model; for hinges, explicit ones too (the stability map), over at most
        // 4000 steps.
        let fine = swing::reference_with(fine_edge, dt_ref, swing::HORIZON, 1.0, bending);
        for &edge in swing_edges {
            let same = swing::reference_with(edge, dt_ref, swing::HORIZON, 1.0, bending);
            for &dt in swing_dts {
                for integ in implicit {
                    let r = swing::run(&cfg(integ, dt, edge, true), swing::HORIZON, &same, &fine);
                    push(r, &mut runs);
                }
            }
            if !quick && bending == BendingModel::Hinge {
                for &dt in &explicit_dts {
                    for integ in explicit {
                        let c = cfg(integ, dt, edge, true);
                        let mut r = swing::run(&c, explicit_horizon(dt), &same, &fine);
                        r.problem = "swing-explicit".into();
                        push(r, &mut runs);
                    }
                }
            }
            if edge == map_edge && bending == BendingModel::Hinge {
                same_at_map_edge = Some(same);
            }
        }
    }
    // Stability against stiffness: the swing on 10 mm edges with the paper's Young's modulus
    // scaled, every integrator over the implicit and the explicit steps (explicit: at most
    // 4000 steps). Errors against Newmark at dt_ref with the same stiffness and mesh.
    if !quick {
        for scale in [1e-4, 1e-2, 1.0] {
            let kept = if scale == 1.0 {
                same_at_map_edge.take()
            } else {
                None
            };
            let same = kept.unwrap_or_else(|| {
                swing::reference_with(map_edge, dt_ref, swing::HORIZON, scale, BendingModel::Hinge)
            });
            let implicit_points = swing_dts
                .iter()
                .flat_map(|&dt| implicit.map(|i| (i, dt, swing::HORIZON)));
            let explicit_points = explicit_dts
                .iter()
                .flat_map(|&dt| explicit.map(|i| (i, dt, explicit_horizon(dt))));
            for (integ, dt, horizon) in implicit_points.chain(explicit_points) {
                let c = cfg(integ, dt, map_edge, true, BendingModel::Hinge);
                let mut r = swing::run_with(&c, horizon, &same, &same, scale);
                r.problem = "swing-stiffness".into();
                push(r, &mut runs);
            }
        }
    }
    let total = t0.elapsed().as_secs_f64();
    println!("{} runs in {total:.0} s", runs.len());

    let headlines = headlines(&runs);
    for h in &headlines {
        println!("{h}");
    }
    write_results(&runs, &headlines, total, quick);
    match chart_files::load_font() {
        Some(()) => {
            if let Err(e) = charts(&runs, if quick { "quick/" } else { "" }) {
                eprintln!("charts: {e}");
            }
        }
        None => eprintln!("no TrueType font found: charts skipped (set SPEED_ACCURACY_FONT)"),
    }
}

/// Problems in the order they ran.
fn problems(runs: &[Run]) -> Vec<String> {
    let mut p: Vec<String> = Vec::new();
    for r in runs {
        if !p.contains(&r.problem) {
            p.push(r.problem.clone());
        }
    }
    p
}

/// Problems run only for the stability maps: no Pareto chart, no headline.
fn map_only(problem: &str) -> bool {
    problem == "swing-explicit" || problem == "swing-stiffness"
}

fn usable(r: &Run) -> bool {
    matches!(r.outcome, Outcome::Stable) && r.error.is_finite()
}

/// For each problem and bending model, the fastest configuration within 1 % error.
fn headlines(runs: &[Run]) -> Vec<String> {
    problems(runs)
        .iter()
        .filter(|p| !map_only(p))
        .flat_map(|p| BENDINGS.map(|b| (p.clone(), b)))
        .filter(|(p, b)| runs.iter().any(|r| &r.problem == p && r.config.bending == *b))
        .map(|(p, bending)| {
            let of = |r: &&Run| r.problem == p && r.config.bending == bending;
            let best = runs
                .iter()
                .filter(|r| of(r) && usable(r) && r.error < 0.01)
                .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
            let p = format!("{p} ({})", bending.name());
            match best {
                Some(r) => format!(
                    "{p}: fastest within 1 %: {} dt {:.4} edge {:.4} reuse {}, error {:.2} %, {:.3} s",
                    r.config.integrator.name(),
                    r.config.dt,
                    r.config.edge_length,
                    r.config.reuse,
                    100.0 * r.error,
                    r.wall_seconds
                ),
                None => {
                    let least = runs
                        .iter()
                        .filter(|r| of(r) && usable(r))
                        .map(|r| r.error)
                        .fold(f64::INFINITY, f64::min);
                    format!("{p}: no configuration within 1 % (least error {:.2} %)", 100.0 * least)
                }
            }
        })
        .collect()
}

fn write_results(runs: &[Run], headlines: &[String], total: f64, quick: bool) {
    let mut csv = String::from(
        "problem,bending,integrator,dt,edge_length,reuse,outcome,error,wall_s,steps,newton,cg,factorizations,rejected,dofs,vertices,peak_rss_bytes,errors\n",
    );
    for r in runs {
        let errs: Vec<String> = r
            .errors
            .iter()
            .map(|(n, e)| format!("{n}={e:.6e}"))
            .collect();
        let _ = writeln!(
            csv,
            "{},{},{},{:.6e},{:.6e},{},{},{:.6e},{:.4},{},{},{},{},{},{},{},{},{}",
            r.problem,
            r.config.bending.name(),
            r.config.integrator.name(),
            r.config.dt,
            r.config.edge_length,
            r.config.reuse,
            r.outcome.name(),
            r.error,
            r.wall_seconds,
            r.steps,
            r.newton,
            r.cg,
            r.factorizations,
            r.rejected,
            r.dofs,
            r.vertices,
            r.peak_rss.unwrap_or(0),
            errs.join(";")
        );
    }
    // serde_json writes non-finite numbers (a diverged run's error) as null.
    let rows: Vec<serde_json::Value> = runs
        .iter()
        .map(|r| {
            let errors: serde_json::Map<String, serde_json::Value> = r
                .errors
                .iter()
                .map(|(n, e)| (n.to_string(), serde_json::json!(e)))
                .collect();
            serde_json::json!({
                "problem": r.problem,
                "bending": r.config.bending.name(),
                "integrator": r.config.integrator.name(),
                "dt": r.config.dt,
                "edge_length": r.config.edge_length,
                "reuse": r.config.reuse,
                "outcome": r.outcome.name(),
                "error": r.error,
                "errors": errors,
                "wall_s": r.wall_seconds,
                "steps": r.steps,
                "newton": r.newton,
                "cg": r.cg,
                "factorizations": r.factorizations,
                "rejected": r.rejected,
                "dofs": r.dofs,
                "peak_rss_bytes": r.peak_rss,
            })
        })
        .collect();
    let json = serde_json::json!({
        "bench": "speed_accuracy",
        "commit": machine::commit(),
        "cpu": format!("{}, {} cores", machine::cpu(), machine::cores()),
        "quick": quick,
        "total_s": total,
        "peak_memory": "VmHWM of the process after resetting it per run (clear_refs)",
        "headlines": headlines,
        "rows": rows,
    });
    let json = serde_json::to_string_pretty(&json).unwrap_or_default() + "\n";
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    let suffix = if quick { "_quick" } else { "" };
    if std::fs::create_dir_all(dir).is_ok() {
        let _ = std::fs::write(format!("{dir}/speed_accuracy{suffix}.csv"), csv);
        let _ = std::fs::write(format!("{dir}/speed_accuracy{suffix}.json"), json);
    }
}

const W: u32 = 800;
const H: u32 = 500;

/// Draws into an RGB buffer with `draw`, then writes it as a PNG.
fn png(
    name: &str,
    draw: impl FnOnce(DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<(), String> {
    let mut buf = vec![0u8; (W * H * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (W, H)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(root.clone())?;
        root.present().map_err(|e| e.to_string())?;
    }
    let path = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/charts"))
        .join(format!("{name}.png"));
    chart_files::write_png(&path, W, H, &buf)
}

fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    chart_files::log_range(v, (1e-3, 1.0))
}

type LogLogChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// A log–log chart of relative error (errors below 10⁻⁶ are drawn at 10⁻⁶ by the callers)
/// against what `x_desc` names, its axes drawn.
fn error_chart<'a, 'b>(
    root: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    x_desc: &str,
    x_label: fn(&f64) -> String,
) -> Result<LogLogChart<'a, 'b>, String> {
    let mut c = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 22))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x.log_scale(), y.log_scale())
        .map_err(|e| e.to_string())?;
    c.configure_mesh()
        .x_label_formatter(&x_label)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .x_desc(x_desc)
        .y_desc("relative error")
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(c)
}

/// Draws every chart; `prefix` goes before each file name (`quick/` keeps a quick run's
/// charts apart from the committed ones).
fn charts(runs: &[Run], prefix: &str) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    for p in problems(runs).iter().filter(|p| !map_only(p)) {
        let rs: Vec<&Run> = runs
            .iter()
            .filter(|r| &r.problem == p && usable(r))
            .collect();
        let (x0, x1) = bounds(rs.iter().map(|r| r.wall_seconds));
        let (y0, y1) = bounds(rs.iter().map(|r| r.error.max(1e-6)));
        // Each bending model's Pareto front: no other run of it both faster and more accurate.
        let front = |bending: BendingModel| {
            let of: Vec<&Run> = rs
                .iter()
                .copied()
                .filter(|r| r.config.bending == bending)
                .collect();
            let mut front: Vec<&Run> = of
                .iter()
                .copied()
                .filter(|r| {
                    !of.iter().any(|o| {
                        o.wall_seconds <= r.wall_seconds
                            && o.error <= r.error
                            && (o.wall_seconds < r.wall_seconds || o.error < r.error)
                    })
                })
                .collect();
            front.sort_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
            front
        };
        png(&format!("{prefix}pareto-{p}"), |root| {
            let mut c = error_chart(
                &root,
                &format!("{p}: error against wall time"),
                (x0..x1, y0..y1),
                "wall time (s)",
                |v| format!("{v:.1e}"),
            )?;
            for (bending, col) in [
                (BendingModel::Hinge, BLACK),
                (BendingModel::Midedge, RGBColor(120, 60, 160)),
            ] {
                let f = front(bending);
                if f.is_empty() {
                    continue;
                }
                c.draw_series(LineSeries::new(
                    f.iter().map(|r| (r.wall_seconds, r.error.max(1e-6))),
                    col.stroke_width(2),
                ))
                .map_err(e)?
                .label(format!("Pareto front, {}", bending.name()))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
            }
            c.draw_series(LineSeries::new(
                [(x0, 0.01), (x1, 0.01)],
                RGBColor(150, 150, 150),
            ))
            .map_err(e)?
            .label("1 %")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(150, 150, 150)));
            for integ in INTEGRATORS {
                let pts: Vec<&&Run> = rs.iter().filter(|r| r.config.integrator == integ).collect();
                if pts.is_empty() {
                    continue;
                }
                let col = colour(integ);
                c.draw_series(pts.iter().map(|r| {
                    let at = (r.wall_seconds, r.error.max(1e-6));
                    let style = if r.config.reuse {
                        col.filled()
                    } else {
                        col.stroke_width(1)
                    };
                    match r.config.bending {
                        BendingModel::Hinge => Circle::new(at, 4, style).into_dyn(),
                        BendingModel::Midedge => TriangleMarker::new(at, 5, style).into_dyn(),
                    }
                }))
                .map_err(e)?
                .label(format!(
                    "{} (hollow: no reuse; triangles: mid-edge)",
                    integ.name()
                ))
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(e)?;
            Ok(())
        })?;
    }

    // Stability maps on the swing, one panel per integrator: dt against edge length, and dt
    // against the paper's stiffness.
    let swing: Vec<&Run> = runs
        .iter()
        .filter(|r| r.problem == "swing" || r.problem == "swing-explicit")
        .collect();
    stability_map(
        &format!("{prefix}stability"),
        &swing,
        |r| r.config.edge_length,
        "edge (m)",
        "swing, 0.8 s (explicit: at most 4000 steps)",
    )?;
    let stiff: Vec<&Run> = runs
        .iter()
        .filter(|r| r.problem == "swing-stiffness")
        .collect();
    if !stiff.is_empty() {
        stability_map(
            &format!("{prefix}stability-stiffness"),
            &stiff,
            |r| r.get("youngs_scale").unwrap_or(f64::NAN),
            "E / E(printer paper)",
            "swing on 10 mm edges, 0.8 s (explicit: at most 4000 steps)",
        )?;
    }

    // Accuracy against degrees of freedom: the least error per problem and mesh.
    png(&format!("{prefix}accuracy-vs-dofs"), |root| {
        let ps: Vec<String> = problems(runs)
            .into_iter()
            .filter(|p| !map_only(p))
            .collect();
        let rs: Vec<&Run> = runs
            .iter()
            .filter(|r| usable(r) && ps.contains(&r.problem))
            .collect();
        let (x0, x1) = bounds(rs.iter().map(|r| r.dofs as f64));
        let (y0, y1) = bounds(rs.iter().map(|r| r.error.max(1e-6)));
        let mut c = error_chart(
            &root,
            "least error against degrees of freedom",
            (x0..x1, y0..y1),
            "degrees of freedom",
            |v| format!("{v:.0}"),
        )?;
        let series = ps
            .iter()
            .enumerate()
            .flat_map(|(i, p)| BENDINGS.map(|b| (i, p, b)));
        for (i, p, bending) in series {
            let mut pts: Vec<(f64, f64)> = Vec::new();
            for r in rs
                .iter()
                .filter(|r| &r.problem == p && r.config.bending == bending)
            {
                let x = r.dofs as f64;
                let y = r.error.max(1e-6);
                match pts.iter_mut().find(|q| q.0 == x) {
                    Some(q) => q.1 = q.1.min(y),
                    None => pts.push((x, y)),
                }
            }
            if pts.is_empty() {
                continue;
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let col = Palette99::pick(i).to_rgba();
            let label = match bending {
                BendingModel::Hinge => p.clone(),
                BendingModel::Midedge => format!("{p}, mid-edge (triangles, thin)"),
            };
            let width = if bending == BendingModel::Hinge { 2 } else { 1 };
            c.draw_series(LineSeries::new(pts.clone(), col.stroke_width(width)))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
            c.draw_series(pts.iter().map(|&q| match bending {
                BendingModel::Hinge => Circle::new(q, 3, col.filled()).into_dyn(),
                BendingModel::Midedge => TriangleMarker::new(q, 4, col.filled()).into_dyn(),
            }))
            .map_err(e)?;
        }
        c.draw_series(LineSeries::new(
            [(x0, 0.01), (x1, 0.01)],
            RGBColor(150, 150, 150),
        ))
        .map_err(e)?;
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        Ok(())
    })
}

/// A stability map: dt against `y` of each run, one panel per integrator; green dot stable,
/// red cross diverged, blue triangle too damped.
fn stability_map(
    name: &str,
    runs: &[&Run],
    y: impl Fn(&Run) -> f64,
    y_desc: &str,
    what: &str,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    png(name, |root| {
        let (top, bottom) = root.split_vertically(H - 28);
        let panels = top.split_evenly((1, 5));
        let (x0, x1) = bounds(runs.iter().map(|r| r.config.dt));
        let (y0, y1) = bounds(runs.iter().map(|r| y(r)));
        // One label per value drawn (a log axis would label only decades).
        let mut ys: Vec<f64> = runs
            .iter()
            .map(|r| y(r))
            .filter(|v| v.is_finite())
            .collect();
        ys.sort_by(f64::total_cmp);
        ys.dedup();
        for (panel, integ) in panels.iter().zip([
            Integrator::BackwardEuler,
            Integrator::NEWMARK,
            Integrator::NEWMARK_DAMPED,
            Integrator::ExplicitEuler,
            Integrator::SymplecticEuler,
        ]) {
            let mut c = ChartBuilder::on(panel)
                .caption(integ.name(), ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(30)
                .y_label_area_size(44)
                .build_cartesian_2d(
                    (x0..x1).log_scale(),
                    (y0..y1).log_scale().with_key_points(ys.clone()),
                )
                .map_err(e)?;
            c.configure_mesh()
                .x_labels(3)
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .y_label_formatter(&|v| {
                    if *v < 0.01 {
                        format!("{v:.0e}")
                    } else {
                        format!("{v:.3}")
                    }
                })
                .x_desc("dt (s)")
                .y_desc(y_desc)
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(e)?;
            c.draw_series(
                runs.iter()
                    .filter(|r| r.config.integrator == integ)
                    .map(|r| {
                        let col = match r.outcome {
                            Outcome::Stable => RGBColor(0, 158, 115),
                            Outcome::Diverged(_) => RGBColor(213, 0, 0),
                            _ => RGBColor(0, 90, 200),
                        };
                        let at = (r.config.dt, y(r));
                        match r.outcome {
                            Outcome::Diverged(_) => {
                                Cross::new(at, 6, col.stroke_width(2)).into_dyn()
                            }
                            Outcome::Stable => Circle::new(at, 6, col.filled()).into_dyn(),
                            _ => TriangleMarker::new(at, 7, col.filled()).into_dyn(),
                        }
                    }),
            )
            .map_err(e)?;
        }
        bottom
            .draw(&Text::new(
                format!(
                    "{what}   green dot: stable   red cross: diverged   blue triangle: too damped (amplitude < 1/2)"
                ),
                (10, 6),
                ("sans-serif", 13),
            ))
            .map_err(e)?;
        Ok(())
    })
}
