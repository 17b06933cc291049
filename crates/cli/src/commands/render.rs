//! `shellfold render FILE.mcap --at TIME --out FILE.png`: a frame of a recording as an
//! image — the last recorded state at or before `TIME` with the topology it was recorded
//! with, in the look of the script's `[view]` (recorded as metadata).

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use prost::Message as _;
use shell_core::script::parse_script;

use crate::picture::Frame;
use crate::record::messages::{State, Topology};
use crate::render::{save_png, Renderer};
use crate::view::{read_view, ViewSpec};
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

/// The state to draw and its topology, read from a recording.
struct Picked {
    state: State,
    topology: Topology,
    view: ViewSpec,
}

/// The look a recording's script asks for. A FOLD input records the pattern, not a
/// script: the default look then.
///
/// # Errors
/// A recorded script whose `[view]` is bad, naming the recording.
fn recorded_view(text: &str, recording: &str) -> Result<ViewSpec, String> {
    // A JSON script is an object; TOML cannot start with a brace.
    let json = text.trim_start().starts_with('{');
    let file = format!("{recording} (recorded script)");
    let parse_as = if json {
        "<recorded script>.json"
    } else {
        "<recorded script>"
    };
    match parse_script(text, parse_as) {
        Ok(script) => read_view(&script.view, text, &file, json),
        Err(_) => Ok(ViewSpec::default()),
    }
}

fn pick(path: &Path, at: f64) -> Result<Picked, String> {
    let name = path.display();
    let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
    let mut view = ViewSpec::default();
    for r in mcap::read::LinearReader::new(&bytes).map_err(|e| format!("{name}: {e}"))? {
        if let Ok(mcap::records::Record::Metadata(m)) = r {
            if let Some(s) = m.metadata.get("script") {
                view = recorded_view(s, &name.to_string())?;
            }
        }
    }
    let mut topologies: HashMap<u64, Topology> = HashMap::new();
    let mut best: Option<State> = None;
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| format!("{name}: {e}"))?;
    for m in stream {
        let m = m.map_err(|e| format!("{name}: {e}"))?;
        match m.channel.topic.as_str() {
            "/sim/topology" => {
                let t = Topology::decode(&*m.data)
                    .map_err(|e| format!("{name}: /sim/topology: {e}"))?;
                topologies.insert(t.topology_version, t);
            }
            "/sim/state" => {
                let s = State::decode(&*m.data).map_err(|e| format!("{name}: /sim/state: {e}"))?;
                let better = best
                    .as_ref()
                    .is_none_or(|b| s.time <= at + 1e-9 && s.time >= b.time);
                if better {
                    best = Some(s);
                }
            }
            _ => {}
        }
    }
    let state =
        best.ok_or_else(|| format!("{name}: no /sim/state messages: not a shellfold recording"))?;
    let topology = topologies.remove(&state.topology_version).ok_or_else(|| {
        format!(
            "{name}: the frame at t = {} s uses topology {}, which the recording lacks",
            state.time, state.topology_version
        )
    })?;
    Ok(Picked {
        state,
        topology,
        view,
    })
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
    let p = pick(&args.recording, at).map_err(CliError::bad_input)?;
    let t = &p.topology;
    let n = p.state.positions.len() / 3;
    let edges: Vec<[u32; 2]> = t.edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect();
    let kinds: Vec<char> = t.edge_kinds.chars().collect();
    let triangles: Vec<[u32; 3]> = t
        .triangles
        .chunks_exact(3)
        .map(|v| [v[0], v[1], v[2]])
        .collect();
    if triangles.iter().flatten().any(|&v| v as usize >= n) || edges.len() != kinds.len() {
        return Err(CliError::bad_input(format!(
            "{}: topology {} does not match its state ({n} positions)",
            args.recording.display(),
            t.topology_version
        )));
    }
    let positions = p
        .state
        .positions
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let frame = Frame::from_parts(positions, triangles, &edges, &kinds);
    let failed = |e: crate::render::RenderError| CliError {
        message: format!("{}: {e}", args.out.display()),
        status: EXIT_NO_IMAGES,
    };
    let mut r = Renderer::new().map_err(failed)?;
    let img = r
        .render(&frame.scene(), &p.view.style(), &p.view.camera())
        .map_err(failed)?;
    save_png(&img, &args.out).map_err(failed)?;
    writeln!(
        out,
        "wrote {}: frame {} at t = {:.4} s",
        args.out.display(),
        p.state.frame,
        p.state.time
    )
    .map_err(|e| CliError::bad_input(format!("cannot write the report: {e}")))
}
