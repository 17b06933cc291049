//! `shellfold inspect FILE.fold|FILE.svg`: read a crease pattern and report what it became.

use std::io::Write;
use std::path::PathBuf;

use fold_mesh::{fold_format, Assignment, EdgeKind};

use crate::CliError;

/// Arguments of `inspect`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A crease pattern: FOLD 1.x, or SVG in Origami Simulator's colour conventions.
    pub file: PathBuf,
}

/// Runs `inspect`.
///
/// # Errors
/// [`CliError`] (bad input) naming the file and what is wrong in it.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let name = args.file.display();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let doc =
        shell_core::script::pattern_document(&args.file, &text).map_err(CliError::bad_input)?;
    let pat = fold_format::read_fold_value(doc, &fold_format::ImportOptions::default())
        .map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let m = &pat.mesh;
    let mut counts = [0usize; 4];
    let (mut boundary, mut plain) = (0, 0);
    for e in m.edges() {
        match m.edge_kind(e) {
            EdgeKind::Boundary => boundary += 1,
            EdgeKind::Plain => plain += 1,
            EdgeKind::Crease(c) => {
                counts[match c.assignment {
                    Assignment::Mountain => 0,
                    Assignment::Valley => 1,
                    Assignment::Flat => 2,
                    Assignment::Unassigned => 3,
                }] += 1
            }
        }
    }
    let report = format!(
        "{}\n  title: {}\n  vertices {}, edges {}, triangles {} (source faces {}{})\n  creases: {} mountain, {} valley, {} flat, {} unassigned; {} boundary, {} triangulation edges\n  sheet area {:.6} (file units{})\n  mesh valid: {}\n",
        args.file.display(),
        pat.meta.title().unwrap_or("(none)"),
        m.n_vertices(),
        m.n_edges(),
        m.n_faces(),
        pat.face_map.iter().max().map_or(0, |&f| f + 1),
        if pat.faces_traced { ", traced from edges" } else { "" },
        counts[0],
        counts[1],
        counts[2],
        counts[3],
        boundary,
        plain,
        m.sheet_area(),
        pat.meta.unit_in_metres().map_or(String::new(), |u| format!(", 1 unit = {u} m")),
        match m.validate() {
            Ok(()) => "yes".to_string(),
            Err(e) => format!("no: {e}"),
        }
    );
    out.write_all(report.as_bytes())
        .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
