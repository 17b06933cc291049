//! `shellfold.Sheet`: one [`Simulation`] driven from Python.
//!
//! Time-consuming calls (`fold`, `fold_many`, `pin`, `unpin`, `step`, `run`, `settle`) release
//! the GIL; a sheet is used by one thread at a time (a second thread calling into the same
//! sheet meanwhile gets pyo3's "already borrowed" `RuntimeError`). Stepping loops poll for
//! Ctrl-C every 100 ms and raise `KeyboardInterrupt` with the state of the last whole step.

use std::time::{Duration, Instant};

use fold_mesh::{Assignment, EdgeKind, Mesh, Resolution};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use shell_core::script::{
    pattern_document, pattern_sheet, pin_points, pin_region, pin_segment, resolve, run_for,
    ContactSpec, Point,
};
use shell_core::{
    AngleParam, CreaseAngles, CreaseLine, Integrator, ModelOptions, Ramp, SimError, Simulation,
    SolverParams, StepDiagnostics, Vec3,
};

use crate::arrays::{float_rows, index_rows, rows_to_array};
use crate::errors::{no_panic, sim_error, value_error};
use crate::material::Material;

/// How often long loops look for Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(100);

/// The longest a `settle()` without a duration runs beyond the end of the running folds (s):
/// a script's default settle duration.
const SETTLE_MARGIN: f64 = 5.0;

/// A sheet of paper being folded: its mesh, state, pins and running folds, and the solver
/// and time step that advance it.
#[pyclass(module = "shellfold._shellfold")]
pub struct Sheet {
    sim: Simulation,
    dt: f64,
    /// Material-space bounding box of the flat sheet (named points refer to it).
    lo: [f64; 2],
    hi: [f64; 2],
    tally: Tally,
}

/// The time steps a sheet has taken: the last one's diagnostics and running totals.
#[derive(Default)]
pub(crate) struct Tally {
    last: Option<StepDiagnostics>,
    steps: usize,
    newton_iterations: usize,
}

impl Tally {
    /// Counts one time step.
    pub(crate) fn record(&mut self, d: &StepDiagnostics) {
        self.steps += 1;
        self.newton_iterations += d.newton_iterations;
        self.last = Some(d.clone());
    }
}

/// A failure inside a loop run without the GIL: the engine's, or Ctrl-C's `KeyboardInterrupt`.
enum LoopError {
    Sim(SimError),
    Py(PyErr),
}

impl From<SimError> for LoopError {
    fn from(e: SimError) -> Self {
        LoopError::Sim(e)
    }
}

impl From<LoopError> for PyErr {
    fn from(e: LoopError) -> Self {
        match e {
            LoopError::Sim(e) => sim_error(&e),
            LoopError::Py(e) => e,
        }
    }
}

/// Polls for signals (Ctrl-C), and optionally a Python callback, from a loop that runs
/// without the GIL, every [`SIGNAL_POLL`].
pub(crate) struct SignalPoll {
    last: Instant,
    /// The exception a signal handler or the callback raised.
    pub(crate) err: Option<PyErr>,
    callback: Option<Py<PyAny>>,
}

impl SignalPoll {
    fn new() -> SignalPoll {
        SignalPoll::with_callback(None)
    }

    /// A poll that also calls `callback` (with the GIL); an exception it raises stops the
    /// loop like a signal.
    pub(crate) fn with_callback(callback: Option<Py<PyAny>>) -> SignalPoll {
        SignalPoll {
            last: Instant::now(),
            err: None,
            callback,
        }
    }

    /// `Err(Interrupted)` once a signal handler or the callback raised (the exception is
    /// kept in `err`).
    pub(crate) fn poll(&mut self) -> Result<(), SimError> {
        if self.last.elapsed() >= SIGNAL_POLL {
            self.last = Instant::now();
            let callback = &self.callback;
            let checked = Python::attach(|py| {
                py.check_signals()?;
                match callback {
                    Some(f) => f.call0(py).map(drop),
                    None => Ok(()),
                }
            });
            if let Err(e) = checked {
                self.err = Some(e);
                return Err(SimError::Interrupted);
            }
        }
        Ok(())
    }

    /// The loop's result with an interruption replaced by the signal handler's exception.
    fn finish<T>(self, r: Result<T, SimError>) -> Result<T, LoopError> {
        match (r, self.err) {
            (Err(SimError::Interrupted), Some(e)) => Err(LoopError::Py(e)),
            (r, _) => r.map_err(LoopError::Sim),
        }
    }
}

/// A point argument: coordinates or a name.
enum PointArg {
    At([f64; 2]),
    Named(String),
}

fn extract_point(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<PointArg> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(PointArg::Named(s.to_cow()?.into_owned()));
    }
    obj.extract::<[f64; 2]>().map(PointArg::At).map_err(|_| {
        PyTypeError::new_err(format!(
            "{what} must be a point (x, y) in metres or a point name such as \"left-mid\", got {}",
            type_name(obj)
        ))
    })
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

