//! Cost of implicit steps during a fold against the one-factorisation floor: ms per step,
//! Newton iterations and numeric factorisations per step, the split into assembly / line
//! search / numeric factorisation / solve, and peak memory, for sheets of about 1k, 4k and
//! 16k vertices (and 40k, 100k on request), each implicit integrator, with and without
//! factorisation reuse.
//!
//! `cargo bench -p shell-core --bench solver_step [-- MAX_VERTICES [INTEGRATOR ...]]` prints
//! a table and writes `bench/results/solver_step.json`; MAX_VERTICES defaults to 16000 and
//! the integrators to `backward-euler newmark quasi-static` (past 16k vertices only the first
//! of them runs, without reuse). With a TrueType font (DejaVu
//! Sans, or the file named by `SPEED_ACCURACY_FONT`) it draws `bench/charts/solver-step.png`:
//! ms per step against free dofs, the floor, and, when `bench/results/solver_step_before.json`
//! exists (the same bench at an earlier commit), those rows as "before". `-- chart` redraws
//! the chart from the JSON files without running anything.
//!
//! The floor of a step is one assembly of the Hessian plus one numeric factorisation and
//! solve of its matrix, timed on the flat sheet (best of three).

#[path = "../../../bench/chart_files.rs"]
mod chart_files;
#[path = "../../../bench/machine.rs"]
mod machine;

use std::time::Instant;

use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use plotters::prelude::*;
use shell_core::assembly::{Assembler, Pattern};
use shell_core::linsolve::{LinearOptions, LinearSolver};
use shell_core::{
    step, AngleRamp, Eval, Hessian, Integrator, Material, ModelOptions, Pins, Ramp, Schedule,
    ShellModel, SolverParams, State, Workspace,
};

const SIDE: f64 = 0.15;
const DT: f64 = 1.0 / 60.0;

/// One integrator × reuse run on one sheet.
struct Row {
    vertices: usize,
    dofs: usize,
    integrator: &'static str,
    reuse: bool,
    steps: usize,
    wall: f64,
    newton: usize,
    assembly: f64,
    line_search: f64,
    factor: f64,
    solve: f64,
    factorizations: usize,
    cg: usize,
    rejected: usize,
    /// One assembly + one factorisation + one solve (s).
    floor: f64,
    /// Peak resident memory during the run (bytes).
    peak_rss: Option<u64>,
}

impl Row {
    fn per_step(&self, s: f64) -> f64 {
        1e3 * s / self.steps.max(1) as f64
    }

    fn json(&self) -> String {
        format!(
            "{{\"vertices\":{},\"dofs\":{},\"integrator\":\"{}\",\"reuse\":{},\"steps\":{},\"wall_s\":{:.4},\"newton\":{},\"assembly_s\":{:.4},\"line_search_s\":{:.4},\"factor_s\":{:.4},\"solve_s\":{:.4},\"factorizations\":{},\"cg\":{},\"rejected\":{},\"floor_s\":{:.5},\"peak_rss_bytes\":{}}}",
            self.vertices,
            self.dofs,
            self.integrator,
            self.reuse,
            self.steps,
            self.wall,
            self.newton,
            self.assembly,
            self.line_search,
            self.factor,
            self.solve,
            self.factorizations,
            self.cg,
            self.rejected,
            self.floor,
            self.peak_rss.map_or("null".to_string(), |b| b.to_string())
        )
    }
}

/// A square sheet of about `target` vertices with a diagonal valley crease ramped to 170°
/// over 1 s, pinned on a wedge at its lower right.
struct Sheet {
    mesh: Mesh,
    model: ShellModel,
    schedule: Schedule,
    pinned: Vec<usize>,
}

