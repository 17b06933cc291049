//! `shellfold render FILE.mcap --at TIME --out FILE.png`: a frame of a recording as an
//! image — the last recorded state at or before `TIME` with the topology it was recorded
//! with, in the look of the script's `[view]` (recorded as metadata).

use std::io::Write;
use std::path::PathBuf;

use crate::record::Recorded;
use crate::render::{save_png, Renderer};
use crate::{CliError, EXIT_NO_IMAGES};

/// Arguments of `render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A recording written by `shellfold run`.
    pub recording: PathBuf,
    /// Simulated time in seconds (the last frame at or before it; the last frame when it is
    /// past the end). Default: the end.
    #[arg(long)]
    pub at: Option<f64>,
    /// Where to write the image (PNG).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `render`.
///
/// # Errors
/// Bad input for an unreadable recording or a bad time; [`EXIT_NO_IMAGES`] when rendering
/// fails (no graphics adapter).
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let at = args.at.unwrap_or(f64::INFINITY);
    if at.is_nan() {
        return Err(CliError::bad_input("--at must be a time in seconds"));
    }
    let name = args.recording.display();
    let rec = Recorded::read(&args.recording).map_err(CliError::bad_input)?;
    let k = rec.index_at(at);
    let f = rec
        .frame(k)
        .map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let frame = f.frame;
    let failed = |e: crate::render::RenderError| CliError {
        message: format!("{}: {e}", args.out.display()),
        status: EXIT_NO_IMAGES,
    };
    let mut r = Renderer::new().map_err(failed)?;
    let img = r
        .render(&frame.scene(), &rec.view.style(), &rec.view.camera())
        .map_err(failed)?;
    save_png(&img, &args.out).map_err(failed)?;
    writeln!(
        out,
        "wrote {}: frame {} at t = {:.4} s",
        args.out.display(),
        rec.states[k].frame,
        f.time
    )
    .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
