//! Property tests: random sheets, random sequences of random segments of every awkward kind.
//! After each insertion the mesh validates, the crease chain is collinear with p→q within the
//! snap tolerance and covers it end to end, the sheet's area is unchanged, and the transfer
//! record carries the old material coordinates to the new ones (vertices moved onto the line
//! included).

use fold_mesh::{Crease, EdgeKind, FoldId, InsertOptions, Mesh, MeshError, Resolution};
use proptest::prelude::*;
use proptest::test_runner::{FailurePersistence, FileFailurePersistence, RngSeed};

#[derive(Clone, Debug)]
enum Seg {
    /// Two random points of the sheet (fractions of width/height).
    Free([f64; 4]),
    /// Between two existing vertices (indices modulo the vertex count).
    Vertices(usize, usize),
    /// Along an existing edge, extended by factors at both ends.
    AlongEdge(usize, f64, f64),
    /// From one side of the rectangle to another (side, fraction, side, fraction).
    Boundary(u8, f64, u8, f64),
    /// A very short segment at a random point.
    Short([f64; 2], f64, f64),
    /// Nearly parallel to an existing edge, through a random point.
    NearlyParallel(usize, [f64; 2], f64),
}

fn seg() -> impl Strategy<Value = Seg> {
    let f = 0.0..=1.0f64;
    prop_oneof![
        [f.clone(), f.clone(), f.clone(), f.clone()].prop_map(Seg::Free),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Seg::Vertices(a, b)),
        (any::<usize>(), 0.0..2.0f64, 0.0..2.0f64).prop_map(|(e, a, b)| Seg::AlongEdge(e, a, b)),
        (0..4u8, f.clone(), 0..4u8, f.clone()).prop_map(|(a, s, b, t)| Seg::Boundary(a, s, b, t)),
        ([f.clone(), f.clone()], 1e-6..0.05f64, 0.0..6.3f64)
            .prop_map(|(p, l, a)| Seg::Short(p, l, a)),
        (any::<usize>(), [f.clone(), f.clone()], -1e-3..1e-3f64)
            .prop_map(|(e, p, a)| Seg::NearlyParallel(e, p, a)),
    ]
}

fn endpoints(m: &Mesh, s: &Seg, w: f64, h: f64) -> ([f64; 2], [f64; 2]) {
    let at = |u: f64, v: f64| [u * w, v * h];
    let side = |k: u8, t: f64| match k {
        0 => [t * w, 0.0],
        1 => [w, t * h],
        2 => [t * w, h],
        _ => [0.0, t * h],
    };
    match *s {
        Seg::Free(a) => (at(a[0], a[1]), at(a[2], a[3])),
        Seg::Vertices(a, b) => {
            let n = m.n_vertices();
            (m.uvs()[a % n], m.uvs()[b % n])
        }
        Seg::AlongEdge(e, x, y) => {
            let e = fold_mesh::EdgeId((e % m.n_edges()) as u32);
            let [a, b] = m.edge_vertices(e).map(|v| m.uv(v));
            let d = [b[0] - a[0], b[1] - a[1]];
            let p = [a[0] - x * d[0], a[1] - x * d[1]];
            let q = [b[0] + y * d[0], b[1] + y * d[1]];
            (clamp(p, w, h), clamp(q, w, h))
        }
        Seg::Boundary(a, s, b, t) => (side(a, s), side(b, t)),
        Seg::Short(p, l, ang) => {
            let p = at(p[0], p[1]);
            (
                p,
                clamp([p[0] + l * w * ang.cos(), p[1] + l * h * ang.sin()], w, h),
            )
        }
        Seg::NearlyParallel(e, p, da) => {
            let e = fold_mesh::EdgeId((e % m.n_edges()) as u32);
            let [a, b] = m.edge_vertices(e).map(|v| m.uv(v));
            let ang = (b[1] - a[1]).atan2(b[0] - a[0]) + da;
            let p = at(p[0], p[1]);
            let r = w.max(h);
            (p, clamp([p[0] + r * ang.cos(), p[1] + r * ang.sin()], w, h))
        }
    }
}

/// Moves a point along the ray from the sheet's centre until it is on the rectangle.
fn clamp(p: [f64; 2], w: f64, h: f64) -> [f64; 2] {
    [p[0].clamp(0.0, w), p[1].clamp(0.0, h)]
}

