//! Several inputs of `shellfold run` at once: expand directories, run the jobs on a pool of
//! threads, report as they finish and end with a summary table.

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::job::{run_job, stem_of, JobOptions, Outcome};
use crate::CliError;

/// The inputs named on the command line, directories expanded to their scripts and crease
/// patterns (`*.toml`, `*.json`, `*.fold`, `*.svg`, sorted by name, not recursive).
///
/// # Errors
/// Bad input for a missing path, an empty directory or two inputs that would write the same
/// output files.
pub(crate) fn expand(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut out = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let rd = std::fs::read_dir(p)
                .map_err(|e| CliError::bad_input(format!("{}: {e}", p.display())))?;
            let mut found: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.is_file()
                        && f.extension().is_some_and(|x| {
                            ["toml", "json", "fold", "svg"]
                                .iter()
                                .any(|k| x.eq_ignore_ascii_case(k))
                        })
                })
                .collect();
            if found.is_empty() {
                return Err(CliError::bad_input(format!(
                    "{}: no fold scripts (.toml, .json) or crease patterns (.fold, .svg) in this directory",
                    p.display()
                )));
            }
            found.sort();
            out.extend(found);
        } else if p.exists() {
            out.push(p.clone());
        } else {
            return Err(CliError::bad_input(format!(
                "{}: no such file or directory",
                p.display()
            )));
        }
    }
    let mut seen: HashMap<String, &Path> = HashMap::new();
    for p in &out {
        if let Some(first) = seen.insert(stem_of(p), p) {
            return Err(CliError::bad_input(format!(
                "{} and {} would write the same output files ({}.*); rename one or run them into different --out directories",
                first.display(),
                p.display(),
                stem_of(p)
            )));
        }
    }
    Ok(out)
}

/// A progress bar per job on stderr when it is a terminal (and not `quiet`); hidden bars
/// otherwise.
fn bars(n: usize, quiet: bool) -> (MultiProgress, Vec<ProgressBar>) {
    let target = if !quiet && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let multi = MultiProgress::with_draw_target(target);
    let style = ProgressStyle::with_template(
        "{prefix:>16.bold} [{bar:30}] {pos:>6}/{len:6} ms simulated  {msg}  {elapsed}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    let v = (0..n)
        .map(|_| {
            let b = multi.add(ProgressBar::new(1));
            b.set_style(style.clone());
            b
        })
        .collect();
    (multi, v)
}

/// Runs every input on `jobs` threads. Lines from the jobs (reports, verbose steps, errors)
/// reach `out` and `err` as they come; outcomes come back in input order.
pub(crate) fn run_all(
    inputs: &[PathBuf],
    opts: &JobOptions,
    jobs: usize,
    quiet: bool,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Vec<Outcome> {
    enum Msg {
        Line(String),
        Done(usize, Outcome),
    }
    let (multi, bars) = bars(inputs.len(), quiet);
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<Msg>();
    let mut outcomes: Vec<Option<Outcome>> = (0..inputs.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, inputs.len().max(1)) {
            let tx = tx.clone();
            let (next, bars) = (&next, &bars);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= inputs.len() {
                    break;
                }
                let mut log = |l: String| {
                    let _ = tx.send(Msg::Line(l));
                };
                let o = run_job(&inputs[i], opts, &bars[i], &mut log);
                bars[i].finish_and_clear();
                let _ = tx.send(Msg::Done(i, o));
            });
        }
        drop(tx);
        for m in rx {
            match m {
                Msg::Line(l) => {
                    let _ = multi.suspend(|| writeln!(out, "{l}"));
                }
                Msg::Done(i, o) => {
                    let _ = multi.suspend(|| report(&o, quiet, out, err));
                    outcomes[i] = Some(o);
                }
            }
        }
    });
    outcomes.into_iter().flatten().collect()
}

/// A finished job's lines: the error on `err`; unless `quiet`, what was written on `out`.
fn report(
    o: &Outcome,
    quiet: bool,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> std::io::Result<()> {
    if let Some(e) = &o.error {
        writeln!(err, "error: {e}")?;
    }
    if quiet || o.written.is_empty() {
        return Ok(());
    }
    let energy = o.energy.map_or("-".to_string(), |e| format!("{e:.4e} J"));
    writeln!(
        out,
        "{}: {}, {} steps, t = {:.3} s, final energy {energy}, {:.2} s wall",
        o.input.display(),
        o.status.word(),
        o.steps,
        o.sim_time,
        o.wall
    )?;
    let files: Vec<String> = o.written.iter().map(|p| p.display().to_string()).collect();
    writeln!(out, "  wrote {}", files.join(", "))
}

/// The summary table of a batch.
pub(crate) fn summary(outcomes: &[Outcome], out: &mut dyn Write) -> std::io::Result<()> {
    let width = outcomes
        .iter()
        .map(|o| o.input.display().to_string().chars().count())
        .max()
        .unwrap_or(6)
        .max(6);
    writeln!(
        out,
        "\n{:<width$}  {:<11}  {:>8}  {:>7}  {:>12}",
        "script", "status", "wall s", "steps", "energy J"
    )?;
    for o in outcomes {
        let energy = o.energy.map_or("-".to_string(), |e| format!("{e:.4e}"));
        writeln!(
            out,
            "{:<width$}  {:<11}  {:>8.2}  {:>7}  {:>12}",
            o.input.display().to_string(),
            o.status.word(),
            o.wall,
            o.steps,
            energy
        )?;
    }
    let failed = outcomes
        .iter()
        .filter(|o| !matches!(o.status, super::job::Status::Done))
        .count();
    writeln!(
        out,
        "{} of {} succeeded{}",
        outcomes.len() - failed,
        outcomes.len(),
        if failed > 0 {
            format!(", {failed} did not")
        } else {
            String::new()
        }
    )
}