impl Sheet {
    fn new(target: usize) -> Sheet {
        let h = (SIDE * SIDE / (target as f64 * 3f64.sqrt() / 2.0)).sqrt();
        let mut mesh = Mesh::rectangle(SIDE, SIDE, Resolution::EdgeLength(h)).expect("sheet");
        let id = mesh.new_fold_id();
        mesh.insert_segment(
            [0.0, 0.0],
            [SIDE, SIDE],
            Crease::new(id, 170.0),
            &InsertOptions::default(),
        )
        .expect("fold");
        let mat = Material::preset("kami").expect("preset");
        let model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).expect("model");
        let mut schedule = Schedule::new();
        for (i, hg) in model.hinges().iter().enumerate() {
            if hg.kind.is_crease() {
                schedule
                    .push(AngleRamp {
                        hinge: i,
                        from: 0.0,
                        to: 170f64.to_radians(),
                        start: 0.0,
                        duration: 1.0,
                        ramp: Ramp::Linear,
                    })
                    .expect("ramp");
            }
        }
        let pinned = mesh
            .vertices()
            .filter(|&v| {
                let p = mesh.uv(v);
                p[1] < 0.2 * p[0]
            })
            .map(|v| v.idx())
            .collect();
        Sheet {
            mesh,
            model,
            schedule,
            pinned,
        }
    }

    fn pins(&self, state: &State) -> Pins {
        let mut pins = Pins::new(self.mesh.n_vertices());
        for &v in &self.pinned {
            pins.pin(v, state.x[v]);
        }
        pins
    }

    /// One assembly, factorisation and solve on the flat sheet (best of three), and the
    /// number of free dofs.
    fn floor(&self) -> (f64, usize) {
        let state = State::flat(&self.mesh);
        let pins = self.pins(&state);
        let (dof, n) = pins.dof_map(self.model.n_vertices());
        let pat = Pattern::new(&self.model, &state.x, dof, n).expect("pattern");
        let mut solver = LinearSolver::new(&pat).expect("symbolic");
        let masses = self.model.lumped_masses();
        let (mut values, mut grad) = (vec![0.0; pat.nnz()], vec![0.0; pat.n]);
        let mut x = vec![0.0; pat.n];
        let no_reuse = LinearOptions {
            reuse_factorization: false,
            ..LinearOptions::default()
        };
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t0 = Instant::now();
            {
                let mut asm = Assembler::new(&pat, &mut values, &mut grad);
                self.model
                    .eval(&state.x, Eval::Hessian(Hessian::Exact), &mut asm)
                    .expect("eval");
            }
            // The inertia term of a backward-Euler step keeps the flat sheet's matrix
            // positive definite, as in a real step.
            for (v, &d) in pat.dof.iter().enumerate() {
                if d != usize::MAX {
                    for c in 0..3 {
                        values[pat.diag[d + c]] += masses[v] / (DT * DT);
                    }
                }
            }
            solver.invalidate();
            solver
                .solve(&pat, &values, &grad, &mut x, &no_reuse)
                .expect("solve");
            best = best.min(t0.elapsed().as_secs_f64());
        }
        (best, n)
    }

    fn run(&self, integ: Integrator, reuse: bool, steps: usize, floor: (f64, usize)) -> Row {
        let mut model = self.model.clone();
        let mut state = State::flat(&self.mesh);
        let pins = self.pins(&state);
        let mut params = SolverParams::new(integ);
        params.linear.reuse_factorization = reuse;
        let mut ws = Workspace::new();
        let mut r = Row {
            vertices: self.mesh.n_vertices(),
            dofs: floor.1,
            integrator: integ.name(),
            reuse,
            steps: 0,
            wall: 0.0,
            newton: 0,
            assembly: 0.0,
            line_search: 0.0,
            factor: 0.0,
            solve: 0.0,
            factorizations: 0,
            cg: 0,
            rejected: 0,
            floor: floor.0,
            peak_rss: None,
        };
        reset_peak_rss();
        let t0 = Instant::now();
        for _ in 0..steps {
            match step(
                &params,
                &mut model,
                &mut state,
                &pins,
                &self.schedule,
                DT,
                &mut ws,
            ) {
                Ok(d) => {
                    r.steps += 1;
                    r.newton += d.newton_iterations;
                    r.assembly += d.assembly_seconds;
                    r.line_search += d.line_search_seconds;
                    r.factor += d.factor_seconds;
                    r.solve += d.solve_seconds;
                    r.factorizations += d.factorizations;
                    r.cg += d.cg_iterations;
                    r.rejected += d.rejected;
                }
                Err(e) => {
                    eprintln!("{} vertices, {}: {e}", r.vertices, integ.name());
                    break;
                }
            }
        }
        r.wall = t0.elapsed().as_secs_f64();
        r.peak_rss = peak_rss();
        r
    }
}

fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn print_row(r: &Row) {
    let per = |n: usize| n as f64 / r.steps.max(1) as f64;
    println!(
        "{:>6} {:>7} {:>15} {:>5} {:>5} {:>9.1} {:>6.2} {:>6.2} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>8.2} {:>6.1} {:>6} {:>4} {:>7.0}",
        r.vertices,
        r.dofs,
        r.integrator,
        r.reuse,
        r.steps,
        r.per_step(r.wall),
        per(r.newton),
        per(r.factorizations),
        r.per_step(r.assembly),
        r.per_step(r.line_search),
        r.per_step(r.factor),
        r.per_step(r.solve),
        1e3 * r.floor,
        r.per_step(r.wall) / (1e3 * r.floor),
        r.cg,
        r.rejected,
        r.peak_rss.unwrap_or(0) as f64 / 1048576.0
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench");
    let dir = format!("{root}/results");
    if args.iter().any(|a| a == "chart") {
        let json = std::fs::read_to_string(format!("{dir}/solver_step.json"))
            .expect("bench/results/solver_step.json (run the bench first)");
        draw(&rows_of(&json), root, &dir);
        return;
    }
    let max_v: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(16_000);
    let mut integrators: Vec<Integrator> = args
        .iter()
        .filter_map(|a| Integrator::from_name(a).ok())
        .collect();
    if integrators.is_empty() {
        integrators = vec![
            Integrator::BackwardEuler,
            Integrator::NEWMARK,
            Integrator::QuasiStatic,
        ];
    }
    println!(
        "{:>6} {:>7} {:>15} {:>5} {:>5} {:>9} {:>6} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6} {:>4} {:>7}",
        "verts", "dofs", "integrator", "reuse", "steps", "ms/step", "newt", "facts", "asm_ms",
        "ls_ms", "fact_ms", "solve_ms", "floor_ms", "xfloor", "cg", "rej", "MiB"
    );
    let mut rows = Vec::new();
    for target in [1_000usize, 4_000, 16_000, 40_000, 100_000] {
        if target > max_v {
            continue;
        }
        let sheet = Sheet::new(target);
        let floor = sheet.floor();
        let steps = match target {
            t if t >= 40_000 => 2,
            t if t >= 16_000 => 4,
            _ => 10,
        };
        // Past 16k vertices only the first integrator, without reuse: the others take
        // minutes per step there.
        let (integs, reuses): (&[Integrator], &[bool]) = if target > 16_000 {
            (&integrators[..1], &[false])
        } else {
            (&integrators, &[false, true])
        };
        for &integ in integs {
            for &reuse in reuses {
                let r = sheet.run(integ, reuse, steps, floor);
                print_row(&r);
                rows.push(r);
            }
        }
    }
    let json = format!(
        "{{\"bench\":\"solver_step\",\"commit\":\"{}\",\"cpu\":\"{}\",\"cores\":{},\"dt\":{},\"fold\":\"diagonal valley 170° over 1 s, kami 0.15 m\",\"rows\":[{}]}}\n",
        machine::commit(),
        machine::cpu().replace('"', "'"),
        machine::cores(),
        DT,
        rows.iter().map(Row::json).collect::<Vec<_>>().join(",")
    );
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(format!("{dir}/solver_step.json"), json);
    }
    draw(&rows, root, &dir);
}

