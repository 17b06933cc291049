//! `shellfold run SCRIPT --out DIR`: fold a script, record it to `DIR/<name>.mcap` and write
//! its final state as `DIR/<name>.obj` and `DIR/<name>.fold`. (PNG images come with the
//! renderer.)

use std::io::Write;
use std::path::PathBuf;

use shell_core::script::{apply, ScriptEvent};

use crate::record::Recorder;
use crate::{export, CliError, EXIT_FAILED};

/// Arguments of `run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A fold script (.toml, or .json).
    pub script: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Recorded frames per second of simulated time.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
}

/// Runs `run`.
///
/// # Errors
/// [`CliError`] with status 2 for a bad script (nothing is written), 1 when the simulation
/// fails (the last good state is written, and the error names the step).
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let super::Loaded {
        name,
        text,
        script,
        mut sim,
    } = super::load_script(&args.script)?;
    let stem = args
        .script
        .file_stem()
        .map_or_else(|| "fold".to_string(), |s| s.to_string_lossy().into_owned());
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::bad_input(format!("{}: {e}", args.out.display())))?;
    if !(args.fps.is_finite() && args.fps > 0.0) {
        return Err(CliError::bad_input(format!(
            "--fps {} must be positive",
            args.fps
        )));
    }
    let mcap_path = args.out.join(format!("{stem}.mcap"));
    let mut rec = Recorder::create(&mcap_path, &text).map_err(CliError::bad_input)?;
    let mut rec_err: Option<String> = None;
    let mut keep = |r: Result<(), String>| {
        if let Err(e) = r {
            rec_err.get_or_insert(e);
        }
    };
    keep(rec.topology(&sim, 0));
    keep(rec.frame(&sim, None));
    let t0 = std::time::Instant::now();
    let mut steps = 0usize;
    let period = 1.0 / args.fps;
    let mut next_frame = period;
    let mut vertices = sim.mesh().n_vertices();
    let result = apply(&script, &mut sim, |s, e| match e {
        ScriptEvent::Stepped(d) => {
            steps += 1;
            if s.state().t >= next_frame - 1e-9 * period {
                keep(rec.frame(s, Some(d)));
                while next_frame <= s.state().t + 1e-9 * period {
                    next_frame += period;
                }
            }
        }
        ScriptEvent::Surgery => {
            keep(rec.topology(s, vertices));
            vertices = s.mesh().n_vertices();
        }
        ScriptEvent::Begin(_) => {}
    });
    // The recording is finished whatever happened, so it stays a valid file.
    keep(rec.finish());
    if let Some(e) = rec_err {
        return Err(CliError::bad_input(format!("{}: {e}", mcap_path.display())));
    }
    // Whatever happened, the last good state is written.
    let obj = args.out.join(format!("{stem}.obj"));
    let fold = args.out.join(format!("{stem}.fold"));
    export::write_obj(&sim, &obj).map_err(CliError::bad_input)?;
    export::write_fold(&sim, &stem, &fold).map_err(CliError::bad_input)?;
    if let Err((k, e)) = result {
        return Err(CliError {
            message: format!(
                "{name}: step {}: {e} (the state before the failure is in {})",
                k + 1,
                obj.display()
            ),
            status: EXIT_FAILED,
        });
    }
    if !args.quiet {
        let energy = sim.energy().map(|e| e.total()).unwrap_or(f64::NAN);
        writeln!(
            out,
            "{name}: {steps} steps, t = {:.3} s, final energy {energy:.4e} J, {:.2} s wall\n  wrote {}, {} and {}",
            sim.state().t,
            t0.elapsed().as_secs_f64(),
            mcap_path.display(),
            obj.display(),
            fold.display()
        )
        .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))?;
    }
    Ok(())
}
