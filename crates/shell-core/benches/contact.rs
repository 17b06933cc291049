//! Cost of paper–paper contact: the broad phase alone on folded sheets of about 1k, 10k and
//! 100k faces, and a valley fold in half with contact off and on (its early frames, where no
//! pair is active yet, and the whole fold).
//!
//! `cargo bench -p shell-core --bench contact` prints a table and writes
//! `bench/results/contact.json` (commit, the tracked files with uncommitted changes, CPU,
//! cores and the numbers).
//!
//! 1. Broad phase. A kami sheet of 0.2 × 0.1 m is folded flat in half about u = 0.1: a vertex
//!    at u > 0.1 goes to x = 0.2 − u at height z = 1.25 t (t the thickness), the others stay
//!    at z = 0. This is the shape of the end of a fold in half without a crease's rounding:
//!    two flat layers 0.1 × 0.1 m lying on each other with their mid-surfaces 1.25 t apart,
//!    inside the barrier's reach (t + ĝ = 1.5 t with the default ĝ = t/2), so every vertex of
//!    one layer has live pairs in the other, as at the end of a fold pressed flat. The faces
//!    straddling u = 0.1 become thin slivers joining the layers (the fold's bend); they are
//!    few (one column of the mesh) and change nothing of the cost's growth. Only one sheet
//!    and `Mesh::rectangle` are needed, and the rest positions (the flat sheet) are the ones
//!    the contact set filters neighbours with. Each query is the static motion x → x. Timed,
//!    median of several repetitions:
//!    - `BroadPhase::candidates` with a fresh broad phase (trees built), every box overlap
//!      kept (`keep` always true): the tree phase alone;
//!    - the same with its trees refitted (the queries of the Newton iterations of a step);
//!    - `ContactSet::update` after `rebuild_trees` (a step's first query: the trees built,
//!      the pairs filtered by the additive-CCD bound and by the flat sheet's distances);
//!    - `ContactSet::update` refitted.
//!
//!    `O(n log n)` shows as seconds per face growing by a constant step per decade of faces,
//!    and as log–log slopes between sizes a little above 1. The same four queries are timed
//!    on the fold's sheet of 2. while still flat: its early frames' broad phase, where every
//!    box overlap is a same-layer neighbour that the filters reject.
//! 2. Valley fold in half, early frames: a 0.1 × 0.05 m kami sheet, near-equilateral
//!    triangles of 2.5 mm edges, a crease across u = 0.05 ramped to 180° over 1 s, backward
//!    Euler at dt = 1/30 s; the first 0.5 s (15 steps), when the layers are still far apart,
//!    with contact off and on, alternated over five rounds in this process (median per
//!    setting, and the fastest round of each: the least disturbed by other work on a shared
//!    machine), and what the extra time per step goes to (broad phase, barrier, CCD from the
//!    step diagnostics, and the rest). The ratio on/off is the price of contact while it does
//!    nothing (goal ≤ 1.3).
//! 3. The same fold to its end, 1.5 s (the fold's 1 s and 0.5 s of settling, 45 steps), with
//!    and without contact, alternated over three rounds (median and fastest): wall time,
//!    Newton iterations per step, contact pairs at the end and the largest crease angle at
//!    the end (180° folds through; contact stops the crease short, where the vertices next
//!    to it meet the other layer).

#[path = "../../../bench/machine.rs"]
mod machine;

use std::collections::BTreeSet;
use std::time::Instant;

use fold_mesh::{Mesh, Resolution};
use serde_json::{json, Value};
use shell_core::contact::broad::BroadPhase;
use shell_core::contact::{ContactParams, ContactSet};
use shell_core::energy::AngleParam;
use shell_core::{
    CreaseLine, Integrator, Material, ModelOptions, Ramp, ShellModel, Simulation, SolverParams,
    Vec3,
};

