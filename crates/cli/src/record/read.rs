//! Reading a recording back: every `/sim/state` frame with the `/sim/topology` it was
//! recorded with, and the script's `[view]` from the metadata.

use std::collections::HashMap;
use std::path::Path;

use prost::Message as _;
use shell_core::script::parse_script;

use super::messages::{State, Topology};
use crate::picture::Frame;
use crate::view::{read_view, ViewSpec};

/// A recording in memory.
#[derive(Debug, Clone)]
pub struct Recorded {
    /// The frames in recorded order.
    pub states: Vec<State>,
    /// Every topology, by version.
    pub topologies: HashMap<u64, Topology>,
    /// The recorded script's `[view]` (the default when it has none).
    pub view: ViewSpec,
}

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

/// A frame ready to draw: the picture, each vertex's material point, its time.
#[derive(Debug, Clone)]
pub struct RecordedFrame {
    /// What is drawn.
    pub frame: Frame,
    /// Each vertex's point on the flat sheet.
    pub uv: Vec<[f64; 2]>,
    /// Simulated time.
    pub time: f64,
    /// Its topology version.
    pub topology: u64,
}

impl Recorded {
    /// Reads `path`.
    ///
    /// # Errors
    /// A message naming the file: unreadable, not MCAP, or without shellfold states.
    pub fn read(path: &Path) -> Result<Recorded, String> {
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
        let mut topologies = HashMap::new();
        let mut states = Vec::new();
        let stream = mcap::MessageStream::new(&bytes).map_err(|e| format!("{name}: {e}"))?;
        for m in stream {
            let m = m.map_err(|e| format!("{name}: {e}"))?;
            match m.channel.topic.as_str() {
                "/sim/topology" => {
                    let t = Topology::decode(&*m.data)
                        .map_err(|e| format!("{name}: /sim/topology: {e}"))?;
                    topologies.insert(t.topology_version, t);
                }
                "/sim/state" => states
                    .push(State::decode(&*m.data).map_err(|e| format!("{name}: /sim/state: {e}"))?),
                _ => {}
            }
        }
        if states.is_empty() {
            return Err(format!(
                "{name}: no /sim/state messages: not a shellfold recording"
            ));
        }
        Ok(Recorded {
            states,
            topologies,
            view,
        })
    }

    /// The index of the last frame at or before `time` (the first frame before them all).
    pub fn index_at(&self, time: f64) -> usize {
        let mut best = 0;
        for (k, s) in self.states.iter().enumerate() {
            if s.time <= time + 1e-9 && s.time >= self.states[best].time {
                best = k;
            }
        }
        best
    }

    /// Frame `k` with its topology.
    ///
    /// # Errors
    /// A message when its topology is missing or does not match its positions.
    pub fn frame(&self, k: usize) -> Result<RecordedFrame, String> {
        let state = self.states.get(k).ok_or_else(|| format!("no frame {k}"))?;
        let t = self
            .topologies
            .get(&state.topology_version)
            .ok_or_else(|| {
                format!(
                    "the frame at t = {} s uses topology {}, which the recording lacks",
                    state.time, state.topology_version
                )
            })?;
        let n = state.positions.len() / 3;
        let edges: Vec<[u32; 2]> = t.edges.chunks_exact(2).map(|e| [e[0], e[1]]).collect();
        let kinds: Vec<char> = t.edge_kinds.chars().collect();
        let triangles: Vec<[u32; 3]> = t
            .triangles
            .chunks_exact(3)
            .map(|v| [v[0], v[1], v[2]])
            .collect();
        let uv: Vec<[f64; 2]> = t
            .material_coords
            .chunks_exact(2)
            .map(|c| [c[0], c[1]])
            .collect();
        if triangles.iter().flatten().any(|&v| v as usize >= n) || edges.len() != kinds.len() {
            return Err(format!(
                "topology {} does not match its state ({n} positions)",
                t.topology_version
            ));
        }
        let positions = state
            .positions
            .chunks_exact(3)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        Ok(RecordedFrame {
            frame: Frame::from_parts(positions, triangles, &edges, &kinds),
            uv: if uv.len() == n { uv } else { vec![[0.0; 2]; n] },
            time: state.time,
            topology: state.topology_version,
        })
    }
}