/// A single point, or a sequence of points.
fn extract_points(obj: &Bound<'_, PyAny>) -> PyResult<Vec<PointArg>> {
    if obj.is_instance_of::<PyString>() {
        return Ok(vec![extract_point(obj, "point")?]);
    }
    if let Ok(p) = obj.extract::<[f64; 2]>() {
        return Ok(vec![PointArg::At(p)]);
    }
    let items = obj.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "points must be a point (x, y), a point name, or a sequence of them, got {}",
            type_name(obj)
        ))
    })?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        out.push(extract_point(&item?, &format!("points[{i}]"))?);
    }
    Ok(out)
}

fn ramp_of(name: &str) -> PyResult<Ramp> {
    name.parse().map_err(value_error)
}

fn param_of(tan: bool) -> AngleParam {
    if tan {
        AngleParam::Tan
    } else {
        AngleParam::Theta
    }
}

fn check_dt(dt: f64) -> PyResult<f64> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(value_error(format!(
            "dt = {dt} s must be positive and finite"
        )))
    }
}

fn check_duration(what: &str, d: f64) -> PyResult<f64> {
    if d.is_finite() && d >= 0.0 {
        Ok(d)
    } else {
        Err(value_error(format!(
            "{what} = {d} s must be finite and ≥ 0"
        )))
    }
}

fn material_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<shell_core::Material> {
    let Some(obj) = obj else {
        return shell_core::Material::preset("kami").map_err(|e| value_error(e.to_string()));
    };
    if let Ok(m) = obj.cast::<Material>() {
        return Ok(m.get().inner);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return shell_core::Material::preset(&s.to_cow()?).map_err(|e| value_error(e.to_string()));
    }
    Err(PyTypeError::new_err(format!(
        "material must be a shellfold.Material or a preset name, got {}",
        type_name(obj)
    )))
}

/// Solver settings shared by the constructors.
struct SolverArgs<'a> {
    integrator: &'a str,
    dt: f64,
    gravity: bool,
    mass_damping: f64,
    stiffness_damping: f64,
    /// Path following: the largest rest-angle change per sub-step (degrees).
    max_angle_step: Option<f64>,
    /// Paper–paper contact, as a script's `[contact]`.
    contact: ContactSpec,
    /// The bending model's name ("hinge", "midedge"; `None`: hinge).
    bending: Option<&'a str>,
}

/// A fold's creases from `(from, to, angle)` triples.
/// A crease cut by a fold through layers: its ends on the flat sheet and its angle.
type CutCrease = ((f64, f64), (f64, f64), f64);

type CreaseArgs = Vec<(PointArg, PointArg, f64)>;

impl Sheet {
    /// A simulation of `mesh` set up as a script's `build` sets up its sheet (material,
    /// gravity along −z, integrator, Rayleigh damping).
    fn build(mesh: Mesh, material: shell_core::Material, s: &SolverArgs<'_>) -> PyResult<Sheet> {
        let dt = check_dt(s.dt)?;
        let bending = s
            .bending
            .map_or(
                Ok(shell_core::BendingModel::Hinge),
                shell_core::BendingModel::from_name,
            )
            .map_err(value_error)?;
        let opts = ModelOptions {
            gravity: s.gravity.then(|| Vec3::new(0.0, 0.0, -9.81)),
            bending,
            ..ModelOptions::default()
        };
        let integrator = Integrator::from_name(s.integrator).map_err(value_error)?;
        let mut params = SolverParams::new(integrator);
        params.contact = s
            .contact
            .params(&integrator)
            .map_err(|m| value_error(format!("contact: {m}")))?;
        params.damping.mass = s.mass_damping;
        params.damping.stiffness = s.stiffness_damping;
        params.max_angle_step = s.max_angle_step.map(f64::to_radians);
        let sim = Simulation::new(mesh, material, opts, params).map_err(|e| sim_error(&e))?;
        Ok(Sheet::of_simulation(sim, dt, Tally::default()))
    }

    /// A sheet driving `sim` at time step `dt` (checked by the caller), having taken the
    /// steps in `tally`.
    pub(crate) fn of_simulation(sim: Simulation, dt: f64, tally: Tally) -> Sheet {
        let (lo, hi) = sim.mesh().uv_bounds();
        Sheet {
            sim,
            dt,
            lo,
            hi,
            tally,
        }
    }

    /// The larger side of the flat sheet's bounding box (scripts' tolerance scale).
    fn scale(&self) -> f64 {
        (self.hi[0] - self.lo[0]).max(self.hi[1] - self.lo[1])
    }

