//! Reference problems with known answers, shared by the CI accuracy test
//! (`tests/it/reference.rs`) and the speed-against-accuracy bench (`benches/speed_accuracy.rs`).
//!
//! Each problem runs at a [`Config`] (integrator, dt, mesh edge length, factorisation reuse)
//! and returns a [`Run`]: its errors against the reference, the work done (wall time, Newton
//! and CG iterations, factorisations, degrees of freedom, peak memory) and an [`Outcome`].
//!
//! - [`rollup`]: a strip bent by a prescribed end rotation φ; reaction moment and energy
//!   against `D_eff b φ / L` and `D_eff b φ² / (2L)`.
//! - [`cantilever`]: a clamped strip under self-weight or a tip load against the
//!   inextensible [`elastica`] with `EI = D·b`.
//! - [`crease`]: a single crease folded to a target angle: the equilibrium angle and the
//!   time to settle within 1°.
//! - [`swing`]: a pinned sheet swinging under gravity against runs at dt/16 and on a mesh
//!   refined twice.
//!
//! Stiffness used by the references: the plate's, `D = E t³/12(1 − ν²)` with the paper's own
//! constants (`EI = D·b` for the strips). [`FREE_STRIP_STIFFNESS`] is the Discrete Shells
//! hinge model's own limit for a narrow strip meshed with its rows along it (its effective
//! bending Poisson ratio is −1/3 on near-equilateral meshes; `tests/it/solver.rs` measures the
//! convergence and `docs/solver.md` derives it): the roll-up reports its errors against that
//! too, labelled `_vs_8_9d`.

pub mod cantilever;
pub mod crease;
pub mod elastica;
pub mod rollup;
pub mod swing;

use std::time::Instant;

use crate::{BendingModel, Integrator, ModelOptions, Pins, SolverParams, StepDiagnostics};
use fold_mesh::{Mesh, Resolution};

/// The hinge model's effective bending stiffness of a strip free to curve across its width,
/// meshed with its rows along it, as a fraction of the plate stiffness D: `1 − ν_b²` with
/// the hinge model's bending Poisson ratio `ν_b = −1/3` (not the paper's).
pub const FREE_STRIP_STIFFNESS: f64 = 8.0 / 9.0;

/// One point of the speed/accuracy matrix.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Config {
    /// The time integrator (quasi-static: dt is the load increment in pseudo-time).
    pub integrator: Integrator,
    /// The time step (s).
    pub dt: f64,
    /// The target mesh edge length (m).
    pub edge_length: f64,
    /// Reuse the numeric factorisation as a CG preconditioner
    /// ([`crate::linsolve::LinearOptions::reuse_factorization`]).
    pub reuse: bool,
    /// How the paper bends.
    pub bending: BendingModel,
}

impl Config {
    /// The model options of this configuration (the defaults with its bending model).
    pub fn model_options(&self) -> ModelOptions {
        ModelOptions {
            bending: self.bending,
            ..ModelOptions::default()
        }
    }

    /// The solver parameters of this configuration.
    pub fn params(&self) -> SolverParams {
        let mut p = SolverParams::new(self.integrator);
        p.linear.reuse_factorization = self.reuse;
        p
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It reached its answer.
    Stable,
    /// A step failed (NaN, Newton failure or energy blow-up at the smallest sub-step).
    Diverged(String),
    /// It stayed bounded but lost the motion (numerical damping) or did not reach the target
    /// within the problem's time.
    TooDamped,
    /// A static problem whose dynamic run was still moving when the time ran out.
    Unsettled,
}

impl Outcome {
    /// A short name: `stable`, `diverged`, `too-damped`, `unsettled`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Stable => "stable",
            Outcome::Diverged(_) => "diverged",
            Outcome::TooDamped => "too-damped",
            Outcome::Unsettled => "unsettled",
        }
    }
}

/// The result of one problem at one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The problem's name (`rollup`, `cantilever-weight-w5`, ...).
    pub problem: String,
    /// The configuration.
    pub config: Config,
    /// How it ended.
    pub outcome: Outcome,
    /// The headline error (relative, dimensionless): the largest of [`Run::errors`] that the
    /// problem names as its measure. `NaN` when it diverged.
    pub error: f64,
    /// Every error measured, by name (relative unless the name says otherwise).
    pub errors: Vec<(&'static str, f64)>,
    /// Wall time of the run, model building included (s).
    pub wall_seconds: f64,
    /// Steps taken.
    pub steps: usize,
    /// Newton iterations.
    pub newton: usize,
    /// CG iterations (factorisation reuse).
    pub cg: usize,
    /// Numeric factorisations.
    pub factorizations: usize,
    /// Rejected sub-steps.
    pub rejected: usize,
    /// Degrees of freedom (3 per free vertex).
    pub dofs: usize,
    /// Vertices of the mesh.
    pub vertices: usize,
    /// Peak resident memory of the process during the run (bytes): `VmHWM` from
    /// `/proc/self/status` after resetting it through `/proc/self/clear_refs`; `None` where
    /// that is not available. Process-wide, so it includes everything else resident.
    pub peak_rss: Option<u64>,
}

impl Run {
    /// The named error.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.errors.iter().find(|(n, _)| *n == name).map(|e| e.1)
    }
}

