//! What the window draws and picks on: a copy of the session's state after a step, owned, so
//! the worker can go on while the window draws.

use crate::picture::Frame;

use super::session::Session;

/// The sheet and the session's state at one moment.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// The folded sheet as drawn.
    pub frame: Frame,
    /// Each vertex's point on the flat sheet.
    pub uv: Vec<[f64; 2]>,
    /// The pinned vertices.
    pub pinned: Vec<u32>,
    /// The sheet's outline on the flat sheet: boundary edges as point pairs.
    pub outline_uv: Vec<[[f64; 2]; 2]>,
    /// Simulated time, seconds.
    pub time: f64,
    /// The last step's Newton iterations.
    pub newton: usize,
    /// Total energy after the last step, joules.
    pub energy: f64,
    /// Contact pairs within reach after the last step.
    pub contacts: usize,
    /// Script steps given and not finished.
    pub queued: usize,
    /// Whether a fold can be undone.
    pub can_undo: bool,
    /// The mesh's topology version (changes with every cut).
    pub topology: u64,
}

impl Snapshot {
    /// The session as it is now.
    pub fn of(session: &Session) -> Snapshot {
        let sim = session.sim();
        let mesh = sim.mesh();
        let pins = sim.pins();
        let outline_uv = mesh
            .edges()
            .filter(|&e| mesh.is_boundary_edge(e))
            .map(|e| mesh.edge_vertices(e).map(|v| mesh.uv(v)))
            .collect();
        let last = session.last();
        Snapshot {
            frame: Frame::of_simulation(sim),
            uv: mesh.uvs().to_vec(),
            pinned: (0..pins.len())
                .filter(|&v| pins.is_pinned(v))
                .map(|v| v as u32)
                .collect(),
            outline_uv,
            time: session.time(),
            newton: last.map_or(0, |d| d.newton_iterations),
            energy: last.map_or(0.0, |d| d.total_energy()),
            contacts: last.map_or(0, |d| d.contact_pairs),
            queued: session.queued(),
            can_undo: session.can_undo(),
            topology: sim.topology_version(),
        }
    }

    /// Where the flat sheet's point `uv` is now: interpolated in the face that holds it.
    pub fn point_at_uv(&self, uv: [f64; 2]) -> Option<[f64; 3]> {
        let p = self.frame.positions();
        self.frame.triangles().iter().find_map(|t| {
            let [a, b, c] = t.map(|v| self.uv.get(v as usize).copied());
            let (a, b, c) = (a?, b?, c?);
            let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            if det.abs() <= f64::MIN_POSITIVE {
                return None;
            }
            let v = ((uv[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (uv[1] - a[1])) / det;
            let w = ((b[0] - a[0]) * (uv[1] - a[1]) - (uv[0] - a[0]) * (b[1] - a[1])) / det;
            let tol = -1e-9;
            if v < tol || w < tol || 1.0 - v - w < tol {
                return None;
            }
            let q = t.map(|i| p[i as usize]);
            Some(std::array::from_fn(|k| {
                q[0][k] + v * (q[1][k] - q[0][k]) + w * (q[2][k] - q[0][k])
            }))
        })
    }
}
