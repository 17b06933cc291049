//! Writing the recording.

use std::collections::BTreeMap;
use std::path::Path;

use fold_mesh::{Assignment, EdgeKind};
use prost::Message;
use shell_core::{Simulation, StepDiagnostics};

use super::messages as m;
use super::schema::descriptor_set;
use crate::files::Output;

/// Front and back colours of the paper, and the crease colours (RGBA, 0–1).
const FRONT: [f64; 4] = [0.85, 0.2, 0.2, 1.0];
const VALLEY: [f64; 4] = [0.1, 0.3, 0.9, 1.0];
const MOUNTAIN: [f64; 4] = [0.9, 0.5, 0.1, 1.0];

/// An open recording, written as `<name>.part` until [`Recorder::finish`] renames it. Each
/// frame is a finished chunk as soon as [`Recorder::frame`] returns.
pub struct Recorder {
    w: mcap::Writer<Output>,
    paper: u16,
    creases: u16,
    state: u16,
    topology: u16,
    edges: u16,
    diagnostics: u16,
    seq: u32,
    frame: u64,
}

fn color(c: [f64; 4]) -> Option<m::Color> {
    Some(m::Color {
        r: c[0],
        g: c[1],
        b: c[2],
        a: c[3],
    })
}

/// What went wrong, with the system's reason for an I/O error (a full disk, say).
fn reason(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => io.to_string(),
        e => e.to_string(),
    }
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

impl Recorder {
    /// Creates the part file of `path` and writes the schemas, channels and the metadata
    /// (`script` text, program version).
    ///
    /// # Errors
    /// The I/O or MCAP error, as text naming the path; no file is left then.
    pub fn create(path: &Path, script: &str) -> Result<Recorder, String> {
        let out = Output::create(path).map_err(|e| e.to_string())?;
        Recorder::new(out, script)
    }

    /// As [`Recorder::create`], into `out`.
    pub(crate) fn new(out: Output, script: &str) -> Result<Recorder, String> {
        let name = out.path().display().to_string();
        let err = |e: &mcap::McapError| format!("{name}: {}", reason(e));
        // One compression thread: the bytes do not depend on the machine.
        let mut w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_threads(0)
            .profile("")
            .create(out)
            .map_err(|e| err(&e))?;
        let fox = descriptor_set(true);
        let own = descriptor_set(false);
        let scene = w
            .add_schema("foxglove.SceneUpdate", "protobuf", &fox)
            .map_err(|e| err(&e))?;
        let s_state = w
            .add_schema("shellfold.State", "protobuf", &own)
            .map_err(|e| err(&e))?;
        let s_topo = w
            .add_schema("shellfold.Topology", "protobuf", &own)
            .map_err(|e| err(&e))?;
        let s_edges = w
            .add_schema("shellfold.Edges", "protobuf", &own)
            .map_err(|e| err(&e))?;
        let s_diag = w
            .add_schema("shellfold.Diagnostics", "protobuf", &own)
            .map_err(|e| err(&e))?;
        let none = BTreeMap::new();
        let mut ch = |schema: u16, topic: &str| w.add_channel(schema, topic, "protobuf", &none);
        let paper = ch(scene, "/viz/paper").map_err(|e| err(&e))?;
        let creases = ch(scene, "/viz/creases").map_err(|e| err(&e))?;
        let state = ch(s_state, "/sim/state").map_err(|e| err(&e))?;
        let topology = ch(s_topo, "/sim/topology").map_err(|e| err(&e))?;
        let edges = ch(s_edges, "/sim/edges").map_err(|e| err(&e))?;
        let diagnostics = ch(s_diag, "/sim/diagnostics").map_err(|e| err(&e))?;
        let mut meta = BTreeMap::new();
        meta.insert("script".to_string(), script.to_string());
        meta.insert(
            "program".to_string(),
            format!("shellfold {}", env!("CARGO_PKG_VERSION")),
        );
        w.write_metadata(&mcap::records::Metadata {
            name: "shellfold".into(),
            metadata: meta,
        })
        .map_err(|e| err(&e))?;
        Ok(Recorder {
            w,
            paper,
            creases,
            state,
            topology,
            edges,
            diagnostics,
            seq: 0,
            frame: 0,
        })
    }

    fn put(&mut self, channel: u16, t: f64, data: &[u8]) -> Result<(), String> {
        self.seq += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.seq,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        self.w
            .write_to_known_channel(&header, data)
            .map_err(|e| reason(&e))
    }

    /// `/sim/topology` for the current mesh; `first_new_vertex` marks what the last surgery
    /// added.
    ///
    /// # Errors
    /// The MCAP error.
    pub fn topology(&mut self, sim: &Simulation, first_new_vertex: usize) -> Result<(), String> {
        let mesh = sim.mesh();
        let msg = m::Topology {
            topology_version: sim.topology_version(),
            triangles: mesh
                .triangles()
                .iter()
                .flat_map(|t| t.map(|v| v.0))
                .collect(),
            edges: mesh
                .edges()
                .flat_map(|e| mesh.edge_vertices(e).map(|v| v.0))
                .collect(),
            edge_kinds: mesh
                .edges()
                .map(|e| crate::picture::kind_letter(mesh.edge_kind(e)))
                .collect(),
            material_coords: mesh.uvs().iter().flat_map(|p| [p[0], p[1]]).collect(),
            first_new_vertex: first_new_vertex as u32,
        };
        self.put(self.topology, sim.state().t, &msg.encode_to_vec())
    }

