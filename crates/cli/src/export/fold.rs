//! FOLD output: the flat crease pattern, plus a folded frame with the 3D positions and the
//! measured fold angle of every edge (boundary edges 0), so other tools can read the result.

use std::path::Path;

use fold_mesh::fold_format::ExportOptions;
use shell_core::Simulation;

/// Writes `sim`'s crease pattern and folded state to `path`, whole or not at all (see
/// [`crate::files`]).
///
/// # Errors
/// The path and the system's reason.
pub fn write_fold(sim: &Simulation, title: &str, path: &Path) -> Result<(), String> {
    let mesh = sim.mesh();
    let model = sim.model();
    let angles = model.angles(&sim.state().x);
    let mut per_edge = vec![0.0; mesh.n_edges()];
    for (h, a) in model.hinges().iter().zip(angles) {
        per_edge[h.edge.idx()] = a.to_degrees();
    }
    let opts = ExportOptions {
        title: Some(title.to_string()),
        folded_positions: Some(sim.state().x.iter().map(|p| [p.x, p.y, p.z]).collect()),
        folded_angles_deg: Some(per_edge),
        ..ExportOptions::default()
    };
    crate::files::write_fold(path, mesh, &opts)
}
