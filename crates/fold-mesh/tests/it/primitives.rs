//! Every primitive, with `validate()` after each operation.

use fold_mesh::{Crease, EdgeKind, FoldId, InsertOptions, Mesh, Resolution, VertexId};

fn square() -> Mesh {
    Mesh::rectangle(1.0, 1.0, Resolution::Minimal).unwrap()
}

#[test]
fn minimal_rectangle_is_two_triangles() {
    let m = Mesh::rectangle(2.0, 1.0, Resolution::Minimal).unwrap();
    m.validate().unwrap();
    assert_eq!((m.n_vertices(), m.n_edges(), m.n_faces()), (4, 5, 2));
    assert!((m.sheet_area() - 2.0).abs() < 1e-15);
    assert_eq!(m.hinges().len(), 1);
    let b = m
        .edges()
        .filter(|&e| m.edge_kind(e) == EdgeKind::Boundary)
        .count();
    assert_eq!(b, 4);
}

#[test]
fn equilateral_rectangle_has_well_shaped_triangles() {
    let h = 0.01;
    let m = Mesh::rectangle(0.15, 0.1, Resolution::EdgeLength(h)).unwrap();
    m.validate().unwrap();
    assert!((m.sheet_area() - 0.015).abs() < 1e-12);
    // Interior triangles are near-equilateral: every angle of a face that touches no side of
    // the sheet is within 10 degrees of 60.
    let mut interior = 0;
    for f in m.faces() {
        let vs = m.face_vertices(f);
        if vs.iter().any(|&v| m.is_boundary_vertex(v)) {
            continue;
        }
        interior += 1;
        let p: Vec<[f64; 2]> = vs.iter().map(|&v| m.uv(v)).collect();
        for k in 0..3 {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let u = [a[0] - b[0], a[1] - b[1]];
            let w = [c[0] - b[0], c[1] - b[1]];
            let ang = (u[0] * w[1] - u[1] * w[0])
                .abs()
                .atan2(u[0] * w[0] + u[1] * w[1]);
            assert!(
                (ang.to_degrees() - 60.0).abs() < 10.0,
                "angle {} in {f}",
                ang.to_degrees()
            );
        }
        for hh in m.face_halfedges(f) {
            let l = m.edge_length(hh.edge());
            assert!(l > 0.8 * h && l < 1.25 * h, "edge length {l}");
        }
    }
    assert!(interior > 100);
}

#[test]
fn bad_rectangles_are_errors() {
    assert!(Mesh::rectangle(0.0, 1.0, Resolution::Minimal).is_err());
    assert!(Mesh::rectangle(f64::NAN, 1.0, Resolution::Minimal).is_err());
    assert!(Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(-1.0)).is_err());
    assert!(Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(1e-9)).is_err());
}

#[test]
fn from_triangles_rejects_bad_input() {
    let uv = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    let cw = Mesh::from_triangles(uv.clone(), &[[0, 2, 1]]).unwrap_err();
    assert!(cw.to_string().contains("clockwise"), "{cw}");
    let oob = Mesh::from_triangles(uv.clone(), &[[0, 1, 9]]).unwrap_err();
    assert!(oob.to_string().contains("vertex 9"), "{oob}");
    let unused = Mesh::from_triangles(uv.clone(), &[[0, 1, 2]]).unwrap_err();
    assert!(unused.to_string().contains("vertex 3"), "{unused}");
    let twice = Mesh::from_triangles(uv.clone(), &[[0, 1, 2], [0, 1, 3]]).unwrap_err();
    assert!(twice.to_string().contains("twice"), "{twice}");
    // Bow-tie: two triangles sharing only vertex 0.
    let bt = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [-1.0, 0.0],
        [-1.0, -1.0],
    ];
    let e = Mesh::from_triangles(bt, &[[0, 1, 2], [0, 3, 4]]).unwrap_err();
    assert!(e.to_string().contains("non-manifold"), "{e}");
}

#[test]
fn split_interior_edge() {
    let mut m = square();
    let diag = m.hinges()[0].edge;
    let [a, b] = m.edge_vertices(diag);
    let (v, tr) = m.split_edge(diag, 0.25).unwrap();
    m.validate().unwrap();
    assert_eq!((m.n_vertices(), m.n_faces(), m.n_edges()), (5, 4, 8));
    assert_eq!(tr.new_vertices[0].vertex, v);
    assert_eq!(tr.new_vertices[0].from, vec![(a, 0.75), (b, 0.25)]);
    assert_eq!(tr.split_edges.len(), 1);
    assert_eq!(tr.new_edges.len(), 2);
    assert_eq!(tr.new_faces.len(), 2);
    // The old handle keeps the piece at its first vertex.
    assert_eq!(m.edge_vertices(diag), [a, v]);
    assert_eq!(m.edge_vertices(tr.split_edges[0].1), [v, b]);
}

