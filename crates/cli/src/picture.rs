//! From the simulation (or a recording) to the renderer's plain data: a folded frame, or a
//! flat crease-pattern diagram. One builder serves both sources: triangles, edges and edge
//! kinds as letters (`B` boundary, `P` plain, `M`/`V`/`F`/`U` creases), as `/sim/topology`
//! records them.

use fold_mesh::{EdgeKind, Mesh};
use shell_core::Simulation;

use crate::render::{Diagram, DiagramLine, Line, LineKind, Scene};

/// The letter of an edge kind, as recorded in `/sim/topology`.
pub fn kind_letter(k: EdgeKind) -> char {
    match k {
        EdgeKind::Boundary => 'B',
        EdgeKind::Plain => 'P',
        EdgeKind::Crease(c) => c.assignment.letter(),
    }
}

fn line_kind(letter: char) -> Option<LineKind> {
    match letter {
        'M' => Some(LineKind::Mountain),
        'V' => Some(LineKind::Valley),
        'F' | 'U' => Some(LineKind::Flat),
        _ => None,
    }
}

/// One folded frame, owned; [`Frame::scene`] lends it to the renderer.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<Line>,
    sharp: Vec<[u32; 2]>,
    outline: Vec<[u32; 2]>,
}

impl Frame {
    /// A frame from positions, triangles, edges and their kind letters.
    pub fn from_parts(
        positions: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        edges: &[[u32; 2]],
        kinds: &[char],
    ) -> Frame {
        let mut f = Frame {
            positions,
            triangles,
            ..Frame::default()
        };
        for (e, &k) in edges.iter().zip(kinds) {
            if k == 'B' {
                f.outline.push(*e);
            } else if let Some(kind) = line_kind(k) {
                f.sharp.push(*e);
                let (a, b) = (e[0] as usize, e[1] as usize);
                if a < f.positions.len() && b < f.positions.len() {
                    f.lines.push(Line {
                        a: f.positions[a],
                        b: f.positions[b],
                        kind,
                    });
                }
            }
        }
        f
    }

    /// The current state of a simulation.
    pub fn of_simulation(sim: &Simulation) -> Frame {
        let mesh = sim.mesh();
        let (edges, kinds) = edges_and_kinds(mesh);
        Frame::from_parts(
            sim.state().x.iter().map(|p| [p.x, p.y, p.z]).collect(),
            triangles(mesh),
            &edges,
            &kinds,
        )
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Triangles (vertex indices).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The renderer's view of the frame.
    pub fn scene(&self) -> Scene<'_> {
        Scene {
            positions: &self.positions,
            triangles: &self.triangles,
            lines: &self.lines,
            sharp: &self.sharp,
            outline: &self.outline,
        }
    }
}

fn triangles(mesh: &Mesh) -> Vec<[u32; 3]> {
    mesh.triangles().iter().map(|t| t.map(|v| v.0)).collect()
}

fn edges_and_kinds(mesh: &Mesh) -> (Vec<[u32; 2]>, Vec<char>) {
    mesh.edges()
        .map(|e| {
            (
                mesh.edge_vertices(e).map(|v| v.0),
                kind_letter(mesh.edge_kind(e)),
            )
        })
        .unzip()
}

/// A flat crease-pattern diagram of a mesh, owned; [`FlatPattern::diagram`] lends it.
#[derive(Clone, Debug, Default)]
pub struct FlatPattern {
    uv: Vec<[f64; 2]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<DiagramLine>,
    outline: Vec<[u32; 2]>,
}

impl FlatPattern {
    /// The flat sheet of `mesh` with its creases.
    pub fn of_mesh(mesh: &Mesh) -> FlatPattern {
        let uv = mesh.uvs().to_vec();
        let (edges, kinds) = edges_and_kinds(mesh);
        let mut p = FlatPattern {
            triangles: triangles(mesh),
            ..FlatPattern::default()
        };
        for (e, k) in edges.iter().zip(kinds) {
            if k == 'B' {
                p.outline.push(*e);
            } else if let Some(kind) = line_kind(k) {
                p.lines.push(DiagramLine {
                    a: uv[e[0] as usize],
                    b: uv[e[1] as usize],
                    kind,
                });
            }
        }
        p.uv = uv;
        p
    }

    /// The renderer's view of the pattern.
    pub fn diagram(&self) -> Diagram<'_> {
        Diagram {
            uv: &self.uv,
            triangles: &self.triangles,
            lines: &self.lines,
            outline: &self.outline,
        }
    }
}
