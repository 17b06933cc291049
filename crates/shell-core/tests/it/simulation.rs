//! The folding engine: surgery is energy-neutral, folds reach their targets, state follows.

use fold_mesh::FoldId;
use fold_mesh::{Mesh, Resolution};
use shell_core::Eval;
use shell_core::{
    energy::AngleParam, CreaseAngles, CreaseLine, GradientSink, Integrator, Material, ModelOptions,
    Ramp, SimError, Simulation, SolverParams, SurgeryError,
};

fn sim(integrator: Integrator) -> Simulation {
    let mesh = Mesh::rectangle(0.1, 0.1, Resolution::EdgeLength(0.01)).unwrap();
    Simulation::new(
        mesh,
        Material::preset("kami").unwrap(),
        ModelOptions::default(),
        SolverParams::new(integrator),
    )
    .unwrap()
}

fn energy_and_forces(s: &Simulation) -> (f64, Vec<f64>) {
    let mut g = GradientSink::new(s.mesh().n_vertices());
    let e = s
        .model()
        .eval(&s.state().x, Eval::Gradient, &mut g)
        .unwrap();
    (e.total(), g.grad)
}

/// Folds `creases` (cut now, ramped over 1 s), checks the mesh, and counts the vertices that
/// the cut moved in material space.
fn cut_counting_moves(s: &mut Simulation, creases: &[CreaseLine]) -> usize {
    let before = s.mesh().uvs().to_vec();
    s.fold(creases, 1.0, Ramp::Linear, AngleParam::Theta)
        .unwrap();
    s.mesh().validate().unwrap();
    before
        .iter()
        .zip(s.mesh().uvs())
        .filter(|(a, b)| a != b)
        .count()
}

#[test]
fn cutting_a_crease_into_a_flat_sheet_changes_no_energy_or_force() {
    let mut s = sim(Integrator::BackwardEuler);
    let (e0, _) = energy_and_forces(&s);
    s.fold(
        &[CreaseLine {
            from: [0.0, 0.031],
            to: [0.1, 0.077],
            angle_deg: 90.0,
        }],
        1.0,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    s.mesh().validate().unwrap();
    let (e1, g1) = energy_and_forces(&s);
    // Positions equal material coordinates up to the rounding of each face's inverse.
    assert!(e0 <= 1e-20, "{e0}");
    // New vertices are interpolated in floating point: rounding-level strain only.
    let d = s.model().material().bending_stiffness();
    assert!(e1 <= 1e-12 * d * 0.01, "energy {e1}");
    let m = s.model().material();
    let membrane_scale = m.youngs_modulus() * m.thickness() * 0.01;
    let fmax = g1.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(fmax <= 1e-12 * membrane_scale, "forces {fmax} N");
}

/// A fold cut into flat paper moves the vertices it passes closely onto itself (no slivers),
/// and that is energy-neutral too: the faces around a moved vertex keep one affine map.
#[test]
fn moving_vertices_onto_a_crease_in_flat_paper_is_energy_neutral() {
    let mut s = sim(Integrator::BackwardEuler);
    // Tilted and shifted, so that the flat sheet's positions are not its material coordinates.
    let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.7);
    let x: Vec<_> = s
        .state()
        .x
        .iter()
        .map(|p| rot * p + shell_core::Vec3::new(0.01, 0.02, 0.03))
        .collect();
    let v = vec![shell_core::Vec3::zeros(); x.len()];
    s.set_state(x, v).unwrap();
    let (e0, _) = energy_and_forces(&s);
    let moved = cut_counting_moves(
        &mut s,
        &[
            CreaseLine {
                from: [0.0, 0.0],
                to: [0.1, 0.1],
                angle_deg: 90.0,
            },
            CreaseLine {
                from: [0.0, 0.1],
                to: [0.1, 0.0],
                angle_deg: -90.0,
            },
        ],
    );
    assert!(moved > 0, "no vertex moved onto the diagonals");
    let (e1, g1) = energy_and_forces(&s);
    let d = s.model().material().bending_stiffness();
    assert!(
        e0 <= 1e-12 * d * 0.01 && e1 <= 1e-12 * d * 0.01,
        "energy {e0} → {e1}"
    );
    let m = s.model().material();
    let membrane_scale = m.youngs_modulus() * m.thickness() * 0.01;
    let fmax = g1.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(fmax <= 1e-12 * membrane_scale, "forces {fmax} N");
    eprintln!("{moved} vertices moved onto the creases; E {e0:.2e} → {e1:.2e} J, largest force {fmax:.2e} N");
}

