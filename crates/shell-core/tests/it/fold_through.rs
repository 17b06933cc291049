//! Folds through layers (`Simulation::layer_creases`, `Simulation::fold_through`): a strip of
//! kami folded in half, then folded again through both layers.
//!
//! The strip is 0.2 × 0.04 m on 5 mm triangles, with contact. First a valley crease across
//! its middle (u = 0.1) folds the right half onto the left (its front face down on top). Then
//! a fold is given on the folded strip, on the top layer, along u = 0.15, which lies over
//! u = 0.05 of the bottom layer: the cut must find one crease in each layer, at u = 0.15 on
//! the top one with the angle given (valley, +180°) and at u ≈ 0.05 on the bottom one with
//! the opposite sign (the bottom layer faces up), and folding them must end as a strip of
//! four layers 5 cm long with both new creases at the same place in 3D, no frame crossing
//! itself (the independent triangle test) and the layers at least 0.9 t apart.

use fold_mesh::{FoldId, Mesh, Resolution};
use shell_core::contact::ContactParams;
use shell_core::{
    energy::AngleParam, CreaseLine, Integrator, LayerFold, Material, ModelOptions, Ramp, SimError,
    Simulation, SolverParams, Vec3,
};

use crate::independent::{best_plane, crossing_faces, layers_at, PairSet};

const LENGTH: f64 = 0.2;
const WIDTH: f64 = 0.04;
const DT: f64 = 0.02;

fn kami() -> Material {
    Material::preset("kami").unwrap()
}

/// The strip with its middle crease cut and ramped to 180° over 1 s; the bottom layer's
/// stretch between u = 0.06 and 0.09 pinned.
fn strip() -> Simulation {
    strip_pinned(0.0)
}