/// Accumulates step diagnostics and times a run.
pub(crate) struct Meter {
    start: Instant,
    pub steps: usize,
    pub newton: usize,
    pub cg: usize,
    pub factorizations: usize,
    pub rejected: usize,
}

impl Meter {
    pub fn start() -> Meter {
        reset_peak_rss();
        Meter {
            start: Instant::now(),
            steps: 0,
            newton: 0,
            cg: 0,
            factorizations: 0,
            rejected: 0,
        }
    }

    pub fn add(&mut self, d: &StepDiagnostics) {
        self.steps += 1;
        self.newton += d.newton_iterations;
        self.cg += d.cg_iterations;
        self.factorizations += d.factorizations;
        self.rejected += d.rejected;
    }

    /// Settles the loaded sheet (`integrate::settle`, counting its steps) and says how it
    /// ended: stable, unsettled within `max_time`, or diverged.
    #[allow(clippy::too_many_arguments)]
    pub fn settle(
        &mut self,
        params: &SolverParams,
        model: &mut crate::ShellModel,
        state: &mut crate::State,
        pins: &Pins,
        sched: &crate::Schedule,
        dt: f64,
        max_time: f64,
        ws: &mut crate::Workspace,
    ) -> Outcome {
        match crate::settle(
            params,
            model,
            state,
            pins,
            sched,
            dt,
            max_time,
            ws,
            |_, d| self.add(d),
        ) {
            Ok(r) if !r.settled => Outcome::Unsettled,
            Ok(_) => Outcome::Stable,
            Err(e) => Outcome::Diverged(e.to_string()),
        }
    }

    /// The run's record; the headline error is the largest of `headline` among `errors`.
    #[allow(clippy::too_many_arguments)]
    pub fn finish(
        self,
        problem: String,
        config: Config,
        outcome: Outcome,
        errors: Vec<(&'static str, f64)>,
        headline: &[&str],
        mesh: &Mesh,
        pins: &Pins,
    ) -> Run {
        let wall_seconds = self.start.elapsed().as_secs_f64();
        let error = if matches!(outcome, Outcome::Diverged(_)) {
            f64::NAN
        } else {
            errors
                .iter()
                .filter(|(n, _)| headline.contains(n))
                .map(|e| e.1)
                .fold(0.0, f64::max)
        };
        let n = mesh.n_vertices();
        Run {
            problem,
            config,
            outcome,
            error,
            errors,
            wall_seconds,
            steps: self.steps,
            newton: self.newton,
            cg: self.cg,
            factorizations: self.factorizations,
            rejected: self.rejected,
            dofs: 3 * (0..n).filter(|&v| !pins.is_pinned(v)).count(),
            vertices: n,
            peak_rss: peak_rss(),
        }
    }
}

/// Resets the process's peak-RSS counter (Linux: writing 5 to `/proc/self/clear_refs`).
fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident set (`VmHWM`) in bytes, where `/proc` has it.
pub fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// A `length × width` rectangle with near-equilateral triangles of edge `edge`.
pub(crate) fn rectangle(length: f64, width: f64, edge: f64) -> Mesh {
    Mesh::rectangle(length, width, Resolution::EdgeLength(edge)).expect("rectangle mesh")
}

/// A strip of free length `free` (rounded to whole rows) and width `width` (rounded to
/// whole edges) with `clamps` more rows for its clamps, meshed with its rows of
/// near-equilateral triangles across it: rows of height `a ≈ √3/2 · edge` along the strip,
/// so that every row boundary is a straight column of edges (a clamp's edge, the tip, and
/// every generator of a cylindrical bend). Returns the mesh (x along the strip from 0) and
/// `a`.
pub fn strip_rows_across(free: f64, width: f64, edge: f64, clamps: usize) -> (Mesh, f64) {
    let a = free / (free / (edge * 3f64.sqrt() / 2.0)).round().max(2.0);
    let ell = 2.0 * a / 3f64.sqrt();
    let b = whole_steps(width, ell);
    let m = rectangle(b, free + clamps as f64 * a, ell);
    // Turn it a quarter (x, y) → (y, b − x): a rotation, so faces stay counter-clockwise.
    let uv = m.uvs().iter().map(|p| [p[1], b - p[0]]).collect();
    let tris: Vec<[u32; 3]> = m
        .triangles()
        .iter()
        .map(|t| t.map(|v| v.idx() as u32))
        .collect();
    (Mesh::from_triangles(uv, &tris).expect("strip mesh"), a)
}

/// `len` rounded to a whole number (at least one) of `step`s: a strip's width in whole rows
/// or edges, so that [`Mesh::rectangle`] meshes it without squeezing its triangles (the hinge
/// energy depends on their shape; see [`rollup::Rows`]).
pub(crate) fn whole_steps(len: f64, step: f64) -> f64 {
    (len / step).round().max(1.0) * step
}

/// Pins every vertex whose rest (u, v) satisfies `f`, at its rest position in the plane.
pub(crate) fn pin_where(mesh: &Mesh, f: impl Fn([f64; 2]) -> bool) -> Pins {
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() {
        let p = mesh.uv(v);
        if f(p) {
            pins.pin(v.idx(), crate::Vec3::new(p[0], p[1], 0.0));
        }
    }
    pins
}

/// Relative error `|a − b| / |b|`.
pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
