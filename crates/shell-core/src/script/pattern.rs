//! A FOLD crease pattern as a run: every crease folds together to its assigned angle (or a
//! percentage of it), then the sheet settles — what `shellfold run pattern.fold` does.

use fold_mesh::fold_format::{read_fold_value, ImportOptions};
use fold_mesh::Mesh;
use serde_json::Value;

use super::apply::simulation_of;
use super::types::{
    ContactSpec, FoldAllStep, FoldCreasesStep, MaterialSpec, MeshSpec, PaperSpec, Script,
    SettleStep, SolverSpec, Step,
};
use super::ScriptError;
use crate::{Integrator, Ramp, Simulation};

/// How to fold a FOLD crease pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternRun {
    /// Length of the sheet's longer side in metres. `None`: from the file's `frame_unit`
    /// when it is a physical unit, else [`PatternRun::DEFAULT_SIZE`] (Origami Simulator's
    /// files are unit-less).
    pub size: Option<f64>,
    /// Percentage of every crease's assigned angle to fold to, 0–100.
    pub percent: f64,
    /// Seconds over which the creases ramp.
    pub duration: f64,
    /// Longest settle afterwards (seconds; it stops at equilibrium).
    pub settle: f64,
    /// The paper.
    pub material: MaterialSpec,
    /// The solver.
    pub solver: SolverSpec,
    /// Gravity along −z.
    pub gravity: bool,
    /// Paper–paper contact (default on).
    pub contact: ContactSpec,
}

impl PatternRun {
    /// The longer side of a unit-less pattern's sheet: 0.2 m.
    pub const DEFAULT_SIZE: f64 = 0.2;
}

impl Default for PatternRun {
    fn default() -> Self {
        PatternRun {
            size: None,
            percent: 100.0,
            duration: 2.0,
            settle: 3.0,
            material: MaterialSpec::default(),
            solver: SolverSpec::default(),
            gravity: false,
            contact: ContactSpec::default(),
        }
    }
}

/// The flat sheet of a crease pattern's FOLD document `doc` (from `file`): its mesh with
/// every crease cut, `size` metres on its longer side (`None`: from the file's
/// `frame_unit` when it is a physical unit, else [`PatternRun::DEFAULT_SIZE`]), moved so that
/// its bounding box starts at the origin.
///
/// # Errors
/// [`ScriptError`] naming the file: a malformed pattern (with the FOLD key and index), or a
/// size that is not positive.
pub fn pattern_sheet(doc: &Value, file: &str, size: Option<f64>) -> Result<Mesh, ScriptError> {
    let err = |message: String| file_error(file, message);
    if let Some(s) = size {
        if !(s.is_finite() && s > 0.0) {
            return Err(err(format!("sheet size {s} m must be positive")));
        }
    }
    let read =
        |opts: &ImportOptions| read_fold_value(doc.clone(), opts).map_err(|e| err(e.to_string()));
    let unit = read(&ImportOptions::default())?;
    let (lo, hi) = unit.mesh.uv_bounds();
    let longest = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let size = size.unwrap_or_else(|| {
        unit.meta
            .unit_in_metres()
            .map_or(PatternRun::DEFAULT_SIZE, |m| m * longest)
    });
    let mut mesh = read(&ImportOptions {
        scale: size / longest,
        ..ImportOptions::default()
    })?
    .mesh;
    let (lo, _) = mesh.uv_bounds();
    mesh.translate([-lo[0], -lo[1]]);
    Ok(mesh)
}

fn file_error(file: &str, message: String) -> ScriptError {
    ScriptError {
        file: file.to_string(),
        line: None,
        column: None,
        step: None,
        message,
    }
}