/// The broad phase's sheet before folding (m).
const BROAD_SHEET: (f64, f64) = (0.2, 0.1);
/// Height of the upper layer over the lower one, in thicknesses.
const BROAD_GAP: f64 = 1.25;
/// The fold: sheet (m), edge length (m), crease position (m), time step (s), fold duration
/// and settling (s).
const FOLD_SHEET: (f64, f64) = (0.1, 0.05);
const FOLD_EDGE: f64 = 0.0025;
const FOLD_DT: f64 = 1.0 / 30.0;
const FOLD_DURATION: f64 = 1.0;
const FOLD_SETTLE: f64 = 0.5;
/// The early frames (s) and how many alternating rounds of them.
const EARLY: f64 = 0.5;
const EARLY_ROUNDS: usize = 5;
/// Alternating rounds of the whole fold.
const FULL_ROUNDS: usize = 3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median seconds of `reps` calls of `f` after one warm-up call.
fn median_s(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    median(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

// ---------------------------------------------------------------------------------------
// 1. Broad phase
// ---------------------------------------------------------------------------------------

struct BroadRow {
    faces: usize,
    vertices: usize,
    edges: usize,
    reps: usize,
    /// `BroadPhase::candidates`, fresh trees / refitted (s).
    tree_build: f64,
    tree_refit: f64,
    /// Box-overlap pairs (point–triangle, edge–edge) of the tree phase.
    tree_pairs: (usize, usize),
    /// `ContactSet::update`, trees rebuilt / refitted (s).
    update_rebuild: f64,
    update_refit: f64,
    /// Candidates of `ContactSet::update` (point–triangle, edge–edge).
    candidates: (usize, usize),
}

impl BroadRow {
    fn json(&self) -> Value {
        let per = |s: f64| s / self.faces as f64;
        json!({
            "faces": self.faces,
            "vertices": self.vertices,
            "edges": self.edges,
            "reps": self.reps,
            "broad_build_s": self.tree_build,
            "broad_refit_s": self.tree_refit,
            "broad_pairs_point_triangle": self.tree_pairs.0,
            "broad_pairs_edge_edge": self.tree_pairs.1,
            "update_rebuild_s": self.update_rebuild,
            "update_refit_s": self.update_refit,
            "candidates_point_triangle": self.candidates.0,
            "candidates_edge_edge": self.candidates.1,
            "broad_build_s_per_face": per(self.tree_build),
            "broad_refit_s_per_face": per(self.tree_refit),
            "update_rebuild_s_per_face": per(self.update_rebuild),
            "update_refit_s_per_face": per(self.update_refit),
        })
    }
}

/// The folded sheet of about `target` faces, timed.
fn broad_row(target: usize, reps: usize) -> BroadRow {
    let (w, h) = BROAD_SHEET;
    // A near-equilateral triangle of edge e has area √3/4 e².
    let e = (4.0 * w * h / (3f64.sqrt() * target as f64)).sqrt();
    let mesh = Mesh::rectangle(w, h, Resolution::EdgeLength(e)).expect("sheet");
    let mat = Material::preset("kami").expect("preset");
    let model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).expect("model");
    let z = BROAD_GAP * mat.thickness();
    let x: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| {
            if p[0] > 0.5 * w {
                Vec3::new(w - p[0], p[1], z)
            } else {
                Vec3::new(p[0], p[1], 0.0)
            }
        })
        .collect();
    queries(&model, &x, reps)
}