/// Draws `bench/charts/solver-step.png` from `rows` and, where it exists,
/// `solver_step_before.json`.
fn draw(rows: &[Row], root: &str, dir: &str) {
    let mut before = std::fs::read_to_string(format!("{dir}/solver_step_before.json"))
        .map(|s| before_points(&s))
        .unwrap_or_default();
    // An earlier run that did not record free dofs folded the same sheets: take them from
    // the row of this run with as many vertices.
    for b in before.iter_mut().filter(|b| b.dofs.is_none()) {
        b.dofs = rows
            .iter()
            .find(|r| r.vertices == b.vertices)
            .map(|r| r.dofs as f64);
    }
    match chart_files::load_font() {
        Some(()) => {
            if let Err(e) = chart(rows, &before, &format!("{root}/charts/solver-step.png")) {
                eprintln!("chart: {e}");
            }
        }
        None => eprintln!("no TrueType font found: chart skipped (set SPEED_ACCURACY_FONT)"),
    }
}

/// A point of an earlier run: vertices, free dofs (where it recorded them), integrator,
/// reuse and ms per step.
struct Before {
    vertices: usize,
    dofs: Option<f64>,
    integrator: String,
    reuse: bool,
    ms: f64,
}

/// The row objects of a `solver_step.json` (none when it does not parse).
fn json_rows(json: &str) -> Vec<serde_json::Value> {
    let doc: serde_json::Value = serde_json::from_str(json).unwrap_or_default();
    doc["rows"].as_array().cloned().unwrap_or_default()
}

fn num(row: &serde_json::Value, key: &str) -> f64 {
    row[key].as_f64().unwrap_or(0.0)
}

/// This bench's rows read back from its JSON (to redraw the chart).
fn rows_of(json: &str) -> Vec<Row> {
    json_rows(json)
        .iter()
        .filter_map(|row| {
            let integrator = Integrator::from_name(row["integrator"].as_str()?)
                .ok()?
                .name();
            Some(Row {
                vertices: num(row, "vertices") as usize,
                dofs: num(row, "dofs") as usize,
                integrator,
                reuse: row["reuse"].as_bool()?,
                steps: num(row, "steps") as usize,
                wall: num(row, "wall_s"),
                newton: num(row, "newton") as usize,
                assembly: num(row, "assembly_s"),
                line_search: num(row, "line_search_s"),
                factor: num(row, "factor_s"),
                solve: num(row, "solve_s"),
                factorizations: num(row, "factorizations") as usize,
                cg: num(row, "cg") as usize,
                rejected: num(row, "rejected") as usize,
                floor: num(row, "floor_s"),
                peak_rss: row["peak_rss_bytes"].as_u64(),
            })
        })
        .collect()
}

/// Reads the rows of an earlier `solver_step.json`.
fn before_points(json: &str) -> Vec<Before> {
    json_rows(json)
        .iter()
        .filter_map(|row| {
            Some(Before {
                vertices: row["vertices"].as_u64()? as usize,
                dofs: row["dofs"].as_f64(),
                integrator: row["integrator"].as_str()?.to_string(),
                reuse: row["reuse"].as_bool()?,
                ms: 1e3 * row["wall_s"].as_f64()? / row["steps"].as_f64()?.max(1.0),
            })
        })
        .collect()
}

fn colour(name: &str) -> RGBColor {
    match name {
        "backward-euler" => RGBColor(213, 94, 0),
        "newmark" => RGBColor(0, 158, 115),
        _ => RGBColor(0, 114, 178),
    }
}

