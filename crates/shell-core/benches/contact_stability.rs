//! Where contact methods fail: the barrier with continuous collision detection against a
//! plain penalty spring of the same stiffness where layers rest
//! (`shell_core::contact::penalty`), over the time step.
//!
//! The scene is the fast fold in half of shell-core's contact tests: a 0.1 × 0.05 m kami
//! sheet, near-equilateral triangles of 5 mm edges, a crease across u = 0.05 ramped to 180°
//! in 0.05 s (the flap's edge swings at about 3 m/s), then 0.5 s of settling, backward
//! Euler. Each method runs at dt = 1/480 … 1/15 s. Every recorded frame is checked with
//! `ContactSet` (the barrier's pair set, whatever the method): the frames where an edge
//! passes through a face (crossed), the frames with a pair closer than the thickness t, and
//! the smallest pair distance over the run (in t); with the wall time, Newton iterations per
//! step and the crease angle at the end. A run that fails reports its error.
//!
//! `cargo bench -p shell-core --bench contact_stability` prints a table, writes
//! `bench/results/contact_stability.json` (commit, CPU, cores) and draws
//! `bench/charts/contact-stability.png` (the crease angle at the end against dt, one marker
//! per run).

#[path = "../../../bench/chart_files.rs"]
mod chart_files;
#[path = "../../../bench/machine.rs"]
mod machine;

use std::time::Instant;

use fold_mesh::{Mesh, Resolution};
use plotters::prelude::*;
use serde_json::{json, Value};
use shell_core::contact::{ContactMethod, ContactParams, ContactSet};
use shell_core::energy::AngleParam;
use shell_core::{
    CreaseLine, Integrator, Material, ModelOptions, Ramp, Simulation, SolverParams, Vec3,
};

const SHEET: (f64, f64) = (0.1, 0.05);
const EDGE: f64 = 0.005;
const FOLD_S: f64 = 0.05;
const SETTLE_S: f64 = 0.5;
const DTS: [f64; 6] = [
    1.0 / 480.0,
    1.0 / 240.0,
    1.0 / 120.0,
    1.0 / 60.0,
    1.0 / 30.0,
    1.0 / 15.0,
];

struct Run {
    method: ContactMethod,
    dt: f64,
    steps: usize,
    steps_done: usize,
    wall_s: f64,
    newton: usize,
    /// Frames with an edge through a face, and with a pair closer than t.
    crossed_frames: usize,
    close_frames: usize,
    /// Smallest pair distance over the frames, in thicknesses (∞ with no pair in reach).
    min_distance_t: f64,
    crease_end_deg: f64,
    error: Option<String>,
}

fn method_name(m: ContactMethod) -> &'static str {
    match m {
        ContactMethod::Barrier => "barrier+ccd",
        ContactMethod::Penalty => "penalty",
    }
}

fn sheet(method: ContactMethod) -> Simulation {
    let mesh = Mesh::rectangle(SHEET.0, SHEET.1, Resolution::EdgeLength(EDGE)).unwrap();
    let mut p = SolverParams::new(Integrator::BackwardEuler);
    p.contact = Some(ContactParams {
        method,
        ..ContactParams::default()
    });
    let kami = Material::preset("kami").unwrap();
    let mut s = Simulation::new(mesh, kami, ModelOptions::default(), p).unwrap();
    s.fold(
        &[CreaseLine {
            from: [SHEET.0 / 2.0, 0.0],
            to: [SHEET.0 / 2.0, SHEET.1],
            angle_deg: 180.0,
        }],
        FOLD_S,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    s
}

fn crease_max(sim: &Simulation) -> f64 {
    let a = sim.model().angles(&sim.state().x);
    (0..a.len())
        .filter(|&i| sim.model().is_crease(i))
        .map(|i| a[i].to_degrees())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn run(method: ContactMethod, dt: f64) -> Run {
    let mut sim = sheet(method);
    let mut check = ContactSet::new(sim.model(), &ContactParams::default()).unwrap();
    let t = sim.model().material().thickness();
    let steps = ((FOLD_S + SETTLE_S) / dt).ceil() as usize;
    let mut out = Run {
        method,
        dt,
        steps,
        steps_done: 0,
        wall_s: 0.0,
        newton: 0,
        crossed_frames: 0,
        close_frames: 0,
        min_distance_t: f64::INFINITY,
        crease_end_deg: f64::NAN,
        error: None,
    };
    for _ in 0..steps {
        let t0 = Instant::now();
        let step = sim.step(dt);
        out.wall_s += t0.elapsed().as_secs_f64();
        match step {
            Ok(d) => out.newton += d.newton_iterations,
            Err(e) => {
                out.error = Some(e.to_string());
                break;
            }
        }
        out.steps_done += 1;
        let x: &[Vec3] = &sim.state().x;
        check.update(x, x);
        if check.edge_through_face(x).is_some() {
            out.crossed_frames += 1;
        }
        if check.intersection(x).is_some_and(|i| i.distance > 0.0) {
            out.close_frames += 1;
        }
        let gap = check.eval(x, None, |_, _, _| {}).min_gap;
        out.min_distance_t = out.min_distance_t.min((gap + t) / t);
    }
    out.crease_end_deg = crease_max(&sim);
    out
}

fn to_json(r: &Run) -> Value {
    let finite = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "method": method_name(r.method),
        "dt": r.dt,
        "steps": r.steps,
        "steps_done": r.steps_done,
        "wall_s": r.wall_s,
        "newton_per_step": r.newton as f64 / r.steps_done.max(1) as f64,
        "crossed_frames": r.crossed_frames,
        "closer_than_t_frames": r.close_frames,
        "min_distance_t": finite(r.min_distance_t),
        "crease_end_deg": finite(r.crease_end_deg),
        "error": r.error,
    })
}