/// The four queries timed on `model` at `x` (median of `reps`).
fn queries(model: &ShellModel, x: &[Vec3], reps: usize) -> BroadRow {
    let params = ContactParams::default();
    let reach = params.barrier(model.material()).expect("barrier").reach();
    let faces = model.faces().to_vec();
    let edges: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| (0..3).map(move |i| [f[i].min(f[(i + 1) % 3]), f[i].max(f[(i + 1) % 3])]))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();

    let mut pairs = (0, 0);
    let tree_build = median_s(reps, || {
        let mut bp = BroadPhase::new();
        let c = bp.candidates(&faces, &edges, x, x, reach, |_| true);
        pairs = (c.point_triangle.len(), c.edge_edge.len());
    });
    let mut bp = BroadPhase::new();
    let tree_refit = median_s(reps, || {
        std::hint::black_box(bp.candidates(&faces, &edges, x, x, reach, |_| true));
    });

    let mut set = ContactSet::new(model, &params).expect("contact set");
    let update_rebuild = median_s(reps, || {
        set.rebuild_trees();
        set.update(x, x);
    });
    let update_refit = median_s(reps, || set.update(x, x));
    let c = set.candidates();
    BroadRow {
        faces: faces.len(),
        vertices: model.n_vertices(),
        edges: edges.len(),
        reps,
        tree_build,
        tree_refit,
        tree_pairs: pairs,
        update_rebuild,
        update_refit,
        candidates: (c.point_triangle.len(), c.edge_edge.len()),
    }
}

// ---------------------------------------------------------------------------------------
// 2., 3. The fold in half
// ---------------------------------------------------------------------------------------

#[derive(Default)]
struct FoldRun {
    contact: bool,
    sim_seconds: f64,
    steps: usize,
    wall: f64,
    newton: usize,
    rejected: usize,
    caps: usize,
    max_pairs: usize,
    final_pairs: usize,
    final_min_gap: f64,
    broad: f64,
    barrier: f64,
    ccd: f64,
    max_crease_deg: f64,
    error: Option<String>,
}

impl FoldRun {
    fn per_step(&self, v: f64) -> f64 {
        v / self.steps.max(1) as f64
    }

    fn json(&self) -> Value {
        json!({
            "contact": self.contact,
            "sim_s": self.sim_seconds,
            "steps": self.steps,
            "wall_s": self.wall,
            "wall_s_per_step": self.per_step(self.wall),
            "newton": self.newton,
            "newton_per_step": self.per_step(self.newton as f64),
            "rejected": self.rejected,
            "contact_caps": self.caps,
            "contact_pairs_max": self.max_pairs,
            "contact_pairs_final": self.final_pairs,
            "contact_min_gap_final_m": if self.final_min_gap.is_finite() {
                json!(self.final_min_gap)
            } else {
                Value::Null
            },
            "broad_s": self.broad,
            "barrier_s": self.barrier,
            "ccd_s": self.ccd,
            "max_crease_deg": self.max_crease_deg,
            "error": self.error,
        })
    }
}

/// The fold's sheet with its crease cut and ramped, contact on or off.
fn fold_sim(contact: bool) -> Simulation {
    let (w, h) = FOLD_SHEET;
    let mesh = Mesh::rectangle(w, h, Resolution::EdgeLength(FOLD_EDGE)).expect("sheet");
    let mut params = SolverParams::new(Integrator::BackwardEuler);
    params.contact = contact.then(ContactParams::default);
    let mat = Material::preset("kami").expect("preset");
    let mut sim = Simulation::new(mesh, mat, ModelOptions::default(), params).expect("sim");
    sim.fold(
        &[CreaseLine {
            from: [0.5 * w, 0.0],
            to: [0.5 * w, h],
            angle_deg: 180.0,
        }],
        FOLD_DURATION,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .expect("fold");
    sim
}

/// The valley fold in half, stepped for `seconds` of simulated time.
fn fold(contact: bool, seconds: f64) -> FoldRun {
    let mut sim = fold_sim(contact);
    let steps = (seconds / FOLD_DT).round() as usize;
    let mut r = FoldRun {
        contact,
        sim_seconds: seconds,
        final_min_gap: f64::INFINITY,
        ..FoldRun::default()
    };
    let t0 = Instant::now();
    for _ in 0..steps {
        match sim.step(FOLD_DT) {
            Ok(d) => {
                r.steps += 1;
                r.newton += d.newton_iterations;
                r.rejected += d.rejected;
                r.caps += d.contact_caps;
                r.max_pairs = r.max_pairs.max(d.contact_pairs);
                r.final_pairs = d.contact_pairs;
                r.final_min_gap = d.contact_min_gap;
                r.broad += d.broad_seconds;
                r.barrier += d.barrier_seconds;
                r.ccd += d.ccd_seconds;
            }
            Err(e) => {
                r.error = Some(e.to_string());
                break;
            }
        }
    }
    r.wall = t0.elapsed().as_secs_f64();
    let model = sim.model();
    r.max_crease_deg = model
        .angles(&sim.state().x)
        .iter()
        .enumerate()
        .filter(|&(i, _)| model.is_crease(i))
        .map(|(_, a)| a.to_degrees())
        .fold(f64::NEG_INFINITY, f64::max);
    r
}

fn on_off(on: bool) -> &'static str {
    if on {
        "on"
    } else {
        "off"
    }
}

