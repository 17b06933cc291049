//! A FOLD crease pattern as a run: every crease folds together to its assigned angle (or a
//! percentage of it), then the sheet settles — what `shellfold run pattern.fold` does.

use fold_mesh::fold_format::{read_fold_with, ImportOptions};

use super::apply::simulation_of;
use super::types::{
    FoldAllStep, MaterialSpec, MeshSpec, PaperSpec, Script, SettleStep, SolverSpec, Step,
};
use super::ScriptError;
use crate::{Ramp, Simulation};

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
        }
    }
}

/// Reads a FOLD crease pattern (`text`, from `file`) and returns the script that folds it as
/// `run` says (a `fold-all` step, then a `settle`) with the simulation of its sheet, moved so
/// that its bounding box starts at the origin (named points then work as in scripts).
///
/// # Errors
/// [`ScriptError`] naming the file: a malformed pattern (with the FOLD key and index), or
/// bad run options.
pub fn pattern_script(
    text: &str,
    file: &str,
    run: &PatternRun,
) -> Result<(Script, Simulation), ScriptError> {
    let err = |message: String| ScriptError {
        file: file.to_string(),
        line: None,
        column: None,
        step: None,
        message,
    };
    if !(run.percent.is_finite() && (0.0..=100.0).contains(&run.percent)) {
        return Err(err(format!(
            "fold percent {} is outside [0, 100]",
            run.percent
        )));
    }
    if let Some(s) = run.size {
        if !(s.is_finite() && s > 0.0) {
            return Err(err(format!("sheet size {s} m must be positive")));
        }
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
    let unit = read_fold_with(text, &ImportOptions::default()).map_err(|e| err(e.to_string()))?;
    let (lo, hi) = unit.mesh.uv_bounds();
    let longest = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let size = run.size.unwrap_or_else(|| {
        unit.meta
            .unit_in_metres()
            .map_or(PatternRun::DEFAULT_SIZE, |m| m * longest)
    });
    let opts = ImportOptions {
        scale: size / longest,
        ..ImportOptions::default()
    };
    let mut mesh = read_fold_with(text, &opts)
        .map_err(|e| err(e.to_string()))?
        .mesh;
    let (lo, hi) = mesh.uv_bounds();
    mesh.translate([-lo[0], -lo[1]]);
    let script = Script {
        paper: PaperSpec {
            width: hi[0] - lo[0],
            height: hi[1] - lo[1],
            material: run.material.clone(),
            mesh: MeshSpec::Default,
            gravity: run.gravity,
        },
        solver: run.solver.clone(),
        steps: vec![
            Step::FoldAll(FoldAllStep {
                percent: run.percent,
                duration: run.duration,
                ramp: Ramp::Linear,
                tan: false,
            }),
            Step::Settle(SettleStep {
                duration: run.settle,
                until_rest: true,
            }),
        ],
        view: Default::default(),
    };
    let sim = simulation_of(mesh, &script).map_err(|e| err(e.to_string()))?;
    Ok((script, sim))
}
