//! `shellfold view [INPUT]`: the interactive window on a fold script, a crease pattern
//! (FOLD or SVG), a recording (MCAP, played back) or a blank sheet.

use std::io::Write;
use std::path::{Path, PathBuf};

use shell_core::script::{build, load_input, parse_script, PatternRun, Script};
use shell_core::SimError;

use crate::record::Recorded;
use crate::view::{read_view, ViewSpec};
use crate::window::app::{self, Options};
use crate::window::playback::Playback;
use crate::window::replay::{Replay, DEFAULT_SIZE};
use crate::window::session::{FreshSheet, Session};
use crate::window::source::Source;
use crate::window::trackball::Trackball;
use crate::window::ui::View;
use crate::CliError;

/// Arguments of `view`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A fold script, a crease pattern (.fold, .svg) or a recording (.mcap); none: a blank
    /// sheet of `--width` × `--height`.
    pub input: Option<PathBuf>,
    /// Blank sheet: width in metres.
    #[arg(long, default_value_t = 0.15)]
    pub width: f64,
    /// Blank sheet: height in metres.
    #[arg(long, default_value_t = 0.15)]
    pub height: f64,
    /// Blank sheet: the material preset (as `[paper] material` in scripts).
    #[arg(long, default_value = "kami")]
    pub material: String,
    /// Where Save writes the script; it is also written there when the window closes.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Write the final state as FOLD (crease pattern and folded frame) when the window closes.
    #[arg(long, value_name = "FILE.fold")]
    pub export: Option<PathBuf>,
    /// Record the session as MCAP when the window closes: its script run as `shellfold run`
    /// runs it, so the recording is the one `run` would write, frame for frame.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Replay timed input events from this file instead of a person's (see docs).
    #[arg(long, value_name = "EVENTS.toml")]
    pub replay: Option<PathBuf>,
    /// Write frame times and the fold latency to this file (JSON) when the window closes,
    /// and print them.
    #[arg(long, value_name = "FILE.json")]
    pub stats: Option<PathBuf>,
}

fn blank_script(args: &Args) -> Result<Script, CliError> {
    let text = format!(
        "[paper]\nwidth = {:?}\nheight = {:?}\nmaterial = {:?}\n",
        args.width, args.height, args.material
    );
    parse_script(&text, "the blank sheet (--width, --height, --material)")
        .map_err(|e| CliError::bad_input(e.to_string()))
}

fn script_session(script: Script) -> Result<Session, CliError> {
    let base = script.clone();
    let fresh: FreshSheet = Box::new(move || build(&base));
    Session::new(script, fresh).map_err(|e| CliError::bad_input(e.to_string()))
}

fn pattern_session(path: &Path) -> Result<Session, CliError> {
    let input = load_input(path, &PatternRun::default()).map_err(CliError::bad_input)?;
    let path = path.to_path_buf();
    let fresh: FreshSheet = Box::new(move || {
        load_input(&path, &PatternRun::default())
            .map(|i| i.sim)
            .map_err(SimError::Invalid)
    });
    Session::new(input.script, fresh).map_err(|e| CliError::bad_input(e.to_string()))
}

/// The content and the look of the window for `args`.
fn open(args: &Args) -> Result<(Source, ViewSpec, String), CliError> {
    let Some(path) = &args.input else {
        let s = script_session(blank_script(args)?)?;
        return Ok((
            Source::Idle(Box::new(s)),
            ViewSpec::default(),
            "blank sheet".into(),
        ));
    };
    let name = path.display().to_string();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.as_deref() == Some("mcap") {
        if args.save.is_some() || args.record.is_some() || args.export.is_some() {
            return Err(CliError::bad_input(format!(
                "{name}: --save, --record and --export are for folding sessions, not for playing a recording"
            )));
        }
        let rec = Recorded::read(path).map_err(CliError::bad_input)?;
        let view = rec.view.clone();
        return Ok((Source::Playback(Playback::new(rec)), view, name));
    }
    if shell_core::script::is_pattern(path) {
        if args.save.is_some() || args.record.is_some() {
            return Err(CliError::bad_input(format!(
                "{name}: --save, --record: a crease pattern's session cannot be saved as a fold \
                 script (scripts describe rectangular sheets); open a script or a blank sheet"
            )));
        }
        let s = pattern_session(path)?;
        return Ok((Source::Idle(Box::new(s)), ViewSpec::default(), name));
    }
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    let script = parse_script(&text, &name).map_err(|e| CliError::bad_input(e.to_string()))?;
    let json = name.to_ascii_lowercase().ends_with(".json");
    let view = read_view(&script.view, &text, &name, json).map_err(CliError::bad_input)?;
    let s = script_session(script)?;
    Ok((Source::Idle(Box::new(s)), view, name))
}

/// Runs `view`: returns when the window closes.
///
/// # Errors
/// Bad input for an unreadable input or replay file; [`crate::EXIT_NO_IMAGES`] without a
/// display or adapter.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<u8, CliError> {
    let replay = args
        .replay
        .as_deref()
        .map(Replay::read)
        .transpose()
        .map_err(CliError::bad_input)?;
    if let Some(r) = &args.record {
        if r.extension()
            .is_none_or(|e| !e.eq_ignore_ascii_case("mcap"))
        {
            return Err(CliError::bad_input(format!(
                "--record {}: the recording's name must end in .mcap",
                r.display()
            )));
        }
    }
    let (source, spec, name) = open(args)?;
    let record_dir = args.record.as_ref().map(|r| r.with_extension("mcap.view"));
    let size = replay.as_ref().and_then(|r| r.size).unwrap_or(DEFAULT_SIZE);
    let snap = source.published().snapshot;
    let trackball = Trackball::around(spec.camera(), snap.frame.positions(), size);
    let opts = Options {
        title: format!("shellfold view — {name}"),
        style: spec.style(),
        view: View::new(trackball),
        replay,
        save: args.save.clone(),
        export: args.export.clone(),
        stats: args.stats.clone(),
        script_copy: record_dir.as_ref().map(|d| d.join("session.toml")),
    };
    if let Some(d) = &record_dir {
        std::fs::create_dir_all(d)
            .map_err(|e| CliError::bad_input(format!("{}: {e}", d.display())))?;
    }
    let code = app::run(source, opts)?;
    if let (Some(rec), Some(dir)) = (&args.record, &record_dir) {
        record(rec, dir)?;
        let _ = writeln!(out, "wrote {}", rec.display());
    }
    if let Some(p) = &args.save {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    if let Some(p) = &args.export {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    Ok(code)
}

/// Records the session saved in `dir/session.toml` to `rec`, as `shellfold run` would, and
/// removes `dir`.
fn record(rec: &Path, dir: &Path) -> Result<(), CliError> {
    let script = dir.join("session.toml");
    let (mut sink, mut err) = (Vec::new(), Vec::new());
    let args = [
        "shellfold".as_ref(),
        "run".as_ref(),
        script.as_os_str(),
        "--out".as_ref(),
        dir.as_os_str(),
        "--quiet".as_ref(),
        "--no-png".as_ref(),
    ];
    let code = crate::run(args, &mut sink, &mut err);
    let made = dir.join("session.mcap");
    let moved = std::fs::rename(&made, rec);
    let _ = std::fs::remove_dir_all(dir);
    if code != 0 {
        return Err(CliError {
            message: format!(
                "--record {}: running the session failed: {}",
                rec.display(),
                String::from_utf8_lossy(&err).trim()
            ),
            status: code,
        });
    }
    moved.map_err(|e| CliError {
        message: format!("--record {}: {e}", rec.display()),
        status: crate::EXIT_FAILED,
    })
}