fn print_fold(label: &str, r: &FoldRun) {
    println!(
        "{:>6} {:>7} {:>5} {:>5} {:>8.2} {:>9.1} {:>7.2} {:>5} {:>5} {:>5} {:>8.1} {:>8.1} {:>8.1} {:>8.2}{}",
        label,
        on_off(r.contact),
        r.sim_seconds,
        r.steps,
        r.wall,
        1e3 * r.per_step(r.wall),
        r.per_step(r.newton as f64),
        r.rejected,
        r.caps,
        r.final_pairs,
        1e3 * r.broad,
        1e3 * r.barrier,
        1e3 * r.ccd,
        r.max_crease_deg,
        r.error.as_ref().map_or(String::new(), |e| format!("  error: {e}"))
    );
}

fn print_broad(r: &BroadRow, note: &str) {
    println!(
        "{:>7} {:>7} {:>4} {:>8.2} {:>8.2} {:>8} {:>9.2} {:>9.2} {:>7} {:>7} {:>9.3} {:>9}",
        r.faces,
        r.vertices,
        r.reps,
        1e3 * r.tree_build,
        1e3 * r.tree_refit,
        r.tree_pairs.0 + r.tree_pairs.1,
        1e3 * r.update_rebuild,
        1e3 * r.update_refit,
        r.candidates.0,
        r.candidates.1,
        1e6 * r.update_refit / r.faces as f64,
        note
    );
}

