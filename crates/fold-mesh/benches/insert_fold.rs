//! Cost of cutting one full-width fold into sheets of about 1k, 10k and 100k faces.
//!
//! `cargo bench -p fold-mesh --bench insert_fold` prints a table and writes
//! `bench/results/insert_fold.json` (machine and commit included). The cost should follow the
//! faces the fold crosses (about the square root of the face count), not the face count.

#[path = "../../../bench/machine.rs"]
mod machine;

use std::time::Instant;

use fold_mesh::{Crease, FoldId, InsertOptions, Mesh, Resolution};

fn main() {
    let mut rows = Vec::new();
    println!(
        "{:>8} {:>8} {:>8} {:>10} {:>12} {:>14} {:>14} {:>12}",
        "move_rel",
        "faces",
        "crossed",
        "median_us",
        "us_per_cross",
        "cold_median_us",
        "clone_us(ref)",
        "validate_us"
    );
    // The default (vertices near the line move onto it) against no moves, side by side.
    for (target, move_rel) in [1_000usize, 10_000, 100_000]
        .into_iter()
        .flat_map(|t| [(t, 0.25), (t, 0.0)])
    {
        let opts = InsertOptions {
            move_rel,
            ..InsertOptions::default()
        };
        // A square of side 1 with about `target` faces: faces ≈ 2 / (h² √3/2).
        let h = (2.0 / (target as f64 * 3f64.sqrt() / 2.0)).sqrt();
        let base = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(h)).expect("sheet");
        let faces = base.n_faces();
        let reps = (2_000_000 / faces).clamp(20, 2000);
        let mut times = Vec::with_capacity(reps);
        let mut cold = Vec::with_capacity(reps);
        let mut crossed = 0;
        for rep in 0..2 * reps {
            let mut m = base.clone();
            // Warm: room reserved, as in a long run where the arrays have grown before. Cold:
            // straight after a clone, the first push reallocates each array (O(faces)).
            let warm = rep % 2 == 0;
            if warm {
                m.reserve(4096);
            }
            let t = Instant::now();
            let ins = m
                .insert_segment(
                    [0.0, 0.4377],
                    [1.0, 0.5621],
                    Crease::new(FoldId(0), 90.0),
                    &opts,
                )
                .expect("fold");
            if warm {
                times.push(t.elapsed().as_secs_f64());
            } else {
                cold.push(t.elapsed().as_secs_f64());
            }
            crossed = ins.chain.len();
            std::hint::black_box(&m);
        }
        times.sort_by(f64::total_cmp);
        cold.sort_by(f64::total_cmp);
        let med = times[times.len() / 2] * 1e6;
        let cold_med = cold[cold.len() / 2] * 1e6;
        let t = Instant::now();
        let c = base.clone();
        let clone_us = t.elapsed().as_secs_f64() * 1e6;
        std::hint::black_box(&c);
        let t = Instant::now();
        base.validate().expect("valid");
        let val_us = t.elapsed().as_secs_f64() * 1e6;
        println!(
            "{move_rel:>8} {faces:>8} {crossed:>8} {med:>10.1} {:>12.3} {cold_med:>14.1} {clone_us:>14.1} {val_us:>12.1}",
            med / crossed as f64
        );
        rows.push(format!(
            "{{\"move_rel\":{move_rel},\"faces\":{faces},\"crossed_edges\":{crossed},\"median_us\":{med:.3},\"us_per_crossed_edge\":{:.4},\"cold_median_us\":{cold_med:.3},\"reps\":{reps},\"clone_us\":{clone_us:.1},\"validate_us\":{val_us:.1}}}",
            med / crossed as f64
        ));
    }
    let commit = machine::commit();
    let cpu = machine::cpu();
    let json = format!(
        "{{\"bench\":\"insert_fold\",\"commit\":\"{}\",\"cpu\":\"{}\",\"rows\":[{}]}}\n",
        commit,
        cpu.replace('"', "'"),
        rows.join(",")
    );
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    if std::fs::create_dir_all(dir).is_ok() {
        let _ = std::fs::write(format!("{dir}/insert_fold.json"), json);
    }
}