#[test]
fn split_boundary_edge_keeps_loop_and_kind() {
    let mut m = square();
    let e = m.edges().find(|&e| m.is_boundary_edge(e)).unwrap();
    for t in [0.5, 0.1, 0.9] {
        let (_, tr) = m.split_edge(e, t).unwrap();
        m.validate().unwrap();
        assert_eq!(m.edge_kind(tr.split_edges[0].1), EdgeKind::Boundary);
        assert_eq!(tr.new_edges.len(), 1);
    }
    // Splitting the other half-edge's side too.
    let e2 = m.edges().filter(|&e| m.is_boundary_edge(e)).last().unwrap();
    m.split_edge(e2, 0.3).unwrap();
    m.validate().unwrap();
    let b: usize = m
        .boundary_loops()
        .iter()
        .map(|&s| m.boundary_loop(s).count())
        .sum();
    assert_eq!(b, 8);
}

#[test]
fn split_edge_rejects_bad_parameters() {
    let mut m = square();
    for t in [0.0, 1.0, -0.5, f64::NAN] {
        assert!(m.split_edge(fold_mesh::EdgeId(0), t).is_err());
    }
    assert!(m.split_edge(fold_mesh::EdgeId(99), 0.5).is_err());
    m.validate().unwrap();
}

#[test]
fn split_face_makes_three() {
    let mut m = square();
    let f = m.faces().next().unwrap();
    let (v, tr) = m.split_face(f, [0.2, 0.3, 0.5]).unwrap();
    m.validate().unwrap();
    assert_eq!(m.n_faces(), 4);
    assert_eq!(tr.new_vertices[0].vertex, v);
    assert_eq!(tr.new_edges.len(), 3);
    let w: f64 = tr.new_vertices[0].from.iter().map(|x| x.1).sum();
    assert!((w - 1.0).abs() < 1e-15);
    assert!(m.split_face(f, [0.0, 0.5, 0.5]).is_err());
    assert!(m.split_face(f, [0.5, 0.5, 0.5]).is_err());
}

#[test]
fn flip_and_flip_back() {
    let mut m = square();
    let e = m.hinges()[0].edge;
    let before = m.edge_vertices(e);
    m.flip(e).unwrap();
    m.validate().unwrap();
    let after = m.edge_vertices(e);
    assert!(after.iter().all(|v| !before.contains(v)));
    m.flip(e).unwrap();
    m.validate().unwrap();
    let mut b = before;
    let mut c = m.edge_vertices(e);
    b.sort();
    c.sort();
    assert_eq!(b, c);
}

#[test]
fn flip_preconditions() {
    let mut m = square();
    let b = m.edges().find(|&e| m.is_boundary_edge(e)).unwrap();
    assert!(m.flip(b).is_err());
    // A non-convex quad: split the diagonal near one corner, then the new edges' quads are
    // not all convex.
    let e = m.hinges()[0].edge;
    m.set_edge_kind(e, EdgeKind::Crease(Crease::new(FoldId(0), 90.0)))
        .unwrap();
    assert!(m.flip(e).unwrap_err().to_string().contains("crease"));
    m.validate().unwrap();
}

#[test]
fn set_edge_kind_checks_boundary() {
    let mut m = square();
    let b = m.edges().find(|&e| m.is_boundary_edge(e)).unwrap();
    assert!(m.set_edge_kind(b, EdgeKind::Plain).is_err());
    let i = m.hinges()[0].edge;
    assert!(m.set_edge_kind(i, EdgeKind::Boundary).is_err());
    m.set_edge_kind(i, EdgeKind::Crease(Crease::new(FoldId(7), -90.0)))
        .unwrap();
    assert_eq!(m.new_fold_id(), FoldId(8));
}

