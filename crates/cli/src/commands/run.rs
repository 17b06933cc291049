//! `shellfold run INPUT… --out DIR`: fold scripts (or FOLD crease patterns), record each to
//! `DIR/<name>.mcap` and write its final state as `DIR/<name>.obj` and `DIR/<name>.fold`.
//! Several inputs (or a directory of them) run in parallel with a summary table at the end.
//! Images: `DIR/<name>.png`, with `--frames N` stills and with `--animation` a GIF.

use std::io::Write;
use std::path::PathBuf;

use shell_core::script::{ContactSpec, PatternRun, SolverSpec};

use super::batch::{expand, run_all, summary};
use super::images::ImageOptions;
use super::job::{JobOptions, Status};
use crate::CliError;

/// Arguments of `run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Fold scripts (.toml, .json), crease patterns (FOLD .fold, or SVG .svg in Origami
    /// Simulator's colour conventions), or directories of them.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing but errors (no progress bar, no report).
    #[arg(long, short, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Report every step of every script as it begins.
    #[arg(long, short)]
    pub verbose: bool,
    /// Recorded frames per second of simulated time.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// How many inputs fold at once (default: the number of cores).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// Pattern inputs (FOLD, SVG): fold every crease to this percentage of its assigned angle.
    #[arg(long, default_value_t = 100.0)]
    pub fold_percent: f64,
    /// Pattern inputs: the longer side of the sheet in metres (default: from the file's
    /// frame_unit, or 0.2 m for unit-less patterns such as Origami Simulator's).
    #[arg(long)]
    pub size: Option<f64>,
    /// Pattern inputs: seconds over which the creases fold (then the sheet settles).
    #[arg(long, default_value_t = 2.0)]
    pub fold_duration: f64,
    /// Pattern inputs: the integrator (backward-euler, newmark, newmark-damped,
    /// quasi-static, explicit-euler, symplectic-euler).
    #[arg(long, default_value = "backward-euler")]
    pub integrator: String,
    /// Pattern inputs: the time step in seconds.
    #[arg(long, default_value_t = shell_core::script::DEFAULT_DT)]
    pub dt: f64,
    /// Pattern inputs: path following, the largest change of any rest angle within one
    /// sub-step in degrees (default: no limit).
    #[arg(long, value_name = "DEGREES")]
    pub max_angle_step: Option<f64>,
    /// Pattern inputs: let layers pass through each other (paper–paper contact is on by
    /// default, as in scripts).
    #[arg(long)]
    pub no_contact: bool,
    /// Do not render `DIR/<name>.png` of the final state.
    #[arg(long)]
    pub no_png: bool,
    /// Also render N stills spread evenly over the run: `DIR/<name>-frame-000.png`, ….
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub frames: usize,
    /// Also write `DIR/<name>.gif`, an animation of the whole fold (10 frames per simulated
    /// second, 384×384).
    #[arg(long)]
    pub animation: bool,
}

/// Runs `run` and returns the exit status: 0 when every input folded;
/// [`crate::EXIT_INTERRUPTED`] after Ctrl-C, else [`crate::EXIT_FAILED`] when a simulation
/// failed, else [`crate::EXIT_BAD_INPUT`] when an input was bad, else
/// [`crate::EXIT_NO_IMAGES`] when everything but the images was written. Each input's error goes to
/// `err` as it happens, naming the file (and line and step); the others run on.
///
/// # Errors
/// [`CliError`] (bad input) for bad arguments: a missing input, a bad `--fps`, two inputs
/// with the same output name.
pub fn run(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    if !(args.fps.is_finite() && args.fps > 0.0) {
        return Err(CliError::bad_input(format!(
            "--fps {} must be positive",
            args.fps
        )));
    }
    if args.jobs == Some(0) {
        return Err(CliError::bad_input("--jobs must be at least 1"));
    }
    let inputs = expand(&args.inputs)?;
    let opts = JobOptions {
        out: args.out.clone(),
        fps: args.fps,
        pattern: PatternRun {
            size: args.size,
            percent: args.fold_percent,
            duration: args.fold_duration,
            solver: SolverSpec {
                integrator: args.integrator.clone(),
                dt: args.dt,
                max_angle_step: args.max_angle_step,
                ..SolverSpec::default()
            },
            contact: ContactSpec {
                enabled: args.no_contact.then_some(false),
                ..ContactSpec::default()
            },
            ..PatternRun::default()
        },
        verbose: args.verbose,
        images: ImageOptions {
            png: !args.no_png,
            frames: args.frames,
            animation: args.animation,
        },
    };
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let outcomes = run_all(&inputs, &opts, jobs, args.quiet, out, err);
    if inputs.len() > 1 && !args.quiet {
        summary(&outcomes, out)
            .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))?;
    }
    let worst = [
        Status::Interrupted,
        Status::Failed,
        Status::BadInput,
        Status::NoImages,
    ]
    .into_iter()
    .find(|s| outcomes.iter().any(|o| o.status == *s))
    .unwrap_or(Status::Done);
    Ok(worst.exit_code())
}
