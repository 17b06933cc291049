//! Cost of every scene in `assets/` as `shellfold run` folds it: steps, Newton iterations
//! and numeric factorisations per step, wall time (the physics only: no recording, no
//! image), the split into assembly / line search / factorisation / solve, how far each
//! crease ends from its target, and a checksum of the final positions (equal checksums:
//! bit-identical results).
//!
//! `cargo bench -p shell-core --bench scenes [-- NAME ...] [-- --out FILE] [-- --bending
//! MODEL]` prints a table and writes `bench/results/scenes.json` (or FILE, relative to the
//! repository's root); NAME picks assets by file stem, MODEL (`hinge` or `midedge`) replaces
//! every script's `[paper] bending`.

#[path = "../../../bench/machine.rs"]
mod machine;

use std::hash::{DefaultHasher, Hash, Hasher};
use std::ops::ControlFlow;
use std::time::Instant;

use shell_core::script::{apply, build, parse_script, ScriptEvent};

/// One scene's run.
struct Row {
    name: String,
    steps: usize,
    substeps: usize,
    newton: usize,
    factorizations: usize,
    rejected: usize,
    wall: f64,
    assembly: f64,
    line_search: f64,
    factor: f64,
    solve: f64,
    /// Largest and mean |angle − its last rest angle| over crease hinges (degrees).
    crease_max: f64,
    crease_mean: f64,
    /// Hash of the final positions' bits.
    checksum: u64,
}

impl Row {
    fn per_step(&self, n: usize) -> f64 {
        n as f64 / self.steps.max(1) as f64
    }

    fn json(&self) -> String {
        format!(
            "{{\"scene\":\"{}\",\"steps\":{},\"substeps\":{},\"newton_per_step\":{:.3},\"factorizations_per_step\":{:.3},\"rejected\":{},\"wall_s\":{:.4},\"ms_per_step\":{:.3},\"assembly_s\":{:.4},\"line_search_s\":{:.4},\"factor_s\":{:.4},\"solve_s\":{:.4},\"crease_max_deg\":{:.4},\"crease_mean_deg\":{:.4},\"checksum\":\"{:016x}\"}}",
            self.name,
            self.steps,
            self.substeps,
            self.per_step(self.newton),
            self.per_step(self.factorizations),
            self.rejected,
            self.wall,
            1e3 * self.wall / self.steps.max(1) as f64,
            self.assembly,
            self.line_search,
            self.factor,
            self.solve,
            self.crease_max,
            self.crease_mean,
            self.checksum
        )
    }
}

fn run(path: &std::path::Path, bending: Option<&str>) -> Row {
    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).unwrap();
    let mut script = parse_script(&text, &path.to_string_lossy()).unwrap();
    if let Some(b) = bending {
        script.paper.bending = Some(b.to_string());
    }
    let mut sim = build(&script).unwrap();
    let mut row = Row {
        name,
        steps: 0,
        substeps: 0,
        newton: 0,
        factorizations: 0,
        rejected: 0,
        wall: 0.0,
        assembly: 0.0,
        line_search: 0.0,
        factor: 0.0,
        solve: 0.0,
        crease_max: 0.0,
        crease_mean: 0.0,
        checksum: 0,
    };
    let t0 = Instant::now();
    apply(&script, &mut sim, |_, e| {
        if let ScriptEvent::Stepped(d) = e {
            row.steps += 1;
            row.substeps += d.substeps;
            row.newton += d.newton_iterations;
            row.factorizations += d.factorizations;
            row.rejected += d.rejected;
            row.assembly += d.assembly_seconds;
            row.line_search += d.line_search_seconds;
            row.factor += d.factor_seconds;
            row.solve += d.solve_seconds;
        }
        ControlFlow::Continue(())
    })
    .map_err(|(k, e)| format!("{}: step {}: {e}", row.name, k + 1))
    .unwrap();
    row.wall = t0.elapsed().as_secs_f64();
    let x = &sim.state().x;
    let angles = sim.model().angles(x);
    let (mut sum, mut n) = (0.0, 0);
    // A crease's target is the rest angle it ended on (a sequence may refold it).
    let model = sim.model();
    for (i, (a, r)) in angles.iter().zip(model.rest_angles()).enumerate() {
        if model.is_crease(i) {
            let d = (a - r).abs().to_degrees();
            row.crease_max = row.crease_max.max(d);
            sum += d;
            n += 1;
        }
    }
    row.crease_mean = sum / n.max(1) as f64;
    let mut h = DefaultHasher::new();
    for p in x {
        for c in p.iter() {
            c.to_bits().hash(&mut h);
        }
    }
    row.checksum = h.finish();
    row
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    // A relative FILE is taken from the repository's root (cargo runs benches in the crate's
    // directory).
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(|f| std::path::Path::new(root).join(f))
        .unwrap_or_else(|| std::path::Path::new(root).join("bench/results/scenes.json"));
    let bending = args
        .iter()
        .position(|a| a == "--bending")
        .and_then(|i| args.get(i + 1).map(String::as_str));
    let names: Vec<&String> = args
        .iter()
        .enumerate()
        .filter(|(i, a)| {
            !a.starts_with("--")
                && (*i == 0 || (args[i - 1] != "--out" && args[i - 1] != "--bending"))
        })
        .map(|(_, a)| a)
        .collect();
    let mut files: Vec<_> = std::fs::read_dir(format!("{root}/assets"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| {
            names.is_empty()
                || names
                    .iter()
                    .any(|n| p.file_stem().is_some_and(|s| s == n.as_str()))
        })
        .collect();
    files.sort();
    println!(
        "{:<22} {:>5} {:>6} {:>7} {:>7} {:>8} {:>8} {:>7} {:>7} {:>7} {:>9}  checksum",
        "scene",
        "steps",
        "subst",
        "newt/st",
        "fact/st",
        "wall_s",
        "ms/step",
        "asm_s",
        "fact_s",
        "max°",
        "mean°"
    );
    let mut rows = Vec::new();
    for f in &files {
        let r = run(f, bending);
        println!(
            "{:<22} {:>5} {:>6} {:>7.2} {:>7.2} {:>8.3} {:>8.2} {:>7.3} {:>7.3} {:>7.3} {:>9.4}  {:016x}",
            r.name,
            r.steps,
            r.substeps,
            r.per_step(r.newton),
            r.per_step(r.factorizations),
            r.wall,
            1e3 * r.wall / r.steps.max(1) as f64,
            r.assembly,
            r.factor,
            r.crease_max,
            r.crease_mean,
            r.checksum
        );
        rows.push(r);
    }
    let json = format!(
        "{{\"bench\":\"scenes\",\"commit\":\"{}\",\"uncommitted\":[{}],\"cpu\":\"{}\",\"cores\":{},\"bending\":\"{}\",\"rows\":[{}]}}\n",
        machine::commit(),
        machine::uncommitted()
            .iter()
            .map(|f| format!("\"{f}\""))
            .collect::<Vec<_>>()
            .join(","),
        machine::cpu().replace('"', "'"),
        machine::cores(),
        bending.unwrap_or("as each script says"),
        rows.iter().map(Row::json).collect::<Vec<_>>().join(",")
    );
    if let Some(dir) = std::path::Path::new(&out).parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    std::fs::write(&out, json).unwrap();
    println!("wrote {}", out.display());
}
