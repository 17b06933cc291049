//! `shellfold crease SCRIPT --out FILE.fold`: the flat crease pattern of a script (every fold
//! line cut into the sheet, nothing simulated), for other tools.

use std::io::Write;
use std::path::PathBuf;

use fold_mesh::fold_format::{write_fold_file, ExportOptions};
use shell_core::script::cut_all_folds;

use crate::CliError;

/// Arguments of `crease`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A fold script (.toml, or .json).
    pub script: PathBuf,
    /// Where to write the FOLD file.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `crease`.
///
/// # Errors
/// [`CliError`] (bad input) naming the file, line and step of the first problem, or the
/// output path when it cannot be written.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let super::Loaded {
        name,
        text: _,
        script,
        mut sim,
    } = super::load_script(&args.script)?;
    cut_all_folds(&script, &mut sim)
        .map_err(|(k, e)| CliError::bad_input(format!("{name}: step {}: {e}", k + 1)))?;
    let title = args
        .script
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned());
    let opts = ExportOptions {
        title,
        ..ExportOptions::default()
    };
    write_fold_file(&args.out, sim.mesh(), &opts)
        .map_err(|e| CliError::bad_input(format!("{}: {e}", args.out.display())))?;
    let m = sim.mesh();
    let creases = m.edges().filter(|&e| m.edge_kind(e).is_crease()).count();
    writeln!(
        out,
        "wrote {}: {} vertices, {} triangles, {creases} crease edges",
        args.out.display(),
        m.n_vertices(),
        m.n_faces()
    )
    .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