fn chart(runs: &[Run], path: &std::path::Path) -> Result<(), String> {
    const W: u32 = 760;
    const H: u32 = 420;
    let mut buf = vec![255u8; (W * H * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (W, H)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let (top, bottom) = root.split_vertically(H - 40);
        let ys = runs
            .iter()
            .map(|r| r.crease_end_deg)
            .filter(|v| v.is_finite());
        let y1 = ys.fold(200.0f64, f64::max) + 10.0;
        let (x0, x1) = (DTS[0] / 1.5, DTS[5] * 1.5);
        let mut c = ChartBuilder::on(&top)
            .caption(
                "fast fold in half to 180°: the crease at the end (beyond 180°: the flap went through)",
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(54)
            .build_cartesian_2d((x0..x1).log_scale().with_key_points(DTS.to_vec()), 150.0..y1)
            .map_err(e)?;
        c.configure_mesh()
            .x_desc("dt (s)")
            .y_desc("crease angle at the end (°)")
            .x_label_formatter(&|v| format!("1/{:.0}", 1.0 / v))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        c.draw_series(LineSeries::new(
            [(x0, 180.0), (x1, 180.0)],
            RGBColor(150, 150, 150).stroke_width(1),
        ))
        .map_err(e)?;
        for r in runs {
            let col = match r.method {
                ContactMethod::Barrier => RGBColor(0, 158, 115),
                ContactMethod::Penalty => RGBColor(213, 94, 0),
            };
            // Barrier points a little left, penalty a little right, so both show.
            let shift = match r.method {
                ContactMethod::Barrier => 0.93,
                ContactMethod::Penalty => 1.07,
            };
            let at = (r.dt * shift, r.crease_end_deg);
            let marker = if r.error.is_some() {
                Cross::new(at, 7, col.stroke_width(2)).into_dyn()
            } else if r.crossed_frames > 0 {
                TriangleMarker::new(at, 7, col.filled()).into_dyn()
            } else {
                Circle::new(at, 6, col.filled()).into_dyn()
            };
            c.draw_series(std::iter::once(marker)).map_err(e)?;
        }
        bottom
            .draw(&Text::new(
                "green: barrier + CCD   orange: penalty (same stiffness at rest)   dot: never crossed   triangle: crossed   cross: failed   grey: 180°",
                (10, 12),
                ("sans-serif", 12),
            ))
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    chart_files::write_png(path, W, H, &buf)
}

fn main() {
    let start = Instant::now();
    let mut runs = Vec::new();
    println!(
        "{:>12} {:>7} {:>6} {:>8} {:>7} {:>8} {:>7} {:>9} {:>8}  error",
        "method", "dt", "steps", "wall_s", "newton", "crossed", "<t", "min d/t", "crease°"
    );
    for &dt in &DTS {
        for method in [ContactMethod::Barrier, ContactMethod::Penalty] {
            let r = run(method, dt);
            println!(
                "{:>12} {:>7} {:>3}/{:<3} {:>7.2} {:>7.2} {:>8} {:>7} {:>9.3} {:>8.2}  {}",
                method_name(method),
                format!("1/{:.0}", 1.0 / dt),
                r.steps_done,
                r.steps,
                r.wall_s,
                r.newton as f64 / r.steps_done.max(1) as f64,
                r.crossed_frames,
                r.close_frames,
                r.min_distance_t,
                r.crease_end_deg,
                r.error.as_deref().unwrap_or("")
            );
            runs.push(r);
        }
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if chart_files::load_font().is_some() {
        let png = root.join("bench/charts/contact-stability.png");
        if let Err(e) = chart(&runs, &png) {
            eprintln!("chart not drawn: {e}");
        }
    } else {
        eprintln!("no font: chart skipped");
    }
    let out = json!({
        "bench": "contact_stability",
        "commit": machine::commit(),
        "uncommitted": machine::uncommitted(),
        "cpu": machine::cpu(),
        "cores": machine::cores(),
        "scene": "kami 0.1 x 0.05 m, edge 5 mm, crease at u = 0.05 to 180 deg in 0.05 s, 0.5 s settling, backward Euler",
        "runs": runs.iter().map(to_json).collect::<Vec<_>>(),
        "total_s": start.elapsed().as_secs_f64(),
    });
    let path = root.join("bench/results/contact_stability.json");
    std::fs::write(&path, serde_json::to_string_pretty(&out).unwrap() + "\n").unwrap();
    println!("wrote {}", path.display());
}