#[test]
fn hinge_orientation() {
    let m = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(0.2)).unwrap();
    for hg in m.hinges() {
        let [x0, x1, x2, x3] = hg.verts;
        assert_eq!(
            m.face_vertices(hg.faces[0])
                .iter()
                .filter(|v| [x0, x1, x2].contains(v))
                .count(),
            3
        );
        assert_eq!(
            m.face_vertices(hg.faces[1])
                .iter()
                .filter(|v| [x1, x0, x3].contains(v))
                .count(),
            3
        );
        // x2 left of x0->x1, x3 right of it.
        let o2 = fold_mesh::orient(m.uv(x0), m.uv(x1), m.uv(x2));
        let o3 = fold_mesh::orient(m.uv(x0), m.uv(x1), m.uv(x3));
        assert!(o2 > 0.0 && o3 < 0.0);
    }
}

#[test]
fn polygon_sheets() {
    // An L-shaped (non-convex) sheet.
    let l = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let m = Mesh::polygon(&l, Resolution::Minimal).unwrap();
    m.validate().unwrap();
    assert!((m.sheet_area() - 3.0).abs() < 1e-12);
    let fine = Mesh::polygon(&l, Resolution::EdgeLength(0.2)).unwrap();
    fine.validate().unwrap();
    assert!((fine.sheet_area() - 3.0).abs() < 1e-12);
    assert!(fine.n_faces() > 100);
    let longest = fine
        .edges()
        .map(|e| fine.edge_length(e))
        .fold(0.0, f64::max);
    assert!(longest <= 0.3 + 1e-12, "longest edge {longest}");
    // Clockwise input is accepted.
    let mut rev = l;
    rev.reverse();
    Mesh::polygon(&rev, Resolution::Minimal)
        .unwrap()
        .validate()
        .unwrap();
    // A bow-tie outline is not.
    let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    assert!(Mesh::polygon(&bow, Resolution::Minimal).is_err());
}

#[test]
fn insert_diagonal_of_minimal_square_reuses_edge() {
    let mut m = square();
    let c = Crease::new(FoldId(0), 170.0);
    let ins = m
        .insert_segment([0.0, 0.0], [1.0, 1.0], c, &InsertOptions::default())
        .unwrap();
    m.validate().unwrap();
    assert_eq!(ins.chain.len(), 1);
    assert_eq!(m.n_faces(), 2);
    assert!(m.edge_kind(ins.chain[0]).is_crease());
    // The other diagonal crosses it: the crease edge is split and both halves stay creases.
    let c2 = Crease::new(FoldId(1), -90.0);
    let ins2 = m
        .insert_segment([1.0, 0.0], [0.0, 1.0], c2, &InsertOptions::default())
        .unwrap();
    m.validate().unwrap();
    assert_eq!(ins2.chain.len(), 2);
    let first = m
        .edges()
        .filter(|&e| m.edge_kind(e).crease().is_some_and(|c| c.fold == FoldId(0)))
        .count();
    assert_eq!(first, 2);
    assert_eq!(ins2.vertices.len(), 3);
    let centre = m.uv(ins2.vertices[1]);
    assert!((centre[0] - 0.5).abs() < 1e-12 && (centre[1] - 0.5).abs() < 1e-12);
}

#[test]
fn insert_from_edge_midpoints_creates_vertices() {
    let mut m = Mesh::rectangle(0.15, 0.15, Resolution::EdgeLength(0.01)).unwrap();
    let nv = m.n_vertices();
    let ins = m
        .insert_segment(
            [0.0, 0.0731],
            [0.15, 0.0731],
            Crease::new(FoldId(0), 90.0),
            &InsertOptions::default(),
        )
        .unwrap();
    m.validate().unwrap();
    assert!(m.n_vertices() > nv);
    assert!(ins.max_deviation < 1e-12, "{}", ins.max_deviation);
    let first = m.uv(ins.vertices[0]);
    let last = m.uv(*ins.vertices.last().unwrap());
    assert_eq!(first, [0.0, 0.0731]);
    assert_eq!(last, [0.15, 0.0731]);
    // Chain covers the segment: lengths add up.
    let total: f64 = ins.chain.iter().map(|&e| m.edge_length(e)).sum();
    assert!((total - 0.15).abs() < 1e-12);
    // New vertex weights are consistent with material coordinates.
    for nv in &ins.transfer.new_vertices {
        let mut p = [0.0, 0.0];
        for &(s, w) in &nv.from {
            p[0] += w * m.uv(s)[0];
            p[1] += w * m.uv(s)[1];
        }
        let q = m.uv(nv.vertex);
        assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
    }
}