fn main() {
    let t_all = Instant::now();
    let mat = Material::preset("kami").expect("preset");

    // 1. Broad phase.
    println!("broad phase, folded flat in half (layers {BROAD_GAP} t apart), median of reps, ms");
    println!(
        "{:>7} {:>7} {:>4} {:>8} {:>8} {:>8} {:>9} {:>9} {:>7} {:>7} {:>9} {:>9}",
        "faces",
        "verts",
        "reps",
        "bp_build",
        "bp_refit",
        "bp_pairs",
        "upd_rebld",
        "upd_refit",
        "cand_pt",
        "cand_ee",
        "us/face",
        "slope"
    );
    let mut broad = Vec::new();
    for (target, reps) in [(1_000usize, 31usize), (10_000, 11), (100_000, 7)] {
        let r = broad_row(target, reps);
        let slope = broad.last().map_or(String::from("-"), |p: &BroadRow| {
            format!(
                "{:.2}",
                (r.update_refit / p.update_refit).ln() / (r.faces as f64 / p.faces as f64).ln()
            )
        });
        print_broad(&r, &slope);
        broad.push(r);
    }
    // The fold's own sheet, flat (its shape at the start of the early frames): no pair can
    // be live, so every box overlap is a same-layer neighbour the filters throw away.
    let flat = {
        let sim = fold_sim(false);
        queries(sim.model(), &sim.state().x, 31)
    };
    print_broad(&flat, "flat");
    println!(
        "(ms per query; us/face and slope: ContactSet::update refitted, slope = log-log between sizes; flat: the fold's sheet before folding)"
    );

    // 2. Early frames, alternating off and on.
    println!();
    println!(
        "{:>6} {:>7} {:>5} {:>5} {:>8} {:>9} {:>7} {:>5} {:>5} {:>5} {:>8} {:>8} {:>8} {:>8}",
        "run",
        "contact",
        "sim_s",
        "steps",
        "wall_s",
        "ms/step",
        "newt",
        "rej",
        "caps",
        "pairs",
        "broad_ms",
        "bar_ms",
        "ccd_ms",
        "crease°"
    );
    let mut early: Vec<FoldRun> = Vec::new();
    for round in 0..EARLY_ROUNDS {
        for on in [false, true] {
            let r = fold(on, EARLY);
            print_fold(&format!("early{}", round + 1), &r);
            early.push(r);
        }
    }
    let med = |on: bool, f: &dyn Fn(&FoldRun) -> f64| {
        median(early.iter().filter(|r| r.contact == on).map(f).collect())
    };
    let wall = |r: &FoldRun| r.per_step(r.wall);
    let newton = |r: &FoldRun| r.per_step(r.newton as f64);
    let (off_ms, on_ms) = (med(false, &wall), med(true, &wall));
    // The fastest round of each: the least disturbed by other work on a shared machine.
    let best = |runs: &[FoldRun], on: bool, f: &dyn Fn(&FoldRun) -> f64| {
        runs.iter()
            .filter(|r| r.contact == on)
            .map(f)
            .fold(f64::INFINITY, f64::min)
    };
    let (off_best, on_best) = (best(&early, false, &wall), best(&early, true, &wall));
    let (off_newton, on_newton) = (med(false, &newton), med(true, &newton));
    let early_pairs = early.iter().map(|r| r.max_pairs).max().unwrap_or(0);

    // 3. The whole fold, alternating off and on.
    let mut full: Vec<FoldRun> = Vec::new();
    for _ in 0..FULL_ROUNDS {
        for on in [false, true] {
            let r = fold(on, FOLD_DURATION + FOLD_SETTLE);
            print_fold("full", &r);
            full.push(r);
        }
    }
    let med_full = |on: bool, f: &dyn Fn(&FoldRun) -> f64| {
        median(full.iter().filter(|r| r.contact == on).map(f).collect())
    };
    let (full_off, full_on) = (med_full(false, &|r| r.wall), med_full(true, &|r| r.wall));
    let (full_off_best, full_on_best) = (
        best(&full, false, &|r| r.wall),
        best(&full, true, &|r| r.wall),
    );
    let (full_off_newton, full_on_newton) = (med_full(false, &newton), med_full(true, &newton));
    let (crease_off, crease_on) = (
        med_full(false, &|r| r.max_crease_deg),
        med_full(true, &|r| r.max_crease_deg),
    );
    // What the early frames' extra time per step is spent on (median over the rounds).
    let early_parts = [
        med(true, &|r| r.per_step(r.broad)),
        med(true, &|r| r.per_step(r.barrier)),
        med(true, &|r| r.per_step(r.ccd)),
    ];
    let extra = on_ms - off_ms;
    println!();
    println!(
        "early {EARLY} s, median of {EARLY_ROUNDS}: {:.1} ms/step off, {:.1} ms/step on, ratio on/off {:.3} (goal <= 1.3); Newton/step {:.2} off, {:.2} on; most pairs active {}",
        1e3 * off_ms,
        1e3 * on_ms,
        on_ms / off_ms,
        off_newton,
        on_newton,
        early_pairs
    );
    println!(
        "  fastest rounds: {:.1} ms/step off, {:.1} on, ratio {:.3}",
        1e3 * off_best,
        1e3 * on_best,
        on_best / off_best
    );
    println!(
        "  extra {:.1} ms/step: broad phase {:.1}, barrier {:.2}, CCD {:.2}, the rest {:.1}",
        1e3 * extra,
        1e3 * early_parts[0],
        1e3 * early_parts[1],
        1e3 * early_parts[2],
        1e3 * (extra - early_parts.iter().sum::<f64>())
    );
    println!(
        "full {} s, median of {FULL_ROUNDS}: {:.2} s off, {:.2} s on, ratio on/off {:.3}; Newton/step {:.2} off, {:.2} on; largest crease {:.2}° off, {:.2}° on",
        FOLD_DURATION + FOLD_SETTLE,
        full_off,
        full_on,
        full_on / full_off,
        full_off_newton,
        full_on_newton,
        crease_off,
        crease_on
    );
    println!(
        "  fastest rounds: {:.2} s off, {:.2} s on, ratio {:.3}",
        full_off_best,
        full_on_best,
        full_on_best / full_off_best
    );
    let total = t_all.elapsed().as_secs_f64();
    println!("bench total {total:.1} s");

    let barrier = ContactParams::default().barrier(&mat).expect("barrier");
    let doc = json!({
        "bench": "contact",
        "commit": machine::commit(),
        "uncommitted": machine::uncommitted(),
        "cpu": machine::cpu(),
        "cores": machine::cores(),
        "material": "kami",
        "thickness_m": mat.thickness(),
        "barrier_range_m": barrier.range,
        "barrier_reach_m": barrier.reach(),
        "broad_phase": {
            "sheet": "kami 0.2 x 0.1 m folded flat about u = 0.1: two 0.1 x 0.1 m layers 1.25 t apart, static query x -> x",
            "gap_thicknesses": BROAD_GAP,
            "rows": broad.iter().map(BroadRow::json).collect::<Vec<_>>(),
            "fold_sheet_flat": flat.json(),
        },
        "fold": {
            "sheet": "kami 0.1 x 0.05 m, edge 2.5 mm, valley crease at u = 0.05 to 180 deg over 1 s, linear ramp, backward Euler",
            "dt": FOLD_DT,
            "vertices": fold_sim(false).model().n_vertices(),
            "early": {
                "sim_s": EARLY,
                "rounds": EARLY_ROUNDS,
                "wall_s_per_step_off": off_ms,
                "wall_s_per_step_on": on_ms,
                "best_wall_s_per_step_off": off_best,
                "best_wall_s_per_step_on": on_best,
                "best_ratio_on_off": on_best / off_best,
                "ratio_on_off": on_ms / off_ms,
                "goal_ratio": 1.3,
                "newton_per_step_off": off_newton,
                "newton_per_step_on": on_newton,
                "contact_pairs_max": early_pairs,
                "extra_s_per_step": extra,
                "broad_s_per_step_on": early_parts[0],
                "barrier_s_per_step_on": early_parts[1],
                "ccd_s_per_step_on": early_parts[2],
                "runs": early.iter().map(FoldRun::json).collect::<Vec<_>>(),
            },
            "full": {
                "sim_s": FOLD_DURATION + FOLD_SETTLE,
                "rounds": FULL_ROUNDS,
                "wall_s_off": full_off,
                "wall_s_on": full_on,
                "best_wall_s_off": full_off_best,
                "best_wall_s_on": full_on_best,
                "best_ratio_on_off": full_on_best / full_off_best,
                "ratio_on_off": full_on / full_off,
                "newton_per_step_off": full_off_newton,
                "newton_per_step_on": full_on_newton,
                "max_crease_deg_off": crease_off,
                "max_crease_deg_on": crease_on,
                "runs": full.iter().map(FoldRun::json).collect::<Vec<_>>(),
            },
        },
        "total_s": total,
    });
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    if std::fs::create_dir_all(dir).is_ok() {
        if let Err(e) = std::fs::write(format!("{dir}/contact.json"), format!("{doc}\n")) {
            eprintln!("contact bench: writing {dir}/contact.json: {e}");
        }
    }
}