/// The same with the pinned stretch only above v = `v_min`.
fn strip_pinned(v_min: f64) -> Simulation {
    let mesh = Mesh::rectangle(LENGTH, WIDTH, Resolution::EdgeLength(0.005)).unwrap();
    let mut p = SolverParams::new(Integrator::BackwardEuler);
    p.contact = Some(ContactParams::default());
    let mut sim = Simulation::new(mesh, kami(), ModelOptions::default(), p).unwrap();
    sim.pin_where(|q| q[0] > 0.06 && q[0] < 0.09 && q[1] >= v_min);
    sim.fold(
        &[CreaseLine {
            from: [0.1, 0.0],
            to: [0.1, WIDTH],
            angle_deg: 180.0,
        }],
        1.0,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    sim
}

/// Steps `seconds`, checking every step for crossing faces and for pairs closer than 0.9 t
/// (leaving out those already closer than t at the start: a cut beside a folded crease).
fn run(sim: &mut Simulation, seconds: f64) {
    let t = kami().thickness();
    let reach = t * (1.0 + ContactParams::default().barrier_fraction);
    let mut ps = PairSet::new(sim.model().faces(), sim.model().rest_positions(), reach);
    ps.exclude_within(&sim.state().x, t);
    for _ in 0..(seconds / DT).round() as usize {
        sim.step(DT)
            .unwrap_or_else(|e| panic!("t = {:.2} s: {e}", sim.state().t));
        let x = &sim.state().x;
        let c = crossing_faces(&ps.faces, x);
        assert!(
            c.is_empty(),
            "t = {:.2} s: faces {:?} cross",
            sim.state().t,
            &c[..c.len().min(4)]
        );
        if let Some((pair, d)) = ps.closest(x, 0.9 * t) {
            panic!(
                "t = {:.2} s: {} are {:.3} t apart",
                sim.state().t,
                ps.describe(pair),
                d / t
            );
        }
    }
}

/// Mean position of the vertices of the crease edges of fold `id`.
fn crease_at(sim: &Simulation, id: FoldId) -> Vec3 {
    let mesh = sim.mesh();
    let x = &sim.state().x;
    let mut on: Vec<usize> = mesh
        .edges()
        .filter(|&e| mesh.edge_kind(e).crease().is_some_and(|c| c.fold == id))
        .flat_map(|e| mesh.edge_vertices(e).map(|v| v.idx()))
        .collect();
    on.sort_unstable();
    on.dedup();
    assert!(on.len() >= 5, "only {} vertices on fold {id:?}", on.len());
    on.iter().fold(Vec3::zeros(), |s, &v| s + x[v]) / on.len() as f64
}

#[test]
fn a_strip_folded_in_half_folds_again_through_both_layers() {
    let mut sim = strip();
    run(&mut sim, 1.5);
    let fold = LayerFold {
        from: [0.15, 0.0],
        to: [0.15, WIDTH],
        angle_deg: 180.0,
        layers: None,
    };
    let cut = sim.layer_creases(&fold).unwrap();
    let mut lines = cut.clone();
    lines.sort_by(|a, b| a.from[0].total_cmp(&b.from[0]));
    eprintln!("creases through both layers: {lines:?}");
    assert_eq!(lines.len(), 2, "{lines:?}");
    let (bottom, top) = (lines[0], lines[1]);
    // Each crease runs across the whole strip, along v.
    for c in [bottom, top] {
        assert!((c.from[1] - c.to[1]).abs() > WIDTH - 1e-9, "{c:?}");
        assert!((c.from[0] - c.to[0]).abs() < 1e-4, "{c:?}");
    }
    assert!((top.from[0] - 0.15).abs() < 1e-9, "{top:?}");
    assert_eq!(top.angle_deg, 180.0);
    // Under u = 0.15 of the top layer, to within the layers' tilt (a few degrees: the middle
    // crease stops short of 180°) times their separation.
    assert!((bottom.from[0] - 0.05).abs() < 5e-4, "{bottom:?}");
    assert_eq!(bottom.angle_deg, -180.0);

    let ids = sim
        .fold_through(&fold, 1.0, Ramp::Linear, AngleParam::Theta)
        .unwrap();
    assert_eq!(ids.len(), 2);
    // The ids follow the cut's lines: the top layer's (the valley) and the bottom layer's.
    let top = cut.iter().position(|c| c.angle_deg > 0.0).unwrap();
    let (top_id, bottom_id) = (ids[top], ids[1 - top]);
    run(&mut sim, 2.0);
    let t = kami().thickness();
    let (a, b) = (crease_at(&sim, bottom_id), crease_at(&sim, top_id));
    eprintln!(
        "new creases at {a:?} and {b:?}, {:.2} t apart",
        (a - b).norm() / t
    );
    assert!((a - b).norm() < 10.0 * t, "{a:?} vs {b:?}");
    // Four layers 5 cm long: every vertex lies within the new creases' and the middle
    // crease's span along x.
    let x = &sim.state().x;
    let mid = crease_at(&sim, FoldId(0));
    let span = (mid.x - a.x).abs();
    assert!((span - 0.05).abs() < 2e-3, "the stack is {span} m long");
    let (lo, hi) = (a.x.min(mid.x), a.x.max(mid.x));
    let outside = x
        .iter()
        .filter(|p| p.x < lo - 2e-3 || p.x > hi + 2e-3)
        .count();
    assert_eq!(
        outside, 0,
        "{outside} vertices outside the four-layer stack"
    );
    // Lines across the stack, through faces 5–30 mm from the new creases (the outer flap
    // hangs open, below), meet four layers.
    let (_, n) = best_plane(x);
    let faces = sim.model().faces();
    let mut lines_checked = 0;
    for f in faces {
        let c = f.iter().fold(Vec3::zeros(), |s, &v| s + x[v]) / 3.0;
        if (c.x - a.x).abs() < 5e-3 || (c.x - a.x).abs() > 30e-3 {
            continue;
        }
        let hits = layers_at(&c, &n, faces, x, t);
        assert_eq!(hits.len(), 4, "{} layers at {c:?}", hits.len());
        for w in hits.windows(2) {
            assert!(
                w[1].height - w[0].height >= 0.9 * t,
                "layers {:.2} t apart",
                (w[1].height - w[0].height) / t
            );
        }
        lines_checked += 1;
    }
    assert!(lines_checked > 100, "only {lines_checked} lines");
    // The creases: the middle one and the inner new one (the bottom layer's, a mountain)
    // within 8° of ±180°, as a crease folded flat onto one layer ends (tests/assets.rs); the
    // outer new one (the top layer's valley), wrapping both, closes slowly: measured 149°
    // after 1 s of settling (155° after 4 s).
    let angles = sim.model().angles(x);
    let rest = sim.model().rest_angles();
    let mut least = [f64::INFINITY; 3];
    for (i, h) in sim.model().hinges().iter().enumerate() {
        let Some(c) = h.kind.crease() else { continue };
        let k = [FoldId(0), top_id, bottom_id]
            .iter()
            .position(|&f| f == c.fold)
            .expect("a fold of the strip");
        assert_eq!(rest[i].abs(), std::f64::consts::PI);
        assert!(angles[i] * rest[i] > 0.0, "crease {i} folds the wrong way");
        least[k] = least[k].min(angles[i].abs().to_degrees());
    }
    eprintln!("smallest crease angles (middle, new top, new bottom): {least:.1?}");
    assert!(least[0] > 172.0 && least[2] > 172.0, "{least:?}");
    assert!(least[1] > 140.0, "{least:?}");
}

/// With `layers = Some(1)` only the top layer is cut; given on the bottom layer (an outer
/// one too, facing up), only the bottom one; `Some(2)` both.
#[test]
fn a_fold_through_some_layers_cuts_only_those() {
    let mut sim = strip();
    run(&mut sim, 1.5);
    let cut = |from: [f64; 2], to: [f64; 2], layers| {
        sim.layer_creases(&LayerFold {
            from,
            to,
            angle_deg: 120.0,
            layers,
        })
        .unwrap()
    };
    let top = cut([0.15, 0.0], [0.15, WIDTH], Some(1));
    assert_eq!(top.len(), 1, "{top:?}");
    assert!(
        (top[0].from[0] - 0.15).abs() < 1e-9 && top[0].angle_deg == 120.0,
        "{top:?}"
    );
    let bottom = cut([0.05, 0.0], [0.05, WIDTH], Some(1));
    assert_eq!(bottom.len(), 1, "{bottom:?}");
    assert!(
        (bottom[0].from[0] - 0.05).abs() < 1e-9 && bottom[0].angle_deg == 120.0,
        "{bottom:?}"
    );
    let both = cut([0.15, 0.0], [0.15, WIDTH], Some(2));
    assert_eq!(both.len(), 2, "{both:?}");
    let zero = sim.layer_creases(&LayerFold {
        from: [0.15, 0.0],
        to: [0.15, WIDTH],
        angle_deg: 90.0,
        layers: Some(0),
    });
    assert!(matches!(zero, Err(SimError::Invalid(_))), "{zero:?}");
}

/// A fold across the folded edge (along the strip, v = 0.015, both layers): one straight
/// line on the flat sheet, in two creases of opposite signs meeting on the middle crease.
/// Cutting it puts vertices right beside the middle crease, where its two sides are closer
/// than the thickness; those pairs are left out (`ContactSet::exempt_close_pairs`), so the
/// state after the cut is accepted and the fold runs, to 90° here.
#[test]
fn a_fold_across_the_folded_edge_cuts_both_layers_and_runs() {
    // Pinned above the new crease only (v ≥ 0.025), so the part below can turn.
    let mut sim = strip_pinned(0.025);
    run(&mut sim, 1.5);
    let fold = LayerFold {
        from: [0.02, 0.015],
        to: [0.08, 0.015],
        angle_deg: 90.0,
        layers: None,
    };
    let mut cut = sim.layer_creases(&fold).unwrap();
    cut.sort_by(|a, b| a.from[0].min(a.to[0]).total_cmp(&b.from[0].min(b.to[0])));
    assert_eq!(cut.len(), 2, "{cut:?}");
    let ends = |c: &CreaseLine| {
        let (a, b) = if c.from[0] < c.to[0] {
            (c.from, c.to)
        } else {
            (c.to, c.from)
        };
        [a, b]
    };
    let [a0, a1] = ends(&cut[0]);
    let [b0, b1] = ends(&cut[1]);
    for p in [a0, a1, b0, b1] {
        assert!((p[1] - 0.015).abs() < 2e-4, "{cut:?}");
    }
    assert!(
        a0[0].abs() < 1e-9 && (b1[0] - LENGTH).abs() < 1e-9,
        "{cut:?}"
    );
    // The two meet on the middle crease.
    assert!(
        (a1[0] - 0.1).abs() < 1e-6 && (b0[0] - 0.1).abs() < 1e-6,
        "{cut:?}"
    );
    assert_eq!((cut[0].angle_deg, cut[1].angle_deg), (90.0, -90.0));
    let ids = sim
        .fold_through(&fold, 1.0, Ramp::Linear, AngleParam::Theta)
        .unwrap();
    run(&mut sim, 1.5);
    let angles = sim.model().angles(&sim.state().x);
    let (mut least, mut most) = ([f64::INFINITY; 2], [0.0f64; 2]);
    for (i, h) in sim.model().hinges().iter().enumerate() {
        if let Some(k) = h
            .kind
            .crease()
            .and_then(|c| ids.iter().position(|&f| f == c.fold))
        {
            let a = angles[i].to_degrees().abs();
            least[k] = least[k].min(a);
            most[k] = most[k].max(a);
        }
    }
    eprintln!("fold across the folded edge: new creases {least:.1?} to {most:.1?}°");
    // Measured 61–96° after 0.5 s of settling: some hinges of the new creases lag.
    for k in 0..2 {
        assert!(least[k] > 45.0 && most[k] < 110.0, "{least:?} {most:?}");
    }
}

/// A fold line along the folded edge itself: both layers lie on one side of its plane, so
/// it meets no layer (it must not become a crease along the ridge).
#[test]
fn a_fold_line_along_the_folded_edge_meets_no_layer() {
    let mut sim = strip();
    run(&mut sim, 1.5);
    let along = sim.layer_creases(&LayerFold {
        from: [0.1, 0.0],
        to: [0.1, WIDTH],
        angle_deg: 90.0,
        layers: None,
    });
    match along {
        Err(SimError::Invalid(m)) => assert!(m.contains("meets no layer of the paper"), "{m}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn fold_lines_off_the_sheet_or_without_length_are_errors() {
    let sim = strip();
    let off = sim.layer_creases(&LayerFold {
        from: [0.15, 0.0],
        to: [0.25, WIDTH],
        angle_deg: 90.0,
        layers: None,
    });
    match off {
        Err(SimError::Invalid(m)) => assert!(m.contains("(0.25, 0.04) is not on the sheet"), "{m}"),
        other => panic!("{other:?}"),
    }
    let same = sim.layer_creases(&LayerFold {
        from: [0.15, 0.01],
        to: [0.15, 0.01],
        angle_deg: 90.0,
        layers: None,
    });
    match same {
        Err(SimError::Invalid(m)) => assert!(m.contains("same place"), "{m}"),
        other => panic!("{other:?}"),
    }
    let steep = sim.layer_creases(&LayerFold {
        from: [0.15, 0.0],
        to: [0.15, WIDTH],
        angle_deg: 181.0,
        layers: None,
    });
    assert!(matches!(steep, Err(SimError::Invalid(_))), "{steep:?}");
}