    /// One frame: the paper and creases for viewers, the state, edge angles and diagnostics,
    /// in a chunk of their own (with the topology recorded since the last frame), written
    /// through to the system.
    ///
    /// # Errors
    /// The MCAP error.
    pub fn frame(
        &mut self,
        sim: &Simulation,
        diag: Option<&StepDiagnostics>,
    ) -> Result<(), String> {
        let t = sim.state().t;
        let mesh = sim.mesh();
        let x = &sim.state().x;
        let p3 = |v: fold_mesh::VertexId| m::Point3 {
            x: x[v.idx()].x,
            y: x[v.idx()].y,
            z: x[v.idx()].z,
        };
        let identity = Some(m::Pose {
            position: Some(m::Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            }),
            orientation: Some(m::Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        });
        // Self-contained triangles (three points each) so any frame renders alone.
        let tris = m::TriangleListPrimitive {
            pose: identity.clone(),
            points: mesh.triangles().iter().flat_map(|t| t.map(p3)).collect(),
            color: color(FRONT),
            colors: Vec::new(),
            indices: Vec::new(),
        };
        let paper = m::SceneUpdate {
            entities: vec![m::SceneEntity {
                frame_id: "world".into(),
                id: "paper".into(),
                frame_locked: false,
                lines: Vec::new(),
                triangles: vec![tris],
            }],
        };
        self.put(self.paper, t, &paper.encode_to_vec())?;
        let mut points = Vec::new();
        let mut colors = Vec::new();
        for e in mesh.edges() {
            if let EdgeKind::Crease(c) = mesh.edge_kind(e) {
                let col = match c.assignment {
                    Assignment::Mountain => MOUNTAIN,
                    _ => VALLEY,
                };
                for v in mesh.edge_vertices(e) {
                    points.push(p3(v));
                    colors.push(color(col).expect("some"));
                }
            }
        }
        let lines = m::SceneUpdate {
            entities: vec![m::SceneEntity {
                frame_id: "world".into(),
                id: "creases".into(),
                frame_locked: false,
                lines: vec![m::LinePrimitive {
                    r#type: 2,
                    pose: identity,
                    thickness: 2.0,
                    scale_invariant: true,
                    points,
                    color: color(VALLEY),
                    colors,
                    indices: Vec::new(),
                }],
                triangles: Vec::new(),
            }],
        };
        self.put(self.creases, t, &lines.encode_to_vec())?;
        let state = m::State {
            frame: self.frame,
            time: t,
            topology_version: sim.topology_version(),
            positions: x.iter().flat_map(|p| [p.x, p.y, p.z]).collect(),
        };
        self.put(self.state, t, &state.encode_to_vec())?;
        let model = sim.model();
        let angles = model.angles(x);
        let edges = m::Edges {
            time: t,
            edge: model.hinges().iter().map(|h| h.edge.0).collect(),
            rest_angle: model.rest_angles().iter().map(|a| a.to_degrees()).collect(),
            angle: angles.iter().map(|a| a.to_degrees()).collect(),
        };
        self.put(self.edges, t, &edges.encode_to_vec())?;
        if let Some(d) = diag {
            let msg = m::Diagnostics {
                time: t,
                dt: d.dt,
                min_substep: d.min_substep,
                substeps: d.substeps as u32,
                rejected: d.rejected as u32,
                newton_iterations: d.newton_iterations as u32,
                line_search_steps: d.line_search_steps as u32,
                cg_iterations: d.cg_iterations as u32,
                factorizations: d.factorizations as u32,
                residual: d.residual,
                stretch: d.energy.stretch,
                bend: d.energy.bend,
                crease: d.energy.crease,
                gravity: d.energy.gravity,
                kinetic: d.kinetic,
                total: d.total_energy(),
                contact_pairs: d.contact_pairs as u32,
                contact_min_gap: d.contact_min_gap,
                contact_energy: d.contact_energy,
                contact_caps: d.contact_caps as u32,
            };
            self.put(self.diagnostics, t, &msg.encode_to_vec())?;
        }
        self.frame += 1;
        // The frame ends its chunk, handed to the system: a run killed later (kill -9, power
        // kept) leaves a file readable up to here. Chunk bounds follow frames, not the
        // clock, so a re-run still writes the same bytes.
        self.w.flush().map_err(|e| reason(&e))
    }