    /// A point in material coordinates. Names refer to the flat sheet's bounding box; on a
    /// sheet whose box starts at the origin (every rectangle) coordinates are checked and
    /// clamped exactly as scripts do, elsewhere the mesh checks them.
    fn resolve(&self, p: &PointArg) -> PyResult<[f64; 2]> {
        let (w, h) = (self.hi[0] - self.lo[0], self.hi[1] - self.lo[1]);
        match p {
            PointArg::Named(n) => {
                let q = resolve(&Point::Named(n.clone()), w, h).map_err(value_error)?;
                Ok([q[0] + self.lo[0], q[1] + self.lo[1]])
            }
            PointArg::At(xy) if self.lo == [0.0, 0.0] => {
                resolve(&Point::At(*xy), w, h).map_err(value_error)
            }
            PointArg::At(xy) => Ok(*xy),
        }
    }

    fn fold_impl(
        &mut self,
        py: Python<'_>,
        creases: CreaseArgs,
        duration: f64,
        ramp: &str,
        tan: bool,
    ) -> PyResult<()> {
        let ramp = ramp_of(ramp)?;
        let lines = creases
            .iter()
            .map(|(a, b, angle)| {
                Ok(CreaseLine {
                    from: self.resolve(a)?,
                    to: self.resolve(b)?,
                    angle_deg: *angle,
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let sim = &mut self.sim;
        py.detach(|| no_panic(|| sim.fold(&lines, duration, ramp, param_of(tan))))?
            .map_err(|e| sim_error(&e))?;
        Ok(())
    }

    fn pin_impl(
        &mut self,
        py: Python<'_>,
        points: Option<&Bound<'_, PyAny>>,
        segment: Option<&Bound<'_, PyAny>>,
        region: Option<&Bound<'_, PyAny>>,
        on: bool,
    ) -> PyResult<usize> {
        let pts = match points {
            Some(p) => extract_points(p)?
                .iter()
                .map(|q| self.resolve(q))
                .collect::<PyResult<Vec<_>>>()?,
            None => Vec::new(),
        };
        let two = |obj: &Bound<'_, PyAny>, what: &str| -> PyResult<[[f64; 2]; 2]> {
            let (a, b): (Bound<'_, PyAny>, Bound<'_, PyAny>) = obj.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{what} must be a pair of points, got {}",
                    type_name(obj)
                ))
            })?;
            Ok([
                self.resolve(&extract_point(&a, what)?)?,
                self.resolve(&extract_point(&b, what)?)?,
            ])
        };
        let seg = segment.map(|s| two(s, "segment")).transpose()?;
        let reg = region.map(|r| two(r, "region")).transpose()?;
        if points.is_none() && segment.is_none() && region.is_none() {
            return Err(value_error("pin/unpin needs points, segment= or region="));
        }
        let scale = self.scale();
        let sim = &mut self.sim;
        let (n, failed) = py.detach(|| {
            no_panic(|| {
                let mut n = 0;
                for (i, p) in pts.iter().enumerate() {
                    match pin_points(sim, std::slice::from_ref(p), scale, on) {
                        Ok(k) => n += k,
                        Err(SimError::Vertex { source, .. }) => {
                            return (n, Some(format!("points[{i}]: {source}")));
                        }
                        Err(e) => return (n, Some(format!("points[{i}]: {e}"))),
                    }
                }
                if let Some([a, b]) = seg {
                    n += pin_segment(sim, a, b, scale, on);
                }
                if let Some([lo, hi]) = reg {
                    n += pin_region(sim, lo, hi, scale, on);
                }
                (n, None)
            })
        })?;
        match failed {
            Some(msg) => Err(PyValueError::new_err(msg)),
            None => Ok(n),
        }
    }

    /// Per-edge values from per-hinge ones (NaN on boundary edges), in degrees.
    fn per_edge_degrees<'py>(
        &self,
        py: Python<'py>,
        per_hinge: &[f64],
    ) -> Bound<'py, PyArray1<f64>> {
        let mut out = vec![f64::NAN; self.sim.mesh().n_edges()];
        for (h, a) in self.sim.model().hinges().iter().zip(per_hinge) {
            out[h.edge.idx()] = a.to_degrees();
        }
        PyArray1::from_vec(py, out)
    }

    fn state_rows(x: &[Vec3]) -> impl ExactSizeIterator<Item = [f64; 3]> + '_ {
        x.iter().map(|p| [p.x, p.y, p.z])
    }

    /// One (N, 3) float64 row per vertex from `value` (checked: dtype, shape, finite).
    fn vertex_rows(&self, value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vec3>> {
        let n = self.sim.mesh().n_vertices();
        let rows = float_rows::<3>(value, what, Some(n))?;
        Ok(rows.into_iter().map(Vec3::from).collect())
    }
}

