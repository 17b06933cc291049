//! `shellfold check SCRIPT`: parse a fold script and cut its creases without simulating;
//! report the creases, the mesh and any problem.

use std::io::Write;
use std::path::PathBuf;

use shell_core::script::Step;

use crate::CliError;

/// Arguments of `check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A fold script (.toml, or .json).
    pub script: PathBuf,
}

/// Runs `check`.
///
/// # Errors
/// [`CliError`] (bad input) naming the file, line and step of the first problem.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let (
        super::Loaded {
            name, script, sim, ..
        },
        folds,
    ) = super::load_and_cut(&args.script)?;
    let (w, h) = (script.paper.width, script.paper.height);
    let m = sim.mesh();
    let crease_edges = m.edges().filter(|&e| m.edge_kind(e).is_crease()).count();
    writeln!(
        out,
        "{name}: ok\n  paper {w} × {h} m, {} steps, {folds} creases in {} fold steps\n  mesh after surgery: {} vertices, {} triangles, {crease_edges} crease edges; valid: {}",
        script.steps.len(),
        script.steps.iter().filter(|s| matches!(s, Step::Fold(_))).count(),
        m.n_vertices(),
        m.n_faces(),
        match m.validate() {
            Ok(()) => "yes".to_string(),
            Err(e) => format!("no ({e})"),
        }
    )
    .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