    /// Writes the summary and index, flushes the file to the disk and renames it from its
    /// part name onto its own: the file is complete and valid.
    ///
    /// # Errors
    /// The MCAP or I/O error (after any earlier failure to write, too); the part file is
    /// removed then.
    pub fn finish(mut self) -> Result<(), String> {
        self.w.finish().map_err(|e| reason(&e))?;
        self.w
            .into_inner()
            .commit()
            .map_err(|e| e.source.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::part_path;
    use crate::files::tests::{names, no_space, temp, FullAfter};

    fn sheet() -> (String, Simulation) {
        let text = "[paper]\nwidth = 0.1\nheight = 0.1\nmesh = { edge_length = 0.01 }\n";
        let script = shell_core::script::parse_script(text, "s.toml").unwrap();
        (
            text.to_string(),
            shell_core::script::build(&script).unwrap(),
        )
    }

    #[test]
    fn a_recording_is_a_part_file_until_finished() {
        let dir = temp("recording");
        let path = dir.join("s.mcap");
        let (text, sim) = sheet();
        let mut rec = Recorder::create(&path, &text).unwrap();
        rec.topology(&sim, 0).unwrap();
        rec.frame(&sim, None).unwrap();
        assert_eq!(names(&dir), ["s.mcap.part"]);
        rec.finish().unwrap();
        assert_eq!(names(&dir), ["s.mcap"]);
        let bytes = std::fs::read(&path).unwrap();
        assert!(mcap::Summary::read(&bytes).unwrap().is_some());
    }

    /// Records 50 frames of `sim` into `out`; returns the errors in order.
    fn record(out: Output, text: &str, sim: &Simulation) -> Vec<String> {
        let mut errors = Vec::new();
        match Recorder::new(out, text) {
            Err(e) => errors.push(e),
            Ok(mut rec) => {
                errors.extend(rec.topology(sim, 0).err());
                for _ in 0..50 {
                    errors.extend(rec.frame(sim, None).err());
                }
                errors.extend(rec.finish().err());
            }
        }
        errors
    }

    #[test]
    fn a_full_disk_is_reported_with_its_reason_and_leaves_no_recording() {
        let (text, sim) = sheet();
        let dir = temp("full");
        let path = dir.join("s.mcap");
        assert!(record(Output::create(&path).unwrap(), &text, &sim).is_empty());
        let size = std::fs::metadata(&path).unwrap().len() as usize;
        std::fs::remove_file(&path).unwrap();
        // Full before the header, among the frames, and at the last byte of the summary.
        for left in [0, size / 3, size - 1] {
            let out = Output::create_with(&path, FullAfter::wrap(left)).unwrap();
            let errors = record(out, &text, &sim);
            let first = errors.first().unwrap_or_else(|| panic!("{left}: no error"));
            assert!(first.ends_with(&no_space()), "{left} of {size}: {first}");
            assert!(names(&dir).is_empty(), "{left}: {:?}", names(&dir));
        }
    }

    /// The `/sim/state` frame numbers a reader gets out of `bytes`, reading until the first
    /// error (where a cut-off file ends).
    fn frames_read(bytes: &[u8]) -> Vec<u64> {
        let Ok(stream) = mcap::MessageStream::new(bytes) else {
            return Vec::new();
        };
        stream
            .map_while(Result::ok)
            .filter(|m| m.channel.topic == "/sim/state")
            .map(|m| m::State::decode(&*m.data).unwrap().frame)
            .collect()
    }

    #[test]
    fn a_recording_cut_anywhere_gives_every_frame_written_before_the_cut() {
        let (text, sim) = sheet();
        let dir = temp("cut");
        let path = dir.join("s.mcap");
        let mut rec = Recorder::create(&path, &text).unwrap();
        rec.topology(&sim, 0).unwrap();
        // Where the part file ends after each frame: what a kill then leaves.
        let mut ends = Vec::new();
        for _ in 0..6 {
            rec.frame(&sim, None).unwrap();
            ends.push(std::fs::metadata(part_path(&path)).unwrap().len() as usize);
        }
        rec.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(frames_read(&bytes), [0, 1, 2, 3, 4, 5]);
        // One chunk a frame (after the schemas' chunk), each on the system once its frame is
        // recorded.
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let chunk_ends: Vec<usize> = summary
            .chunk_indexes
            .iter()
            .filter(|c| !c.message_index_offsets.is_empty())
            .map(|c| (c.chunk_start_offset + c.chunk_length) as usize)
            .collect();
        assert_eq!(chunk_ends.len(), ends.len());
        for (k, (&c, &e)) in chunk_ends.iter().zip(&ends).enumerate() {
            assert!(c <= e, "frame {k}: chunk ends at {c}, the file at {e}");
        }
        // Cut at every 37th byte from the end of the first chunk on, and around each chunk's
        // end: every frame of a whole chunk is read.
        let cuts = (chunk_ends[0]..bytes.len())
            .step_by(37)
            .chain(chunk_ends.iter().flat_map(|&e| [e - 1, e, e + 1]));
        for cut in cuts {
            let whole = chunk_ends.iter().filter(|&&e| e <= cut).count() as u64;
            let want: Vec<u64> = (0..whole).collect();
            assert_eq!(
                frames_read(&bytes[..cut]),
                want,
                "cut at {cut} of {}",
                bytes.len()
            );
        }
    }
}