/// Left: ms per step against free dofs (log–log), after (solid) and before (dashed, where
/// known) per integrator without reuse, and the floor (black). Right: the split of the
/// backward-Euler step without reuse into assembly, line search, factorisation, solve and
/// the rest, per size.
fn chart(rows: &[Row], before: &[Before], path: &str) -> Result<(), String> {
    let (w, h) = (1200u32, 560u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (left, right) = root.split_horizontally(700);
        per_step_panel(&left, rows, before)?;
        split_panel(&right, rows)?;
        root.present().map_err(|e| e.to_string())?;
    }
    chart_files::write_png(std::path::Path::new(path), w, h, &buf)
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn per_step_panel(area: &Area, rows: &[Row], before: &[Before]) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let xs = rows
        .iter()
        .map(|r| r.dofs as f64)
        .chain(before.iter().filter_map(|b| b.dofs));
    let ys = rows
        .iter()
        .flat_map(|r| [r.per_step(r.wall), 1e3 * r.floor])
        .chain(before.iter().map(|b| b.ms));
    let (x0, x1) = span(xs);
    let (y0, y1) = span(ys);
    let mut c = ChartBuilder::on(area)
        .caption(
            "implicit step: ms per step against free dofs",
            ("sans-serif", 20),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("free dofs")
        .y_desc("ms per step")
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(e)?;
    let mut floor: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.dofs as f64, 1e3 * r.floor))
        .collect();
    floor.sort_by(|a, b| a.0.total_cmp(&b.0));
    floor.dedup_by(|a, b| a.0 == b.0);
    c.draw_series(LineSeries::new(floor, BLACK.stroke_width(2)))
        .map_err(e)?
        .label("floor: 1 assembly + 1 factorisation")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    for name in ["backward-euler", "newmark", "quasi-static"] {
        let col = colour(name);
        let after: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.integrator == name && !r.reuse && r.steps > 0)
            .map(|r| (r.dofs as f64, r.per_step(r.wall)))
            .collect();
        if !after.is_empty() {
            c.draw_series(LineSeries::new(after.clone(), col.stroke_width(2)))
                .map_err(e)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
            c.draw_series(after.iter().map(|&p| Circle::new(p, 4, col.filled())))
                .map_err(e)?;
        }
        let old: Vec<(f64, f64)> = before
            .iter()
            .filter(|b| b.integrator == name && !b.reuse)
            .filter_map(|b| Some((b.dofs?, b.ms)))
            .collect();
        if !old.is_empty() {
            c.draw_series(DashedLineSeries::new(
                old.clone(),
                6,
                4,
                col.stroke_width(1),
            ))
            .map_err(e)?
            .label(format!("{name}, before"))
            .legend(move |(x, y)| Cross::new((x + 10, y), 4, col));
            c.draw_series(old.iter().map(|&p| Cross::new(p, 4, col)))
                .map_err(e)?;
        }
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)
}

fn split_panel(area: &Area, rows: &[Row]) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let be: Vec<&Row> = rows
        .iter()
        .filter(|r| r.integrator == "backward-euler" && !r.reuse && r.steps > 0)
        .collect();
    if be.is_empty() {
        return Ok(());
    }
    let parts = |r: &Row| -> [f64; 5] {
        let total = r.wall.max(1e-12);
        let known = [r.assembly, r.line_search, r.factor, r.solve];
        let rest = (total - known.iter().sum::<f64>()).max(0.0);
        [
            known[0] / total,
            known[1] / total,
            known[2] / total,
            known[3] / total,
            rest / total,
        ]
    };
    let names = ["assembly", "line search", "factorisation", "solve", "other"];
    let cols = [
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(160, 160, 160),
    ];
    let mut c = ChartBuilder::on(area)
        .caption(
            "backward Euler: where a step's time goes",
            ("sans-serif", 20),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..be.len() as f64, 0.0..1.45)
        .map_err(e)?;
    c.configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc("fraction of the step")
        .draw()
        .map_err(e)?;
    c.draw_series(be.iter().enumerate().map(|(i, r)| {
        Text::new(
            format!("{}k dofs", (r.dofs as f64 / 1e3).round()),
            (i as f64 + 0.12, 1.04),
            ("sans-serif", 13),
        )
    }))
    .map_err(e)?;
    for (k, name) in names.iter().enumerate() {
        let col = cols[k];
        c.draw_series(be.iter().enumerate().map(|(i, r)| {
            let p = parts(r);
            let lo: f64 = p[..k].iter().sum();
            Rectangle::new(
                [(i as f64 + 0.15, lo), (i as f64 + 0.85, lo + p[k])],
                col.filled(),
            )
        }))
        .map_err(e)?
        .label(*name)
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], col.filled()));
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)
}

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    chart_files::log_range(v, (1.0, 10.0))
}
