//! `shellfold run SCRIPT --out DIR`: fold a script and write its final state as
//! `DIR/<name>.obj` and `DIR/<name>.fold`. (The MCAP recording and PNG images come with the
//! recording and rendering work.)

use std::io::Write;
use std::path::PathBuf;

use shell_core::script::{apply, ScriptEvent};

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
}

/// Runs `run`.
///
/// # Errors
/// [`CliError`] with status 2 for a bad script (nothing is written), 1 when the simulation
/// fails (the last good state is written, and the error names the step).
pub fn run(args: &Args, out: &mut dyn Write) -> Result<(), CliError> {
    let (name, script, mut sim) = super::load_script(&args.script)?;
    let stem = args
        .script
        .file_stem()
        .map_or_else(|| "fold".to_string(), |s| s.to_string_lossy().into_owned());
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::bad_input(format!("{}: {e}", args.out.display())))?;
    let t0 = std::time::Instant::now();
    let mut steps = 0usize;
    let result = apply(&script, &mut sim, |_, e| {
        if let ScriptEvent::Stepped(_) = e {
            steps += 1;
        }
    });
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
            "{name}: {steps} steps, t = {:.3} s, final energy {energy:.4e} J, {:.2} s wall\n  wrote {} and {}",
            sim.state().t,
            t0.elapsed().as_secs_f64(),
            obj.display(),
            fold.display()
        )
        .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))?;
    }
    Ok(())
}
