//! Random sequences of fold lines on random rectangles: every insertion either succeeds and
//! leaves a valid mesh, or fails with an input error and changes nothing.
#![no_main]

use fold_mesh::{Crease, FoldId, InsertOptions, Mesh, MeshError, Resolution};
use libfuzzer_sys::fuzz_target;

fn unit(b: &[u8]) -> f64 {
    u16::from_le_bytes([b[0], b[1]]) as f64 / u16::MAX as f64
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let w = 0.05 + unit(&data[0..2]);
    let cells = 1.0 + 15.0 * unit(&data[2..4]);
    let Ok(mut m) = Mesh::rectangle(w, w, Resolution::EdgeLength(w / cells)) else {
        return;
    };
    for (i, c) in data[4..].chunks_exact(8).take(12).enumerate() {
        let p = [w * unit(&c[0..2]), w * unit(&c[2..4])];
        let q = [w * unit(&c[4..6]), w * unit(&c[6..8])];
        let before = (m.n_vertices(), m.n_edges(), m.n_faces());
        match m.insert_segment(p, q, Crease::new(FoldId(i as u32), 90.0), &InsertOptions::default()) {
            Ok(_) => m.validate().expect("valid after insertion"),
            Err(MeshError::ZeroLength { .. }) | Err(MeshError::BadSegment { .. }) => {
                assert_eq!(before, (m.n_vertices(), m.n_edges(), m.n_faces()));
            }
            Err(e) => panic!("unexpected error {e}"),
        }
    }
});