#[test]
fn cutting_a_crease_into_curled_paper_at_rest_changes_no_energy_or_force() {
    // Curled paper (the paper's curved sheets): rolled onto a cylinder of radius 8 cm, the
    // curl made the rest shape, a crease folded in, at rest; then a second crease is cut.
    let mut s = sim(Integrator::QuasiStatic);
    let r = 0.08;
    let x: Vec<_> = s
        .state()
        .x
        .iter()
        .map(|p| shell_core::Vec3::new(r * (p.x / r).sin(), p.y, r * (1.0 - (p.x / r).cos())))
        .collect();
    let v = vec![shell_core::Vec3::zeros(); x.len()];
    s.set_state(x, v).unwrap();
    s.set_plain_rest_angles_to_current().unwrap();
    s.pin_where(|p| p[1] < 0.02);
    s.fold(
        &[CreaseLine {
            from: [0.0, 0.05],
            to: [0.1, 0.06],
            angle_deg: 60.0,
        }],
        0.3,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    assert!(s.settle(0.1, 5.0, |_, _| {}).unwrap().settled);
    let (e0, g0) = energy_and_forces(&s);
    let m = s.model().material();
    let scale = m.youngs_modulus() * m.thickness() * 0.01; // membrane force of unit strain on an element
    let f0 = g0.iter().fold(0.0f64, |a, g| a.max(g.abs()));
    let moved = cut_counting_moves(
        &mut s,
        &[CreaseLine {
            from: [0.02, 0.0],
            to: [0.08, 0.1],
            angle_deg: -45.0,
        }],
    );
    // Curved faces: the cut may not move a vertex (that would change rest lengths).
    assert_eq!(moved, 0, "vertices of curved paper moved");
    let (e1, g1) = energy_and_forces(&s);
    let f1 = g1.iter().fold(0.0f64, |a, g| a.max(g.abs()));
    eprintln!("cut into curled paper: E {e0:.3e} → {e1:.3e} J, largest force {f0:.2e} → {f1:.2e} N (element scale {scale:.2e} N)");
    assert!(
        (e1 - e0).abs() <= 1e-12 * scale * 0.01 + 1e-9 * e0,
        "energy {e0} → {e1}"
    );
    assert!(f1 <= f0.max(1e-9 * scale) * 10.0, "forces {f0} → {f1}");
}

#[test]
fn cutting_a_crease_into_stressed_paper_keeps_its_energy() {
    // Curved paper at equilibrium with energy in it: a folded sheet whose free middle is
    // buckled between two pinned strips moved 5 mm closer each, settled quasi-statically.
    let mut s = sim(Integrator::QuasiStatic);
    s.fold(
        &[CreaseLine {
            from: [0.0, 0.05],
            to: [0.1, 0.05],
            angle_deg: 40.0,
        }],
        0.0,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    let x: Vec<_> = s
        .state()
        .x
        .iter()
        .map(|p| {
            let u = p.x;
            if u < 0.011 {
                shell_core::Vec3::new(u + 0.005, p.y, 0.0)
            } else if u > 0.089 {
                shell_core::Vec3::new(u - 0.005, p.y, 0.0)
            } else {
                let w = (u - 0.011) / 0.078;
                shell_core::Vec3::new(
                    0.016 + 0.068 * w,
                    p.y,
                    0.012 * (std::f64::consts::PI * w).sin(),
                )
            }
        })
        .collect();
    let v = vec![shell_core::Vec3::zeros(); x.len()];
    s.set_state(x, v).unwrap();
    s.pin_where(|p| p[0] < 0.011 || p[0] > 0.089);
    let rep = s.settle(0.1, 5.0, |_, _| {}).unwrap();
    assert!(rep.settled, "residual {}", rep.last.residual);
    let free_force = |s: &Simulation, g: &[f64]| {
        (0..s.mesh().n_vertices())
            .filter(|&v| !s.pins().is_pinned(v))
            .map(|v| (g[3 * v].powi(2) + g[3 * v + 1].powi(2) + g[3 * v + 2].powi(2)).sqrt())
            .fold(0.0f64, f64::max)
    };
    let (e0, g0) = energy_and_forces(&s);
    let before = free_force(&s, &g0);
    assert!(e0 > 1e-7, "the buckled sheet holds energy: {e0}");
    // Force scale: the pins' reactions.
    let scale = g0.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    s.fold(
        &[CreaseLine {
            from: [0.03, 0.0],
            to: [0.07, 0.1],
            angle_deg: -30.0,
        }],
        1.0,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    s.mesh().validate().unwrap();
    let (e1, g1) = energy_and_forces(&s);
    let after = free_force(&s, &g1);
    eprintln!(
        "cut into buckled paper: E {e0:.9e} → {e1:.9e} J; largest net force on a free vertex {before:.2e} → {after:.2e} N (reactions up to {scale:.2e} N)"
    );
    assert!(
        (e1 - e0).abs() <= 1e-9 * e0,
        "energy changed from {e0} to {e1}"
    );
    // Forces are not kept here, and cannot be with linear elements: a vertex inserted where
    // membrane stress or bending moment jumps between elements takes its share of their
    // nodal forces (up to ~10 % of the reactions in this run). The next step re-balances.
    assert!(after.is_finite());
}

#[test]
fn folds_reach_their_target_through_the_engine() {
    let mut s = sim(Integrator::QuasiStatic);
    s.pin_where(|p| p[1] < 0.02);
    s.fold(
        &[CreaseLine {
            from: [0.0, 0.05],
            to: [0.1, 0.05],
            angle_deg: -90.0,
        }],
        1.0,
        Ramp::Smoothstep,
        AngleParam::Theta,
    )
    .unwrap();
    let rep = s.settle(0.1, 5.0, |_, _| {}).unwrap();
    assert!(rep.settled);
    let angles = s.model().angles(&s.state().x);
    let creases: Vec<f64> = s
        .model()
        .hinges()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.kind.is_crease())
        .map(|(i, _)| angles[i].to_degrees())
        .collect();
    assert!(!creases.is_empty());
    for a in &creases {
        assert!((a + 90.0).abs() < 0.5, "crease at {a}°");
    }
}

/// Crease angles by fold, in degrees: (fold id, mean measured angle, rest angle).
fn fold_angles(s: &Simulation) -> Vec<(u32, f64, f64)> {
    let angles = s.model().angles(&s.state().x);
    let mut by_fold: std::collections::BTreeMap<u32, (f64, f64, usize)> = Default::default();
    for (i, h) in s.model().hinges().iter().enumerate() {
        if let Some(c) = h.kind.crease() {
            let e = by_fold.entry(c.fold.0).or_default();
            e.0 += angles[i].to_degrees();
            e.1 += s.model().rest_angles()[i].to_degrees();
            e.2 += 1;
        }
    }
    by_fold
        .into_iter()
        .map(|(f, (a, r, n))| (f, a / n as f64, r / n as f64))
        .collect()
}

/// A folding sequence on the flat sheet: two parallel creases fold to 90°, then the first
/// reverses to −90° while the second holds, then the second unfolds. Each stage ends with
/// the named creases at their new angles and the others where they were.
#[test]
fn a_folding_sequence_folds_reverses_and_unfolds_creases_by_fold_id() {
    let mut s = sim(Integrator::QuasiStatic);
    s.pin_where(|p| p[1] < 0.02);
    let ids = s
        .fold(
            &[
                CreaseLine {
                    from: [0.0, 0.035],
                    to: [0.1, 0.035],
                    angle_deg: 90.0,
                },
                CreaseLine {
                    from: [0.0, 0.07],
                    to: [0.1, 0.07],
                    angle_deg: 90.0,
                },
            ],
            0.5,
            Ramp::Smoothstep,
            AngleParam::Theta,
        )
        .unwrap();
    assert_eq!(ids, vec![FoldId(0), FoldId(1)]);
    let stage = |s: &mut Simulation, expect: [f64; 2], what: &str| {
        let rep = s.settle(0.1, 6.0, |_, _| {}).unwrap();
        assert!(rep.settled, "{what}: not settled");
        let got = fold_angles(s);
        assert_eq!(got.len(), 2, "{what}: {got:?}");
        for (k, &(f, a, r)) in got.iter().enumerate() {
            assert!(
                (r - expect[k]).abs() < 1e-9,
                "{what}: fold {f} rests at {r}°"
            );
            assert!(
                (a - expect[k]).abs() < 0.5,
                "{what}: fold {f} at {a}°, target {}°",
                expect[k]
            );
        }
    };
    stage(&mut s, [90.0, 90.0], "folded");
    let n = s
        .fold_creases(
            &[FoldId(0)],
            &CreaseAngles::Degrees(vec![-90.0]),
            0.5,
            Ramp::Smoothstep,
            AngleParam::Theta,
        )
        .unwrap();
    assert!(n > 0);
    stage(&mut s, [-90.0, 90.0], "first reversed");
    s.fold_creases(
        &[FoldId(1)],
        &CreaseAngles::Percent(0.0),
        0.5,
        Ramp::Smoothstep,
        AngleParam::Theta,
    )
    .unwrap();
    stage(&mut s, [-90.0, 0.0], "second unfolded");
    // Percentages are of the angle each crease was cut with.
    s.fold_creases(
        &[FoldId(0), FoldId(1)],
        &CreaseAngles::Percent(50.0),
        0.5,
        Ramp::Smoothstep,
        AngleParam::Theta,
    )
    .unwrap();
    stage(&mut s, [45.0, 45.0], "both at half");
}

#[test]
fn bad_folding_sequence_steps_are_errors_that_schedule_nothing() {
    let mut s = sim(Integrator::BackwardEuler);
    s.fold(
        &[CreaseLine {
            from: [0.0, 0.05],
            to: [0.1, 0.05],
            angle_deg: 90.0,
        }],
        0.5,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    let before = s.schedule().clone();
    let cases: Vec<(Vec<FoldId>, CreaseAngles, &str)> = vec![
        (
            vec![FoldId(3)],
            CreaseAngles::Percent(100.0),
            "fold 3 has no crease",
        ),
        (
            vec![FoldId(0), FoldId(0)],
            CreaseAngles::Percent(100.0),
            "fold 0 is named twice",
        ),
        (
            vec![FoldId(0)],
            CreaseAngles::Degrees(vec![190.0]),
            "fold 0: angle 190",
        ),
        (
            vec![FoldId(0)],
            CreaseAngles::Degrees(vec![10.0, 20.0]),
            "2 angles for 1 folds",
        ),
        (vec![FoldId(0)], CreaseAngles::Percent(120.0), "percent 120"),
    ];
    for (folds, angles, needle) in cases {
        let e = s
            .fold_creases(&folds, &angles, 1.0, Ramp::Linear, AngleParam::Theta)
            .unwrap_err();
        assert!(
            matches!(e, SimError::Invalid(_)) && e.to_string().contains(needle),
            "{e}"
        );
        assert_eq!(s.schedule(), &before, "{needle}: the schedule changed");
    }
}

#[test]
fn bad_folds_are_errors_that_name_the_crease() {
    let mut s = sim(Integrator::BackwardEuler);
    let e = s
        .fold(
            &[CreaseLine {
                from: [0.0, 0.0],
                to: [0.2, 0.1],
                angle_deg: 90.0,
            }],
            1.0,
            Ramp::Linear,
            AngleParam::Theta,
        )
        .unwrap_err();
    assert!(
        e.to_string().contains("crease 0") && e.to_string().contains("(0.2, 0.1)"),
        "{e}"
    );
    let e = s
        .fold(
            &[CreaseLine {
                from: [0.0, 0.0],
                to: [0.1, 0.1],
                angle_deg: 200.0,
            }],
            1.0,
            Ramp::Linear,
            AngleParam::Theta,
        )
        .unwrap_err();
    assert!(e.to_string().contains("200"), "{e}");
    assert_eq!(s.topology_version(), 0);
}

#[test]
fn a_vertex_off_the_sheet_is_an_error_that_names_the_point_and_keeps_the_mesh() {
    let mut s = sim(Integrator::BackwardEuler);
    let faces = s.mesh().n_faces();
    let e = s.add_vertex([0.25, 0.05]).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::Vertex {
                at: [0.25, 0.05],
                source: SurgeryError::Mesh(_)
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with("vertex at (0.25, 0.05) m: "),
        "{e}"
    );
    assert_eq!((s.mesh().n_faces(), s.topology_version()), (faces, 0));
    let v = s.add_vertex([0.0333, 0.0555]).unwrap();
    assert_eq!(s.mesh().uv(v), [0.0333, 0.0555]);
    assert_eq!(s.topology_version(), 1);
}