#[pymethods]
impl Sheet {
    /// A `width × height` rectangle (m) with its lower-left corner at the origin: two
    /// triangles when `edge_length` is None, else near-equilateral triangles of about that
    /// edge length (m). Flat at rest at z = 0.
    #[staticmethod]
    #[pyo3(signature = (width, height, material=None, edge_length=None, *, integrator="backward-euler", dt=1.0/30.0, gravity=false, mass_damping=0.0, stiffness_damping=0.0, contact=None, barrier_distance=None, contact_stiffness=None, friction=None, bending=None))]
    #[allow(clippy::too_many_arguments)]
    fn rectangle(
        width: f64,
        height: f64,
        material: Option<&Bound<'_, PyAny>>,
        edge_length: Option<f64>,
        integrator: &str,
        dt: f64,
        gravity: bool,
        mass_damping: f64,
        stiffness_damping: f64,
        contact: Option<bool>,
        barrier_distance: Option<f64>,
        contact_stiffness: Option<f64>,
        friction: Option<f64>,
        bending: Option<&str>,
    ) -> PyResult<Sheet> {
        let res = edge_length.map_or(Resolution::Minimal, Resolution::EdgeLength);
        let mesh = Mesh::rectangle(width, height, res).map_err(|e| value_error(e.to_string()))?;
        let s = SolverArgs {
            integrator,
            dt,
            gravity,
            mass_damping,
            stiffness_damping,
            max_angle_step: None,
            contact: ContactSpec {
                enabled: contact,
                barrier_distance,
                stiffness: contact_stiffness,
                friction,
            },
            bending,
        };
        Sheet::build(mesh, material_of(material)?, &s)
    }

