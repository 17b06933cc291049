//! `shellfold sheet`: a triangulated rectangle written as FOLD, to start a crease pattern
//! from or to look at the mesher's output.

use std::io::Write;
use std::path::PathBuf;

use fold_mesh::{fold_format, Mesh, Resolution};

use crate::CliError;

/// Arguments of `sheet`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Width in metres.
    #[arg(long)]
    pub width: f64,
    /// Height in metres.
    #[arg(long)]
    pub height: f64,
    /// Edge length of the near-equilateral triangles (metres); omitted: two triangles.
    #[arg(long)]
    pub edge_length: Option<f64>,
    /// Where to write the FOLD file.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `sheet`.
///
/// # Errors
/// [`CliError`] (bad input) for a bad size, or when the file cannot be written.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let res = args
        .edge_length
        .map_or(Resolution::Minimal, Resolution::EdgeLength);
    let mesh = Mesh::rectangle(args.width, args.height, res)
        .map_err(|e| CliError::bad_input(e.to_string()))?;
    crate::files::write_fold(&args.out, &mesh, &fold_format::ExportOptions::default())
        .map_err(CliError::bad_input)?;
    writeln!(
        out,
        "wrote {}: {} vertices, {} triangles",
        args.out.display(),
        mesh.n_vertices(),
        mesh.n_faces()
    )
    .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
