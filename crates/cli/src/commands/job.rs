//! One input of `shellfold run`: load it, fold it while recording, write the final state.
//! A job never panics on bad input and always finishes the files it started.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::ProgressBar;
use shell_core::script::{apply, PatternRun, ScriptEvent, Step};
use shell_core::SimError;

use super::images::{ImageOptions, Imager};
use crate::record::Recorder;
use crate::{export, interrupt, EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_NO_IMAGES};

/// What every job of a run shares.
pub(crate) struct JobOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Recorded frames per second of simulated time.
    pub fps: f64,
    /// How FOLD patterns are folded.
    pub pattern: PatternRun,
    /// Report each step as it begins.
    pub verbose: bool,
    /// Which images to write.
    pub images: ImageOptions,
}

/// How a job ended.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Status {
    /// Folded; every output written.
    Done,
    /// Folded and written, but the images could not be rendered (no graphics adapter).
    NoImages,
    /// The input was bad; nothing written.
    BadInput,
    /// The simulation failed; the last good state written.
    Failed,
    /// Ctrl-C; the state so far written.
    Interrupted,
}

impl Status {
    /// The word in the summary table.
    pub fn word(self) -> &'static str {
        match self {
            Status::Done => "ok",
            Status::NoImages => "no images",
            Status::BadInput => "bad input",
            Status::Failed => "failed",
            Status::Interrupted => "interrupted",
        }
    }

    /// The exit status of a run that ended so.
    pub fn exit_code(self) -> u8 {
        match self {
            Status::Done => 0,
            Status::NoImages => EXIT_NO_IMAGES,
            Status::BadInput => EXIT_BAD_INPUT,
            Status::Failed => EXIT_FAILED,
            Status::Interrupted => EXIT_INTERRUPTED,
        }
    }
}

/// The result of one job, for the report and the summary table.
pub(crate) struct Outcome {
    /// The input file.
    pub input: PathBuf,
    /// How it ended.
    pub status: Status,
    /// The error, naming the file and step, when it did not succeed.
    pub error: Option<String>,
    /// Wall time, seconds.
    pub wall: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Simulated time reached, seconds.
    pub sim_time: f64,
    /// Total energy at the end (J), when it could be evaluated.
    pub energy: Option<f64>,
    /// Files written.
    pub written: Vec<PathBuf>,
}

/// The output file stem of an input: its file name without the extension.
pub(crate) fn stem_of(input: &Path) -> String {
    input
        .file_stem()
        .map_or_else(|| "fold".to_string(), |s| s.to_string_lossy().into_owned())
}

/// The simulated time a script asks for at most (settles may stop earlier), at time step
/// `dt`.
fn planned_time(steps: &[Step], dt: f64) -> f64 {
    steps
        .iter()
        .map(|s| match s {
            Step::Fold(f) => f.duration,
            Step::FoldAll(f) => f.duration,
            Step::FoldCreases(f) => f.duration,
            Step::FoldThrough(f) => f.duration,
            Step::Settle(s) => s.steps.map_or(s.duration, |n| n as f64 * dt),
            Step::Pin(_) | Step::Unpin(_) | Step::AddVertex(_) => 0.0,
        })
        .sum()
}

fn op_name(s: &Step) -> &'static str {
    match s {
        Step::Fold(_) => "fold",
        Step::FoldAll(_) => "fold-all",
        Step::FoldCreases(_) => "fold-creases",
        Step::FoldThrough(_) => "fold-through",
        Step::Pin(_) => "pin",
        Step::Unpin(_) => "unpin",
        Step::Settle(_) => "settle",
        Step::AddVertex(_) => "add-vertex",
    }
}

/// Keeps the first recording error.
fn keep(first: &mut Option<String>, r: Result<(), String>) {
    if let Err(e) = r {
        first.get_or_insert(e);
    }
}

