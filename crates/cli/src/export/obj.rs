//! Wavefront OBJ of the folded sheet: world positions, material coordinates as texture
//! coordinates, counter-clockwise triangles (front = the +z side of the flat sheet).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use shell_core::Simulation;

/// Writes `sim`'s current shape to `path`, whole or not at all (see [`crate::files`]).
///
/// # Errors
/// The path and the system's reason.
pub fn write_obj(sim: &Simulation, path: &Path) -> Result<(), String> {
    let mesh = sim.mesh();
    let x = &sim.state().x;
    let mut s = String::with_capacity(64 * (mesh.n_vertices() + mesh.n_faces()));
    let _ = writeln!(
        s,
        "# shellfold {}: {} vertices, {} triangles",
        env!("CARGO_PKG_VERSION"),
        mesh.n_vertices(),
        mesh.n_faces()
    );
    for p in x {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for uv in mesh.uvs() {
        let _ = writeln!(s, "vt {} {}", uv[0], uv[1]);
    }
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|v| v.idx() + 1);
        let _ = writeln!(s, "f {a}/{a} {b}/{b} {c}/{c}");
    }
    crate::files::write_whole(path, |w| w.write_all(s.as_bytes())).map_err(|e| e.to_string())
}