fn check(m: &mut Mesh, p: [f64; 2], q: [f64; 2], fold: u32) -> Result<(), TestCaseError> {
    let before = (m.n_vertices(), m.n_edges(), m.n_faces());
    let area = m.sheet_area();
    let opts = InsertOptions::default();
    let hmax = m.edges().map(|e| m.edge_length(e)).fold(0.0, f64::max);
    let mut carried = m.uvs().to_vec();
    match m.insert_segment(p, q, Crease::new(FoldId(fold), 90.0), &opts) {
        Ok(ins) => {
            m.validate().map_err(TestCaseError::fail)?;
            // The record carries the old material coordinates to the new ones: new vertices
            // and moved ones (a move is weighted within the old face that holds its target).
            ins.transfer
                .apply_to_vertices(&mut carried, [0.0; 2], |a, x, w| {
                    [a[0] + w * x[0], a[1] + w * x[1]]
                });
            for (c, u) in carried.iter().zip(m.uvs()) {
                prop_assert!(
                    (c[0] - u[0]).abs() <= 1e-12 * hmax.max(1.0)
                        && (c[1] - u[1]).abs() <= 1e-12 * hmax.max(1.0),
                    "transfer gives {:?}, the mesh {:?}",
                    c,
                    u
                );
            }
            prop_assert!((m.boundary_area() - area).abs() <= 1e-9 * area);
            // The ends may snap by the tolerance, and the line between them may pass a vertex
            // within the tolerance again.
            let tol = 2.0 * opts.snap_rel * hmax * 1.01;
            prop_assert!(
                ins.max_deviation <= tol,
                "deviation {} > {}",
                ins.max_deviation,
                tol
            );
            prop_assert_eq!(ins.vertices.len(), ins.chain.len() + 1);
            let d = [q[0] - p[0], q[1] - p[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let s = |x: [f64; 2]| ((x[0] - p[0]) * d[0] + (x[1] - p[1]) * d[1]) / l2;
            let len = l2.sqrt();
            // Covers p..q: starts at p, ends at q, advances monotonically.
            let first = m.uv(ins.vertices[0]);
            let last = m.uv(*ins.vertices.last().unwrap());
            prop_assert!(s(first).abs() * len <= tol && (s(last) - 1.0).abs() * len <= tol);
            // Monotonic along the line between the chain's own (snapped) ends.
            let (c0, c1) = (first, last);
            let cd = [c1[0] - c0[0], c1[1] - c0[1]];
            let cs = |x: [f64; 2]| (x[0] - c0[0]) * cd[0] + (x[1] - c0[1]) * cd[1];
            for w in ins.vertices.windows(2) {
                prop_assert!(
                    cs(m.uv(w[1])) > cs(m.uv(w[0])),
                    "chain goes back: {:?}",
                    ins.vertices
                        .iter()
                        .map(|&v| (v, s(m.uv(v))))
                        .collect::<Vec<_>>()
                );
            }
            for (i, &e) in ins.chain.iter().enumerate() {
                let [a, b] = m.edge_vertices(e);
                let pair = [ins.vertices[i], ins.vertices[i + 1]];
                prop_assert!(
                    pair == [a, b] || pair == [b, a],
                    "chain edge {} does not join chain vertices",
                    e
                );
                match m.edge_kind(e) {
                    EdgeKind::Crease(c) => prop_assert_eq!(c.fold, FoldId(fold)),
                    k => prop_assert!(false, "chain edge {} is {:?}", e, k),
                }
            }
        }
        Err(err) => {
            // Only input problems may be refused, and they must change nothing.
            let ok = match &err {
                MeshError::ZeroLength { .. } => true,
                MeshError::BadSegment { why, .. } => why.contains("edge of the sheet"),
                _ => false,
            };
            prop_assert!(ok, "unexpected error {} for {:?} -> {:?}", err, p, q);
            prop_assert_eq!(
                before,
                (m.n_vertices(), m.n_edges(), m.n_faces()),
                "{} changed the mesh for {:?} -> {:?}",
                err,
                p,
                q
            );
            m.validate().map_err(TestCaseError::fail)?;
        }
    }
    Ok(())
}

/// Failing cases are kept in `insert_props.proptest-regressions` beside this file. Proptest's
/// default (`SourceParallel`) would look in `tests/proptest-regressions/insert_props.txt`, as
/// `tests/it/` holds a `main.rs`.
const REGRESSIONS: FileFailurePersistence =
    FileFailurePersistence::WithSource("proptest-regressions");

/// A fixed seed and 512 cases, so that a run (CI's included) is the same every time; the
/// environment's `PROPTEST_RNG_SEED` and `PROPTEST_CASES` explore further. A failure found
/// that way goes into the regressions file, which every run replays first.
fn config() -> ProptestConfig {
    let from_env = ProptestConfig::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    ProptestConfig {
        cases: if set("PROPTEST_CASES") {
            from_env.cases
        } else {
            512
        },
        rng_seed: if set("PROPTEST_RNG_SEED") {
            from_env.rng_seed
        } else {
            RngSeed::Fixed(0x5eed_f01d)
        },
        failure_persistence: Some(Box::new(REGRESSIONS)),
        ..from_env
    }
}

#[test]
fn regressions_file_is_found() {
    let committed = include_str!("insert_props.proptest-regressions")
        .lines()
        .filter(|l| l.starts_with("cc "))
        .count();
    let loaded = REGRESSIONS.load_persisted_failures2(Some(file!())).len();
    assert!(committed > 0, "the regressions file lists no seeds");
    assert_eq!(
        loaded, committed,
        "proptest reads the regressions file beside insert_props.rs"
    );
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_segment_sequences(
        w in 0.05..2.0f64,
        aspect in 0.3..3.0f64,
        cells in 2.0..14.0f64,
        minimal in proptest::bool::weighted(0.15),
        segs in proptest::collection::vec(seg(), 1..8),
    ) {
        let h = w * aspect;
        let res = if minimal { Resolution::Minimal } else { Resolution::EdgeLength(w.min(h) / cells) };
        let mut m = Mesh::rectangle(w, h, res).unwrap();
        for (i, s) in segs.iter().enumerate() {
            let (p, q) = endpoints(&m, s, w, h);
            check(&mut m, p, q, i as u32)?;
        }
    }
}