/// Runs one input; `log` receives report lines (verbose step lines and errors go through
/// the outcome instead).
pub(crate) fn run_job(
    input: &Path,
    opts: &JobOptions,
    bar: &ProgressBar,
    log: &mut dyn FnMut(String),
) -> Outcome {
    let t0 = Instant::now();
    let mut outcome = Outcome {
        input: input.to_path_buf(),
        status: Status::Done,
        error: None,
        wall: 0.0,
        steps: 0,
        sim_time: 0.0,
        energy: None,
        written: Vec::new(),
    };
    let bad = |mut o: Outcome, msg: String, t0: Instant| {
        o.status = Status::BadInput;
        o.error = Some(msg);
        o.wall = t0.elapsed().as_secs_f64();
        o
    };
    let loaded = match super::load_input(input, Some(&opts.pattern)) {
        Ok(l) => l,
        Err(e) => return bad(outcome, e.message, t0),
    };
    let super::Loaded {
        name,
        text,
        script,
        view,
        mut sim,
    } = loaded;
    let stem = stem_of(input);
    if let Err(e) = std::fs::create_dir_all(&opts.out) {
        return bad(outcome, format!("{}: {e}", opts.out.display()), t0);
    }
    let mcap_path = opts.out.join(format!("{stem}.mcap"));
    let mut rec = match Recorder::create(&mcap_path, &text) {
        Ok(r) => r,
        Err(e) => return bad(outcome, e, t0),
    };
    let planned = planned_time(&script.steps, script.solver.dt);
    bar.set_length((planned * 1000.0).round().max(1.0) as u64);
    bar.set_prefix(stem.clone());
    let mut rec_err: Option<String> = None;
    keep(&mut rec_err, rec.topology(&sim, 0));
    keep(&mut rec_err, rec.frame(&sim, None));
    let mut imager = Imager::new(opts.images, &view, &opts.out, &stem, planned);
    imager.observe(&sim);
    let period = 1.0 / opts.fps;
    let mut next_frame = period;
    let mut vertices = sim.mesh().n_vertices();
    let mut steps = 0usize;
    let n_steps = script.steps.len();
    let result = apply(&script, &mut sim, |s, e| {
        match e {
            ScriptEvent::Stepped(d) => {
                steps += 1;
                let t = s.state().t;
                if t >= next_frame - 1e-9 * period {
                    keep(&mut rec_err, rec.frame(s, Some(d)));
                    while next_frame <= t + 1e-9 * period {
                        next_frame += period;
                    }
                }
                bar.set_position((t * 1000.0).round() as u64);
                imager.observe(s);
            }
            ScriptEvent::Surgery => {
                keep(&mut rec_err, rec.topology(s, vertices));
                vertices = s.mesh().n_vertices();
                if opts.verbose {
                    log(format!(
                        "{name}: cut: {} vertices, {} triangles",
                        s.mesh().n_vertices(),
                        s.mesh().n_faces()
                    ));
                }
            }
            ScriptEvent::Begin(k) => {
                let op = op_name(&script.steps[k]);
                bar.set_message(format!("step {}/{n_steps} {op}", k + 1));
                if opts.verbose {
                    log(format!(
                        "{name}: step {}/{n_steps} ({op}) at t = {:.3} s",
                        k + 1,
                        s.state().t
                    ));
                }
            }
        }
        // A recording that cannot be written (a full disk) ends the run too.
        if interrupt::requested() || rec_err.is_some() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    // The recording is finished whatever happened, so it stays a valid file.
    keep(&mut rec_err, rec.finish());
    if rec_err.is_none() {
        outcome.written.push(mcap_path.clone());
    }
    outcome.steps = steps;
    outcome.sim_time = sim.state().t;
    outcome.energy = sim.energy().ok().map(|e| e.total());
    // Whatever happened, the last good state is written.
    let obj = opts.out.join(format!("{stem}.obj"));
    let fold = opts.out.join(format!("{stem}.fold"));
    let mut write_errors: Vec<String> = rec_err
        .map(|e| format!("{}: {e}", mcap_path.display()))
        .into_iter()
        .collect();
    let written = [
        (obj.clone(), export::write_obj(&sim, &obj)),
        (fold.clone(), export::write_fold(&sim, &stem, &fold)),
    ];
    for (path, r) in written {
        match r {
            Ok(()) => outcome.written.push(path),
            Err(e) => write_errors.push(e),
        }
    }
    outcome.wall = t0.elapsed().as_secs_f64();
    if !write_errors.is_empty() {
        let stopped = match &result {
            Err(_) => format!(" (the run stopped at t = {:.4} s)", sim.state().t),
            Ok(()) => String::new(),
        };
        outcome.status = Status::Failed;
        outcome.error = Some(format!("{}{stopped}", write_errors.join("; ")));
        return outcome;
    }
    let (images, render_error) = imager.finish(&sim);
    outcome.written.extend(images);
    outcome.wall = t0.elapsed().as_secs_f64();
    if let Some(e) = render_error {
        outcome.status = Status::NoImages;
        outcome.error = Some(format!("{name}: cannot render images: {e}"));
    }
    if let Err((k, e)) = result {
        let interrupted = matches!(e, SimError::Interrupted);
        outcome.status = if interrupted {
            Status::Interrupted
        } else {
            Status::Failed
        };
        outcome.error = Some(format!(
            "{name}: step {}: {e} at t = {:.4} s (the state {} is in {})",
            k + 1,
            sim.state().t,
            if interrupted {
                "so far"
            } else {
                "before the failure"
            },
            obj.display()
        ));
    }
    outcome
}