    /// Any flat sheet: material coordinates `uv` (N, 2) float64 in metres and
    /// counter-clockwise triangles `faces` (M, 3) of vertex indices (any integer dtype).
    #[staticmethod]
    #[pyo3(signature = (uv, faces, material=None, *, integrator="backward-euler", dt=1.0/30.0, gravity=false, mass_damping=0.0, stiffness_damping=0.0, contact=None, barrier_distance=None, contact_stiffness=None, friction=None, bending=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_mesh(
        uv: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        material: Option<&Bound<'_, PyAny>>,
        integrator: &str,
        dt: f64,
        gravity: bool,
        mass_damping: f64,
        stiffness_damping: f64,
        contact: Option<bool>,
        barrier_distance: Option<f64>,
        contact_stiffness: Option<f64>,
        friction: Option<f64>,
        bending: Option<&str>,
    ) -> PyResult<Sheet> {
        let uv = float_rows::<2>(uv, "uv", None)?;
        let faces = index_rows::<3>(faces, "faces")?;
        let mesh = Mesh::from_triangles(uv, &faces).map_err(|e| value_error(e.to_string()))?;
        let s = SolverArgs {
            integrator,
            dt,
            gravity,
            mass_damping,
            stiffness_damping,
            max_angle_step: None,
            contact: ContactSpec {
                enabled: contact,
                barrier_distance,
                stiffness: contact_stiffness,
                friction,
            },
            bending,
        };
        Sheet::build(mesh, material_of(material)?, &s)
    }

    /// A crease pattern, FOLD (`.fold`) or SVG in Origami Simulator's conventions
    /// (`.svg`), as a flat sheet on the pattern's own triangulation with its creases cut but
    /// not folded (`fold_pattern` folds them). `size`: the longer side in metres (default
    /// from the file's unit, else 0.2 m); the sheet starts at the origin. `max_angle_step`:
    /// path following, the largest rest-angle change per sub-step in degrees (None: no
    /// limit), as a script's `[solver] max_angle_step`.
    #[staticmethod]
    #[pyo3(signature = (path, material=None, *, size=None, integrator="backward-euler", dt=1.0/30.0, gravity=false, mass_damping=0.0, stiffness_damping=0.0, max_angle_step=None, contact=None, barrier_distance=None, contact_stiffness=None, friction=None, bending=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_pattern(
        path: std::path::PathBuf,
        material: Option<&Bound<'_, PyAny>>,
        size: Option<f64>,
        integrator: &str,
        dt: f64,
        gravity: bool,
        mass_damping: f64,
        stiffness_damping: f64,
        max_angle_step: Option<f64>,
        contact: Option<bool>,
        barrier_distance: Option<f64>,
        contact_stiffness: Option<f64>,
        friction: Option<f64>,
        bending: Option<&str>,
    ) -> PyResult<Sheet> {
        if !shell_core::script::is_pattern(&path) {
            return Err(value_error(format!(
                "{}: a crease pattern must be a .fold or .svg file",
                path.display()
            )));
        }
        let name = path.display().to_string();
        let text =
            std::fs::read_to_string(&path).map_err(|e| value_error(format!("{name}: {e}")))?;
        let doc = pattern_document(&path, &text).map_err(value_error)?;
        let mesh = pattern_sheet(&doc, &name, size).map_err(|e| value_error(e.to_string()))?;
        let s = SolverArgs {
            integrator,
            dt,
            gravity,
            mass_damping,
            stiffness_damping,
            max_angle_step,
            contact: ContactSpec {
                enabled: contact,
                barrier_distance,
                stiffness: contact_stiffness,
                friction,
            },
            bending,
        };
        Sheet::build(mesh, material_of(material)?, &s)
    }

    /// Ramps every crease of the sheet (a pattern's, or any cut so far) to `percent` of its
    /// angle over `duration` seconds from now, all together, as `shellfold run` folds a
    /// pattern. No time passes.
    #[pyo3(signature = (percent=100.0, duration=2.0, *, ramp="linear", tan=false))]
    fn fold_pattern(&mut self, percent: f64, duration: f64, ramp: &str, tan: bool) -> PyResult<()> {
        let ramp = ramp_of(ramp)?;
        self.sim
            .fold_pattern(percent / 100.0, duration, ramp, param_of(tan))
            .map_err(|e| sim_error(&e))?;
        Ok(())
    }

    /// One step of a folding sequence: ramps the creases of the folds `folds` (fold ids:
    /// a pattern's FOLD edge indices, or the crease lines cut so far, numbered from 0; see
    /// `edge_folds`) over `duration` seconds from now to `angles` (one per fold, degrees),
    /// or all to `angle`, or to `percent` of each one's assigned angle (default 100). The
    /// other creases keep their ramps. No time passes.
    #[pyo3(signature = (folds, angles=None, *, angle=None, percent=None, duration=1.0, ramp="linear", tan=false))]
    #[allow(clippy::too_many_arguments)]
    fn fold_creases(
        &mut self,
        folds: Vec<u32>,
        angles: Option<Vec<f64>>,
        angle: Option<f64>,
        percent: Option<f64>,
        duration: f64,
        ramp: &str,
        tan: bool,
    ) -> PyResult<()> {
        let ramp = ramp_of(ramp)?;
        let target = match (angles, angle, percent) {
            (None, None, None) => CreaseAngles::Percent(100.0),
            (Some(a), None, None) => CreaseAngles::Degrees(a),
            (None, Some(a), None) => CreaseAngles::Degrees(vec![a; folds.len()]),
            (None, None, Some(p)) => CreaseAngles::Percent(p),
            _ => return Err(value_error("give one of angles, angle, percent")),
        };
        let ids: Vec<fold_mesh::FoldId> = folds.into_iter().map(fold_mesh::FoldId).collect();
        self.sim
            .fold_creases(&ids, &target, duration, ramp, param_of(tan))
            .map_err(|e| sim_error(&e))?;
        Ok(())
    }

    /// Cuts a crease from `from_` to `to` (points (x, y) in metres, or names such as
    /// "left-mid") and ramps its rest angle to `angle` degrees (+ valley, − mountain) over
    /// `duration` seconds from now. No time passes: `step`, `run` or `settle` advance it.
    #[pyo3(signature = (from_, to, angle, duration=1.0, *, ramp="linear", tan=false))]
    #[allow(clippy::too_many_arguments)]
    fn fold(
        &mut self,
        py: Python<'_>,
        from_: &Bound<'_, PyAny>,
        to: &Bound<'_, PyAny>,
        angle: f64,
        duration: f64,
        ramp: &str,
        tan: bool,
    ) -> PyResult<()> {
        let c = vec![(
            extract_point(from_, "from_")?,
            extract_point(to, "to")?,
            angle,
        )];
        self.fold_impl(py, c, duration, ramp, tan)
    }

    /// A fold given on the folded paper, through every layer it crosses: the line through
    /// where the material points `from_` and `to` are now, cutting straight down through
    /// the layers. Each layer gets a crease; layers facing as the layer of `from_` and `to`
    /// fold by `angle` degrees (+ valley), the others by `-angle`. The creases ramp over
    /// `duration` seconds from now and get the next fold ids; `layers` folds only that many,
    /// from the layer of `from_` and `to` (an outer one) into the stack. Returns the creases
    /// cut, as `[((x0, y0), (x1, y1), angle), ...]` on the flat sheet. No time passes.
    #[pyo3(signature = (from_, to, angle, duration=1.0, *, layers=None, ramp="linear", tan=false))]
    #[allow(clippy::too_many_arguments)]
    fn fold_through(
        &mut self,
        py: Python<'_>,
        from_: &Bound<'_, PyAny>,
        to: &Bound<'_, PyAny>,
        angle: f64,
        duration: f64,
        layers: Option<usize>,
        ramp: &str,
        tan: bool,
    ) -> PyResult<Vec<CutCrease>> {
        let ramp = ramp_of(ramp)?;
        let fold = shell_core::LayerFold {
            from: self.resolve(&extract_point(from_, "from_")?)?,
            to: self.resolve(&extract_point(to, "to")?)?,
            angle_deg: angle,
            layers,
        };
        let sim = &mut self.sim;
        let lines = py
            .detach(|| {
                no_panic(|| {
                    let lines = sim.layer_creases(&fold)?;
                    sim.fold(&lines, duration, ramp, param_of(tan))?;
                    Ok::<_, shell_core::SimError>(lines)
                })
            })?
            .map_err(|e| sim_error(&e))?;
        Ok(lines
            .iter()
            .map(|c| ((c.from[0], c.from[1]), (c.to[0], c.to[1]), c.angle_deg))
            .collect())
    }

    /// Several creases `[(from_, to, angle), ...]` that fold together over `duration`.
    #[pyo3(signature = (creases, duration=1.0, *, ramp="linear", tan=false))]
    fn fold_many(
        &mut self,
        py: Python<'_>,
        creases: &Bound<'_, PyAny>,
        duration: f64,
        ramp: &str,
        tan: bool,
    ) -> PyResult<()> {
        let mut c = Vec::new();
        let items = creases.try_iter().map_err(|_| {
            PyTypeError::new_err("creases must be a sequence of (from_, to, angle)")
        })?;
        for (i, item) in items.enumerate() {
            let item = item?;
            let (a, b, angle): (Bound<'_, PyAny>, Bound<'_, PyAny>, f64) =
                item.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "creases[{i}] must be (from_, to, angle), got {}",
                        type_name(&item)
                    ))
                })?;
            c.push((
                extract_point(&a, &format!("creases[{i}] from_"))?,
                extract_point(&b, &format!("creases[{i}] to"))?,
                angle,
            ));
        }
        if c.is_empty() {
            return Err(value_error("fold_many needs at least one crease"));
        }
        self.fold_impl(py, c, duration, ramp, tan)
    }

    /// Holds vertices where they are now: at `points` (each becomes a vertex if it is not
    /// one), within the segment `segment=(p, q)`, or inside `region=(lower_left,
    /// upper_right)`. Returns how many vertices were selected.
    #[pyo3(signature = (points=None, *, segment=None, region=None))]
    fn pin(
        &mut self,
        py: Python<'_>,
        points: Option<&Bound<'_, PyAny>>,
        segment: Option<&Bound<'_, PyAny>>,
        region: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        self.pin_impl(py, points, segment, region, true)
    }

    /// Pins `vertices` at `positions` ((K, 3) float64, metres), or moves their targets there:
    /// each travels to its target over the next step (a prescribed motion; with contact, a
    /// move that would take the sheet through itself fails the step).
    fn pin_at(&mut self, vertices: Vec<usize>, positions: &Bound<'_, PyAny>) -> PyResult<()> {
        let rows = float_rows::<3>(positions, "positions", Some(vertices.len()))?;
        let n = self.sim.mesh().n_vertices();
        if let Some(v) = vertices.iter().find(|&&v| v >= n) {
            return Err(value_error(format!(
                "vertex {v} out of range (the sheet has {n})"
            )));
        }
        for (&v, p) in vertices.iter().zip(rows) {
            self.sim
                .pin_at(v, Vec3::from(p))
                .map_err(|e| sim_error(&e))?;
        }
        Ok(())
    }

    /// Releases pinned vertices selected as `pin` selects them. Returns how many vertices
    /// were selected.
    #[pyo3(signature = (points=None, *, segment=None, region=None))]
    fn unpin(
        &mut self,
        py: Python<'_>,
        points: Option<&Bound<'_, PyAny>>,
        segment: Option<&Bound<'_, PyAny>>,
        region: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        self.pin_impl(py, points, segment, region, false)
    }

    /// Takes `n` time steps of `dt`.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: i64) -> PyResult<()> {
        let n =
            usize::try_from(n).map_err(|_| value_error(format!("n = {n} steps must be ≥ 0")))?;
        let (sim, dt, tally) = (&mut self.sim, self.dt, &mut self.tally);
        py.detach(|| {
            no_panic(|| {
                let mut poll = SignalPoll::new();
                let r = (|| {
                    for _ in 0..n {
                        tally.record(&sim.step(dt)?);
                        poll.poll()?;
                    }
                    Ok(())
                })();
                poll.finish(r)
            })
        })??;
        Ok(())
    }

    /// Advances exactly `duration` seconds in steps of `dt` (the last one shorter), as a
    /// script's fold step does after cutting its creases.
    fn run(&mut self, py: Python<'_>, duration: f64) -> PyResult<()> {
        let duration = check_duration("duration", duration)?;
        let (sim, dt, tally) = (&mut self.sim, self.dt, &mut self.tally);
        py.detach(|| {
            no_panic(|| {
                let mut poll = SignalPoll::new();
                let r = run_for(sim, dt, duration, false, &mut |_, e| {
                    if let shell_core::script::ScriptEvent::Stepped(d) = e {
                        tally.record(d);
                    }
                    poll.poll()
                });
                poll.finish(r)
            })
        })??;
        Ok(())
    }

    /// Steps until equilibrium (the running folds have finished, the sheet is still and the
    /// forces balance), for at most `duration` seconds: as a script's settle step. Without
    /// a duration, at most 5 s after the running folds end. Returns True at equilibrium,
    /// False when the time ran out.
    #[pyo3(signature = (duration=None))]
    fn settle(&mut self, py: Python<'_>, duration: Option<f64>) -> PyResult<bool> {
        let duration = match duration {
            Some(d) => check_duration("duration", d)?,
            None => {
                let left = self.sim.schedule().end_time() - self.sim.state().t;
                left.max(0.0) + SETTLE_MARGIN
            }
        };
        let (sim, dt, tally) = (&mut self.sim, self.dt, &mut self.tally);
        let settled = py.detach(|| {
            no_panic(|| {
                let mut poll = SignalPoll::new();
                let r = run_for(sim, dt, duration, true, &mut |_, e| {
                    if let shell_core::script::ScriptEvent::Stepped(d) = e {
                        tally.record(d);
                    }
                    poll.poll()
                });
                poll.finish(r)
            })
        })??;
        Ok(settled)
    }

    /// World positions (N, 3) float64, m: a copy. Assign an (N, 3) float64 array to move the
    /// vertices (velocities stay).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_to_array(py, Self::state_rows(&self.sim.state().x))
    }

    #[setter]
    fn set_positions(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = self.vertex_rows(value, "positions")?;
        let v = self.sim.state().v.clone();
        self.sim.set_state(x, v).map_err(|e| sim_error(&e))
    }

    /// Velocities (N, 3) float64, m/s: a copy. Assign an (N, 3) float64 array to set them.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_to_array(py, Self::state_rows(&self.sim.state().v))
    }

    #[setter]
    fn set_velocities(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = self.vertex_rows(value, "velocities")?;
        let x = self.sim.state().x.clone();
        self.sim.set_state(x, v).map_err(|e| sim_error(&e))
    }

    /// Material coordinates of the vertices on the flat sheet (N, 2) float64, m: a copy.
    #[getter]
    fn material_coords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_to_array(py, self.sim.mesh().uvs().iter().copied())
    }

    /// Triangles (M, 3) int64, counter-clockwise on the flat sheet: a copy.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let m = self.sim.mesh();
        rows_to_array(
            py,
            m.faces()
                .map(|f| m.face_vertices(f).map(|v| i64::from(v.0))),
        )
    }

    /// Edges (E, 2) int64 as vertex pairs: a copy. `edge_kinds`, `edge_angles()` and
    /// `rest_angles()` follow the same order.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let m = self.sim.mesh();
        rows_to_array(
            py,
            m.edges()
                .map(|e| m.edge_vertices(e).map(|v| i64::from(v.0))),
        )
    }

    /// The kind of every edge (E,) as strings: "boundary", "plain" (triangulation only),
    /// or a crease's "mountain", "valley", "flat" or "unassigned".
    #[getter]
    fn edge_kinds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = self.sim.mesh();
        let kinds: Vec<&str> = m
            .edges()
            .map(|e| match m.edge_kind(e) {
                EdgeKind::Boundary => "boundary",
                EdgeKind::Plain => "plain",
                EdgeKind::Crease(c) => match c.assignment {
                    Assignment::Mountain => "mountain",
                    Assignment::Valley => "valley",
                    Assignment::Flat => "flat",
                    Assignment::Unassigned => "unassigned",
                },
            })
            .collect();
        py.import("numpy")?.call_method1("array", (kinds, "U10"))
    }

    /// The fold id of every edge (E,) int64: the fold a crease belongs to (what
    /// `fold_creases` names), −1 for boundary and plain edges.
    #[getter]
    fn edge_folds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let m = self.sim.mesh();
        let ids: Vec<i64> = m
            .edges()
            .map(|e| m.edge_kind(e).crease().map_or(-1, |c| i64::from(c.fold.0)))
            .collect();
        PyArray1::from_vec(py, ids)
    }

    /// Which vertices are pinned (N,) bool: a copy.
    #[getter]
    fn pinned<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let pins = self.sim.pins();
        let v = (0..self.sim.mesh().n_vertices())
            .map(|i| pins.is_pinned(i))
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// The current fold angle of every edge (E,) float64 in degrees, valley positive; NaN on
    /// boundary edges (they have no dihedral angle).
    fn edge_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let a = self.sim.model().angles(&self.sim.state().x);
        self.per_edge_degrees(py, &a)
    }

    /// The current rest angle of every edge (E,) float64 in degrees (ramping towards the
    /// fold targets while folds run); NaN on boundary edges.
    fn rest_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let a = self.sim.model().rest_angles().to_vec();
        self.per_edge_degrees(py, &a)
    }

    /// Energies of the current state in joules: "stretch", "bend", "crease", "gravity",
    /// "external" (point loads), "kinetic" (½ Σ m v² with lumped masses) and "total".
    fn energies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.sim.energy().map_err(|e| sim_error(&e))?;
        let kinetic = self
            .sim
            .state()
            .kinetic_energy(&self.sim.model().lumped_masses());
        let d = PyDict::new(py);
        d.set_item("stretch", e.stretch)?;
        d.set_item("bend", e.bend)?;
        d.set_item("crease", e.crease)?;
        d.set_item("gravity", e.gravity)?;
        d.set_item("external", e.external)?;
        d.set_item("kinetic", kinetic)?;
        d.set_item("total", e.total() + kinetic)?;
        Ok(d)
    }

    /// What the last time step did (None before the first): time, step length, sub-steps,
    /// Newton and solver work, the residual force, energies and timings.
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(s) = &self.tally.last else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("t", s.t)?;
        d.set_item("dt", s.dt)?;
        d.set_item("min_substep", s.min_substep)?;
        d.set_item("substeps", s.substeps)?;
        d.set_item("rejected", s.rejected)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        d.set_item("line_search_steps", s.line_search_steps)?;
        d.set_item("cg_iterations", s.cg_iterations)?;
        d.set_item("factorizations", s.factorizations)?;
        d.set_item("regularized", s.regularized)?;
        d.set_item("residual", s.residual)?;
        let e = PyDict::new(py);
        e.set_item("stretch", s.energy.stretch)?;
        e.set_item("bend", s.energy.bend)?;
        e.set_item("crease", s.energy.crease)?;
        e.set_item("gravity", s.energy.gravity)?;
        e.set_item("external", s.energy.external)?;
        e.set_item("kinetic", s.kinetic)?;
        e.set_item("total", s.total_energy())?;
        d.set_item("energy", e)?;
        d.set_item("assembly_seconds", s.assembly_seconds)?;
        d.set_item("line_search_seconds", s.line_search_seconds)?;
        d.set_item("factor_seconds", s.factor_seconds)?;
        d.set_item("solve_seconds", s.solve_seconds)?;
        d.set_item("contact_pairs", s.contact_pairs)?;
        d.set_item("contact_min_gap", s.contact_min_gap)?;
        d.set_item("contact_energy", s.contact_energy)?;
        d.set_item("contact_caps", s.contact_caps)?;
        d.set_item("broad_seconds", s.broad_seconds)?;
        d.set_item("barrier_seconds", s.barrier_seconds)?;
        d.set_item("ccd_seconds", s.ccd_seconds)?;
        Ok(Some(d))
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.sim.state().t
    }

    /// The time step (s) of `step`, `run` and `settle`; assignable.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    #[setter]
    fn set_dt(&mut self, dt: f64) -> PyResult<()> {
        self.dt = check_dt(dt)?;
        Ok(())
    }

    /// The integrator's name.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.sim.params().integrator.name()
    }

    /// The sheet's material.
    #[getter]
    fn material(&self) -> Material {
        Material {
            inner: *self.sim.model().material(),
        }
    }

    /// Number of vertices (grows when folds and pins cut the mesh).
    #[getter]
    fn n_vertices(&self) -> usize {
        self.sim.mesh().n_vertices()
    }

    /// Number of triangles.
    #[getter]
    fn n_faces(&self) -> usize {
        self.sim.mesh().n_faces()
    }

    /// Number of edges.
    #[getter]
    fn n_edges(&self) -> usize {
        self.sim.mesh().n_edges()
    }

    /// How many times folds and pins have changed the mesh (arrays read before a change
    /// no longer match the sheet).
    #[getter]
    fn topology_version(&self) -> u64 {
        self.sim.topology_version()
    }

    /// True when the last step ended at equilibrium (False before the first step).
    fn is_settled(&self) -> bool {
        self.tally
            .last
            .as_ref()
            .is_some_and(|d| self.sim.is_settled(d))
    }

    /// Time steps taken since the sheet was made (by `step`, `run`, `settle`, or the
    /// script of `fold_script`).
    #[getter]
    fn n_steps(&self) -> usize {
        self.tally.steps
    }

    /// Newton iterations of all the time steps taken since the sheet was made (0 for the
    /// explicit integrators).
    #[getter]
    fn n_newton_iterations(&self) -> usize {
        self.tally.newton_iterations
    }

    fn __repr__(&self) -> String {
        format!(
            "<shellfold.Sheet: {} vertices, {} triangles, t = {:.4} s, dt = {} s, {}>",
            self.sim.mesh().n_vertices(),
            self.sim.mesh().n_faces(),
            self.sim.state().t,
            self.dt,
            self.sim.params().integrator.name()
        )
    }
}
