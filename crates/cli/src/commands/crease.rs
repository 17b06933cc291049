//! `shellfold crease SCRIPT --out FILE.fold [--png FILE.png]`: the flat crease pattern of a
//! script (every fold line cut into the sheet, nothing simulated), for other tools, and as a
//! folding diagram (valleys dashed, mountains dash-dotted).

use std::io::Write;
use std::path::PathBuf;

use fold_mesh::fold_format::ExportOptions;

use crate::picture::FlatPattern;
use crate::render::{save_png, DiagramStyle, RenderError, Renderer};
use crate::{CliError, EXIT_NO_IMAGES};

/// Arguments of `crease`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A fold script (.toml, or .json).
    pub script: PathBuf,
    /// Where to write the FOLD file.
    #[arg(long, required_unless_present = "png")]
    pub out: Option<PathBuf>,
    /// Where to draw the pattern as a folding diagram (PNG).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Size of the diagram in pixels (the longer side).
    #[arg(long, default_value_t = 1024)]
    pub size: u32,
}

/// Runs `crease`.
///
/// # Errors
/// [`CliError`] (bad input) naming the file, line and step of the first problem, or the
/// output path when it cannot be written.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let (super::Loaded { script, sim, .. }, _) = super::load_and_cut(&args.script)?;
    let title = args
        .script
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned());
    let m = sim.mesh();
    let creases = m.edges().filter(|&e| m.edge_kind(e).is_crease()).count();
    let report = |out: &mut dyn Write, path: &std::path::Path| {
        writeln!(
            out,
            "wrote {}: {} vertices, {} triangles, {creases} crease edges",
            path.display(),
            m.n_vertices(),
            m.n_faces()
        )
        .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
    };
    if let Some(path) = &args.out {
        let opts = ExportOptions {
            title,
            ..ExportOptions::default()
        };
        crate::files::write_fold(path, m, &opts).map_err(CliError::bad_input)?;
        report(out, path)?;
    }
    if let Some(path) = &args.png {
        let (w, h) = (script.paper.width, script.paper.height);
        let long = args.size.clamp(16, 8192);
        let (pw, ph) = if w >= h {
            (long, ((f64::from(long) * h / w).round() as u32).max(16))
        } else {
            (((f64::from(long) * w / h).round() as u32).max(16), long)
        };
        let failed = |e: RenderError| CliError {
            message: format!("{}: {e}", path.display()),
            status: EXIT_NO_IMAGES,
        };
        let mut r = Renderer::new().map_err(failed)?;
        let img = r
            .render_diagram(
                &FlatPattern::of_mesh(m).diagram(),
                &DiagramStyle::default(),
                pw,
                ph,
            )
            .map_err(failed)?;
        save_png(&img, path).map_err(failed)?;
        report(out, path)?;
    }
    Ok(())
}