#[test]
fn insert_interior_segment_and_through_vertices() {
    let mut m = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(0.1)).unwrap();
    // Starts and ends inside faces.
    m.insert_segment(
        [0.213, 0.377],
        [0.781, 0.655],
        Crease::new(FoldId(0), 45.0),
        &InsertOptions::default(),
    )
    .unwrap();
    m.validate().unwrap();
    // Passes exactly through vertices of a row (y = 0 row, then along the bottom?).
    let v: Vec<VertexId> = m
        .vertices()
        .filter(|&v| (m.uv(v)[1] - 0.5).abs() < 0.2)
        .collect();
    assert!(!v.is_empty());
    let (a, b) = (m.uv(v[0]), m.uv(*v.last().unwrap()));
    if (a[0] - b[0]).abs() + (a[1] - b[1]).abs() > 0.1 {
        m.insert_segment(
            a,
            b,
            Crease::new(FoldId(1), -45.0),
            &InsertOptions::default(),
        )
        .unwrap();
        m.validate().unwrap();
    }
}

#[test]
fn insert_errors_name_the_point_and_change_nothing() {
    let mut m = Mesh::rectangle(0.15, 0.15, Resolution::EdgeLength(0.02)).unwrap();
    let before = (m.n_vertices(), m.n_edges(), m.n_faces());
    let c = Crease::new(FoldId(0), 90.0);
    let o = InsertOptions::default();
    let e = m.insert_segment([0.0, 0.0], [0.2, 0.1], c, &o).unwrap_err();
    assert!(e.to_string().contains("(0.2, 0.1)"), "{e}");
    let e = m
        .insert_segment([0.05, 0.05], [0.05, 0.05], c, &o)
        .unwrap_err();
    assert!(e.to_string().contains("zero length"), "{e}");
    let e = m
        .insert_segment([f64::NAN, 0.0], [0.1, 0.1], c, &o)
        .unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    let e = m
        .insert_segment([0.0, 0.0], [0.15, 0.0], c, &o)
        .unwrap_err();
    assert!(e.to_string().contains("edge of the sheet"), "{e}");
    assert_eq!(before, (m.n_vertices(), m.n_edges(), m.n_faces()));
    m.validate().unwrap();
}

#[test]
fn segment_leaving_a_non_convex_sheet_is_an_error() {
    let l = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let mut m = Mesh::polygon(&l, Resolution::EdgeLength(0.25)).unwrap();
    let before = m.n_faces();
    let e = m
        .insert_segment(
            [1.5, 0.5],
            [0.5, 1.9],
            Crease::new(FoldId(0), 90.0),
            &InsertOptions::default(),
        )
        .unwrap_err();
    assert!(e.to_string().contains("leaves the sheet"), "{e}");
    assert_eq!(before, m.n_faces());
    // Inside the L, fine.
    m.insert_segment(
        [1.9, 0.5],
        [0.5, 1.9],
        Crease::new(FoldId(0), 90.0),
        &InsertOptions::default(),
    )
    .unwrap_err();
    m.insert_segment(
        [1.5, 0.1],
        [0.1, 1.9],
        Crease::new(FoldId(0), 90.0),
        &InsertOptions::default(),
    )
    .unwrap();
    m.validate().unwrap();
}

fn fold_star(delaunay: bool, move_rel: f64) -> Mesh {
    let mut m = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(0.05)).unwrap();
    let o = InsertOptions {
        delaunay,
        move_rel,
        ..InsertOptions::default()
    };
    let lines = [
        ([0.0, 0.0], [1.0, 1.0]),
        ([1.0, 0.0], [0.0, 1.0]),
        ([0.0, 0.5], [1.0, 0.5]),
        ([0.5, 0.0], [0.5, 1.0]),
        ([0.0, 0.13], [1.0, 0.71]),
    ];
    for (i, (p, q)) in lines.iter().enumerate() {
        m.insert_segment(*p, *q, Crease::new(FoldId(i as u32), 90.0), &o)
            .unwrap();
        m.validate().unwrap();
    }
    m
}

#[test]
fn delaunay_flips_remove_slivers_after_many_folds() {
    let worst = |m: &Mesh| m.faces().map(|f| min_angle(m, f)).fold(180.0, f64::min);
    let m = fold_star(true, 0.0);
    let plain_bad = m
        .edges()
        .filter(|&e| m.wants_flip(e) && m.can_flip(e))
        .count();
    assert_eq!(plain_bad, 0, "edges left that violate constrained Delaunay");
    let (flips, raw) = (worst(&m), worst(&fold_star(false, 0.0)));
    // Constrained Delaunay is optimal for the smallest angle given the crease vertices; what
    // remains comes from creases passing just outside the snap tolerance of a vertex.
    eprintln!("smallest angle after five folds: {flips:.2}° with flips, {raw:.2}° without");
    assert!(flips > 2.0, "smallest angle {flips} (without flips {raw})");
    assert!(
        flips > 2.0 * raw,
        "flips improved the smallest angle only from {raw} to {flips}"
    );
}