/// Reads a crease pattern's FOLD document `doc` (from `file`; [`super::pattern_document`]
/// reads FOLD and SVG files into one) and returns the script that folds it as `run` says (a
/// `fold-all` step, then a `settle`) with the simulation of its sheet ([`pattern_sheet`]),
/// so that named points work as in scripts.
///
/// # Errors
/// [`ScriptError`] naming the file: a malformed pattern (with the FOLD key and index), or
/// bad run options.
pub fn pattern_script(
    doc: &Value,
    file: &str,
    run: &PatternRun,
) -> Result<(Script, Simulation), ScriptError> {
    let err = |message: String| file_error(file, message);
    if !(run.percent.is_finite() && (0.0..=100.0).contains(&run.percent)) {
        return Err(err(format!(
            "fold percent {} is outside [0, 100]",
            run.percent
        )));
    }
    if !(run.duration.is_finite()
        && run.duration >= 0.0
        && run.settle.is_finite()
        && run.settle > 0.0)
    {
        return Err(err(format!(
            "fold duration {} s must be ≥ 0 and settle {} s positive",
            run.duration, run.settle
        )));
    }
    let sv = &run.solver;
    if !(sv.dt.is_finite() && sv.dt > 0.0) {
        return Err(err(format!("time step {} s must be positive", sv.dt)));
    }
    if let Some(a) = sv.max_angle_step {
        if !(a.is_finite() && a > 0.0) {
            return Err(err(format!("max angle step {a}° must be positive")));
        }
    }
    let integrator = Integrator::from_name(&sv.integrator).map_err(err)?;
    run.contact
        .params(&integrator)
        .map_err(|m| err(format!("contact: {m}")))?;
    let mesh = pattern_sheet(doc, file, run.size)?;
    let folding = match sequence(doc, &mesh, run).map_err(err)? {
        Some(seq) => seq.into_iter().map(Step::FoldCreases).collect(),
        None => vec![Step::FoldAll(FoldAllStep {
            percent: run.percent,
            duration: run.duration,
            ramp: Ramp::Linear,
            tan: false,
        })],
    };
    let (lo, hi) = mesh.uv_bounds();
    let script = Script {
        paper: PaperSpec {
            width: hi[0] - lo[0],
            height: hi[1] - lo[1],
            material: run.material.clone(),
            mesh: MeshSpec::Default,
            gravity: run.gravity,
            bending: None,
        },
        solver: run.solver.clone(),
        contact: run.contact.clone(),
        steps: folding
            .into_iter()
            .chain([Step::Settle(SettleStep {
                duration: run.settle,
                until_rest: true,
                steps: None,
            })])
            .collect(),
        view: Default::default(),
    };
    let sim = simulation_of(mesh, &script).map_err(|e| err(e.to_string()))?;
    Ok((script, sim))
}

/// The key of a FOLD pattern's folding sequence.
pub const SEQUENCE_KEY: &str = "shellfold:sequence";

/// The folding sequence of a FOLD document, if it has one: `shellfold:sequence`, a list of
/// `fold-creases` steps naming FOLD edge indices (`edges`), each step's duration defaulting
/// to the run's fold duration. Every edge named must be a crease (M, V, F or U) of `mesh`.
///
/// # Errors
/// A message naming the step (`shellfold:sequence[k]`) and what is wrong with it; a fold
/// percent other than 100 (it applies to folding all creases at once, not to a sequence).
fn sequence(
    doc: &Value,
    mesh: &Mesh,
    run: &PatternRun,
) -> Result<Option<Vec<FoldCreasesStep>>, String> {
    let Some(seq) = doc.get(SEQUENCE_KEY) else {
        return Ok(None);
    };
    let Some(items) = seq.as_array().filter(|a| !a.is_empty()) else {
        return Err(format!("{SEQUENCE_KEY} must be a non-empty list of steps"));
    };
    if run.percent != 100.0 {
        return Err(format!(
            "fold percent {} applies to folding every crease at once; this pattern has a {SEQUENCE_KEY}",
            run.percent
        ));
    }
    let creases: std::collections::BTreeSet<u32> = mesh
        .edges()
        .filter_map(|e| mesh.edge_kind(e).crease().map(|c| c.fold.0))
        .collect();
    let mut out = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let at = |m: String| format!("{SEQUENCE_KEY}[{k}]: {m}");
        let mut item = item.clone();
        if let Some(obj) = item.as_object_mut() {
            obj.entry("duration").or_insert(Value::from(run.duration));
        }
        let step: FoldCreasesStep = serde_json::from_value(item).map_err(|e| at(e.to_string()))?;
        step.check().map_err(at)?;
        if let Some(e) = step.folds.iter().find(|e| !creases.contains(e)) {
            return Err(at(format!(
                "edge {e} is not a crease (M, V, F or U) of the pattern"
            )));
        }
        out.push(step);
    }
    Ok(Some(out))
}