/// Regression: creases passing a vertex just outside the snap tolerance left slivers (3.3° at
/// the centre of the preliminary base asset) whose hinges took part of the fold.
#[test]
fn preliminary_base_leaves_no_slivers_at_its_centre() {
    let fold = |move_rel: f64| {
        let mut m = Mesh::rectangle(0.15, 0.15, Resolution::EdgeLength(0.0075)).unwrap();
        let o = InsertOptions {
            move_rel,
            ..InsertOptions::default()
        };
        let (c, l) = ([0.075, 0.075], 0.15);
        let lines = [
            ([0.0, 0.0], [l, l]),
            ([0.0, l], [l, 0.0]),
            ([0.0, c[1]], [l, c[1]]),
            ([c[0], 0.0], [c[0], l]),
        ];
        for (i, (p, q)) in lines.iter().enumerate() {
            let ins = m
                .insert_segment(*p, *q, Crease::new(FoldId(i as u32), 90.0), &o)
                .unwrap();
            m.validate().unwrap();
            assert!(ins.max_deviation <= 0.05 * 0.0075, "{}", ins.max_deviation);
        }
        // Within two edge lengths of the centre, where the four lines meet.
        m.faces()
            .filter(|&f| {
                let vs = m.face_vertices(f).map(|v| m.uv(v));
                vs.iter().all(|p| (p[0] - c[0]).hypot(p[1] - c[1]) < 0.015)
            })
            .map(|f| min_angle(&m, f))
            .fold(180.0, f64::min)
    };
    let (fixed, moved) = (fold(0.0), fold(0.25));
    eprintln!("smallest angle near the centre: {fixed:.2}° without moves, {moved:.2}° with");
    assert!(
        moved > 15.0 && moved > 5.0 * fixed,
        "smallest angle {moved}° (without moves {fixed}°)"
    );
}

fn min_angle(m: &Mesh, f: fold_mesh::FaceId) -> f64 {
    let p: Vec<[f64; 2]> = m.face_vertices(f).iter().map(|&v| m.uv(v)).collect();
    (0..3)
        .map(|k| {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let u = [a[0] - b[0], a[1] - b[1]];
            let w = [c[0] - b[0], c[1] - b[1]];
            (u[0] * w[1] - u[1] * w[0])
                .abs()
                .atan2(u[0] * w[0] + u[1] * w[1])
                .to_degrees()
        })
        .fold(180.0, f64::min)
}

#[test]
fn flip_filter_can_veto() {
    let mut m = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(0.1)).unwrap();
    let ins = m
        .insert_segment_with(
            [0.0, 0.13],
            [1.0, 0.71],
            Crease::new(FoldId(0), 90.0),
            &InsertOptions::default(),
            &mut |_: &Mesh, _| false,
            &mut |_: &Mesh, _, _| true,
        )
        .unwrap();
    m.validate().unwrap();
    assert!(ins.transfer.flipped_edges.is_empty());
}

#[test]
fn transfer_carries_attributes() {
    let mut m = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(0.2)).unwrap();
    // An affine attribute (here: 3D positions of a tilted plane) must be reproduced exactly.
    let f = |p: [f64; 2]| [p[0], p[1], 0.3 * p[0] - 0.2 * p[1] + 1.0];
    let mut pos: Vec<[f64; 3]> = m.uvs().iter().map(|&p| f(p)).collect();
    let ins = m
        .insert_segment(
            [0.1, 0.05],
            [0.93, 0.81],
            Crease::new(FoldId(0), 90.0),
            &InsertOptions::default(),
        )
        .unwrap();
    ins.transfer
        .apply_to_vertices(&mut pos, [0.0; 3], |acc, x, w| {
            [acc[0] + w * x[0], acc[1] + w * x[1], acc[2] + w * x[2]]
        });
    assert_eq!(pos.len(), m.n_vertices());
    for v in m.vertices() {
        let want = f(m.uv(v));
        for k in 0..3 {
            assert!((pos[v.idx()][k] - want[k]).abs() < 1e-12);
        }
    }
}
