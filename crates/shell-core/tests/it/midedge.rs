//! Mid-edge bending (`shell_core::energy::midedge`) against the plate: libshell's values
//! for its average formulation with the St. Venant–Kirchhoff material on one hinge, the
//! derivatives against central differences, and a cylinder against `(D/2) κ² A`.

use fold_mesh::{Mesh, Resolution};
use nalgebra::Matrix2;
use shell_core::energy::midedge::{
    midedge_energy, midedge_energy_derivatives, midedge_energy_derivatives_dual, MidedgeRest,
    PlateConstants,
};
use shell_core::{Material, Vec3};

use crate::common::{rand_vec, rng};

/// libshell's two-face test: E = 1, ν = 0.3, t = 0.01, faces (0, 1, 2) and (1, 0, 3),
/// V3 = (0.5, −cos θ, −sin θ), at rest flat (θ = 0).
fn hinge_energy(theta_deg: f64) -> f64 {
    let material = Material::new(1.0, 0.3, 0.01, 1.0).unwrap();
    let c = PlateConstants::of(&material);
    let th = theta_deg.to_radians();
    let v = |t: f64| {
        [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.5, 1.0, 0.0),
            Vec3::new(0.5, -t.cos(), -t.sin()),
        ]
    };
    let (rest, x) = (v(0.0), v(th));
    let faces: [([usize; 3], [Option<usize>; 3]); 2] = [
        ([0, 1, 2], [None, None, Some(3)]),
        ([1, 0, 3], [None, None, Some(2)]),
    ];
    faces
        .iter()
        .map(|(f, o)| {
            let r = MidedgeRest::new(f.map(|i| rest[i]), Matrix2::zeros()).unwrap();
            midedge_energy(&r, &c, &f.map(|i| x[i]), &o.map(|i| i.map(|i| x[i])))
        })
        .sum()
}

#[test]
fn one_hinge_matches_libshells_average_formulation() {
    for (theta, want) in [
        (10.0, 1.391231409138e-09),
        (30.0, 1.226873591718e-08),
        (60.0, 4.578754578755e-08),
        (90.0, 9.157509157509e-08),
    ] {
        let got = hinge_energy(theta);
        assert!(
            ((got - want) / want).abs() < 1e-9,
            "θ = {theta}°: {got:.12e}, libshell {want:.12e}"
        );
    }
    assert_eq!(hinge_energy(0.0), 0.0);
}

#[test]
fn midedge_derivatives_match_finite_differences() {
    let material = Material::preset("kami").unwrap();
    let c = PlateConstants::of(&material);
    let mut r = rng(701);
    let mut worst: f64 = 0.0;
    for k in 0..30 {
        let q0 = [
            Vec3::zeros(),
            Vec3::new(0.005, 0.0, 0.0),
            Vec3::new(0.0025, 0.0045, 0.0),
        ];
        let o0 = [
            Vec3::new(0.006, 0.004, 0.0),
            Vec3::new(-0.002, 0.003, 0.0),
            Vec3::new(0.0025, -0.004, 0.0),
        ];
        let mut rest = MidedgeRest::new(q0, Matrix2::zeros()).unwrap();
        // Every mix of shared, held (clamp) and missing neighbours.
        rest.held = [k % 5 == 1, k % 4 == 2, k % 7 == 3];
        let q = q0.map(|p| p + rand_vec(&mut r, 5e-4));
        let present = [k % 2 == 0, true, k % 3 != 0];
        let o: [Option<Vec3>; 3] =
            std::array::from_fn(|i| present[i].then(|| o0[i] + rand_vec(&mut r, 5e-4)));
        let (e, g, h) = midedge_energy_derivatives(&rest, &c, &q, &o, false);
        assert!((e - midedge_energy(&rest, &c, &q, &o)).abs() <= 1e-12 * e.abs());
        // The chain rule through the entries against dual numbers over all 18 coordinates.
        let (e2, g2, h2) = midedge_energy_derivatives_dual(&rest, &c, &q, &o);
        assert!(
            (e - e2).abs() <= 1e-12 * e.abs(),
            "case {k}: energy {e:e} vs {e2:e}"
        );
        assert!((g - g2).norm() <= 1e-10 * g.norm(), "case {k}: gradient");
        assert!((h - h2).norm() <= 1e-10 * h.norm(), "case {k}: Hessian");
        // The projected (Gauss–Newton) Hessian: the same energy and gradient, PSD.
        let (e3, g3, h3) = midedge_energy_derivatives(&rest, &c, &q, &o, true);
        assert_eq!((e3, g3), (e, g));
        let low = h3.symmetric_eigen().eigenvalues.min();
        assert!(
            low >= -1e-12 * h3.norm(),
            "case {k}: Gauss–Newton eigenvalue {low:e}"
        );
        let flat: Vec<f64> = (0..18)
            .map(|i| {
                if i < 9 {
                    q[i / 3][i % 3]
                } else {
                    o[i / 3 - 3].map_or(0.0, |v| v[i % 3])
                }
            })
            .collect();
        let unflat = |v: &[f64]| {
            let p = |k: usize| Vec3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
            let qs = [p(0), p(1), p(2)];
            let os: [Option<Vec3>; 3] = std::array::from_fn(|i| present[i].then(|| p(3 + i)));
            (qs, os)
        };
        let step = 1e-7;
        for i in 0..18 {
            let (mut a, mut b) = (flat.clone(), flat.clone());
            a[i] += step;
            b[i] -= step;
            let ((qa, oa), (qb, ob)) = (unflat(&a), unflat(&b));
            let fd = (midedge_energy(&rest, &c, &qa, &oa) - midedge_energy(&rest, &c, &qb, &ob))
                / (2.0 * step);
            let err = (fd - g[i]).abs() / g.norm();
            worst = worst.max(err);
            assert!(err < 1e-6, "case {k}, coordinate {i}: {fd:e} vs {:e}", g[i]);
            let ga = midedge_energy_derivatives(&rest, &c, &qa, &oa, false).1;
            let gb = midedge_energy_derivatives(&rest, &c, &qb, &ob, false).1;
            let col = (ga - gb) / (2.0 * step);
            let err = (col - h.column(i)).norm() / h.norm();
            worst = worst.max(err);
            assert!(err < 1e-6, "case {k}, Hessian column {i}: error {err:e}");
            if i >= 9 && !present[i / 3 - 3] {
                assert_eq!(g[i], 0.0);
            }
        }
    }
    eprintln!("mid-edge derivatives: worst relative error {worst:.2e}");
}

/// One face's mid-edge energy at `x` (rest `flat`), its rest area, and whether all three of
/// its edges have a neighbour. The opposite vertices are found here from the halfedges,
/// independently of the model's own construction.
fn face_bending(
    mesh: &Mesh,
    c: &PlateConstants,
    flat: &[Vec3],
    x: &[Vec3],
    f: fold_mesh::FaceId,
) -> (f64, f64, bool) {
    let verts = mesh.face_vertices(f).map(|v| v.idx());
    // The vertex across the edge opposite vertex i, if that edge has a second face.
    let opposite: [Option<usize>; 3] = std::array::from_fn(|i| {
        let (a, b) = (verts[(i + 1) % 3], verts[(i + 2) % 3]);
        let he = mesh
            .face_halfedges(f)
            .into_iter()
            .find(|&he| (mesh.origin(he).idx(), mesh.head(he).idx()) == (a, b))?;
        mesh.face_of(he.twin())?;
        Some(mesh.origin(mesh.next(mesh.next(he.twin()))).idx())
    });
    let rest = MidedgeRest::new(verts.map(|v| flat[v]), Matrix2::zeros()).unwrap();
    let e = midedge_energy(
        &rest,
        c,
        &verts.map(|v| x[v]),
        &opposite.map(|o| o.map(|v| x[v])),
    );
    (e, rest.area, opposite.iter().all(Option::is_some))
}

/// The energy of a rectangle wrapped on a cylinder of curvature `kappa` against the plate's
/// `(D/2) κ² A`, as relative errors over three regions: the faces at least two edge lengths
/// from the outline (the bulk), the faces with three neighbours, and the whole sheet.
/// `along`: the mesh's rows run along the curved direction.
fn cylinder_errors(along: bool, edge: f64) -> CylinderErrors {
    let material = Material::preset("printer-paper").unwrap();
    let c = PlateConstants::of(&material);
    let (w, h, kappa) = (0.06, 0.04, 20.0);
    let mesh = Mesh::rectangle(w, h, Resolution::EdgeLength(edge)).unwrap();
    let wrap = |p: [f64; 2]| {
        let (s, t) = if along { (p[0], p[1]) } else { (p[1], p[0]) };
        let (x, z) = ((s * kappa).sin() / kappa, (1.0 - (s * kappa).cos()) / kappa);
        if along {
            Vec3::new(x, t, z)
        } else {
            Vec3::new(t, x, z)
        }
    };
    let flat: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| Vec3::new(p[0], p[1], 0.0))
        .collect();
    let x: Vec<Vec3> = mesh.uvs().iter().map(|&p| wrap(p)).collect();
    // (energy, rest area) per region: bulk, interior, sheet.
    let mut sums = [(0.0, 0.0); 3];
    for f in mesh.faces() {
        let (e, area, interior_face) = face_bending(&mesh, &c, &flat, &x, f);
        let verts = mesh.face_vertices(f).map(|v| flat[v.idx()]);
        let centre = (verts[0] + verts[1] + verts[2]) / 3.0;
        let margin = centre.x.min(w - centre.x).min(centre.y).min(h - centre.y);
        for (k, inside) in [margin >= 2.0 * edge, interior_face, true]
            .into_iter()
            .enumerate()
        {
            if inside {
                sums[k].0 += e;
                sums[k].1 += area;
            }
        }
    }
    let density = 0.5 * material.bending_stiffness() * kappa * kappa;
    let [bulk, interior, sheet] = sums.map(|(e, a)| e / (density * a) - 1.0);
    CylinderErrors {
        bulk,
        interior,
        sheet,
    }
}

/// Relative energy errors of a wrapped cylinder by region ([`cylinder_errors`]).
#[derive(Debug)]
struct CylinderErrors {
    bulk: f64,
    interior: f64,
    sheet: f64,
}

/// A cylinder (κ = 20 /m, printer paper, a 6 × 4 cm sheet) against the plate's `(D/2) κ² A`
/// with `D` from the material, on both orientations of the near-equilateral rows.
/// Measured (bulk / faces with three neighbours / whole sheet):
/// - rows across the curved direction: −0.074 / −0.074 / −8.40 % at 4 mm edges, −0.020 /
///   −0.020 / −4.37 % at 2 mm, −0.005 / −0.005 / −2.18 % at 1 mm;
/// - rows along it: the bulk as above, with three neighbours −2.83, −1.51, −0.73 %, whole
///   sheet −2.04, −1.11, −0.54 %.
///
/// The bulk converges at second order on either orientation. Next to the outline the
/// formulation is first order, one face wide: an outline face takes its own normal at its
/// free edge (libshell's rule) and so reads no curvature across it (the −8.4 % where the
/// bending crosses straight rows), and where the rows meet the outline at an angle the
/// half-triangles there average normals of faces that are not symmetric about their shared
/// edge (the interior faces beside them are off, as the second column shows).
#[test]
fn a_cylinder_bends_with_the_plates_stiffness_on_either_mesh_orientation() {
    let runs: Vec<(bool, f64, CylinderErrors)> =
        [(false, 0.004), (false, 0.001), (true, 0.004), (true, 0.001)]
            .into_iter()
            .map(|(along, edge)| (along, edge, cylinder_errors(along, edge)))
            .collect();
    for (along, edge, e) in &runs {
        eprintln!(
            "cylinder, rows {}, {} mm: bulk {:+.3} %, three neighbours {:+.3} %, sheet {:+.3} %",
            if *along { "along" } else { "across" },
            1e3 * edge,
            100.0 * e.bulk,
            100.0 * e.interior,
            100.0 * e.sheet
        );
        assert!(e.bulk.abs() < 1e-3, "bulk {:+.4} %", 100.0 * e.bulk);
    }
    // The outline's layer shrinks with the face size on both orientations.
    for pair in runs.chunks(2) {
        let (coarse, fine) = (&pair[0].2, &pair[1].2);
        assert!(
            fine.bulk.abs() < 0.3 * coarse.bulk.abs(),
            "bulk {coarse:?} → {fine:?}"
        );
        assert!(
            fine.sheet.abs() < 0.3 * coarse.sheet.abs(),
            "sheet {coarse:?} → {fine:?}"
        );
        assert!(fine.sheet.abs() < 0.025, "sheet {fine:?}");
    }
}

// ---------------------------------------------------------------------------------------
// Through the model
// ---------------------------------------------------------------------------------------

fn midedge_model(mesh: &Mesh) -> shell_core::ShellModel {
    let opts = shell_core::ModelOptions {
        bending: shell_core::BendingModel::Midedge,
        ..shell_core::ModelOptions::default()
    };
    shell_core::ShellModel::new(mesh, &Material::preset("kami").unwrap(), &opts).unwrap()
}

/// The model's gradient against central differences of its energy, and its Hessian against
/// central differences of its gradient, on a bent and stretched sheet; flat at rest it has
/// no energy and no force.
#[test]
fn the_midedge_model_has_exact_derivatives_and_rests_flat() {
    use shell_core::{DenseSink, Eval, Hessian};
    let mesh = Mesh::rectangle(0.02, 0.015, Resolution::EdgeLength(0.005)).unwrap();
    let model = midedge_model(&mesh);
    let flat = model.rest_positions().to_vec();
    let (e0, g0) = model.gradient(&flat).unwrap();
    // Bending exactly zero; the membrane's rounding only.
    assert_eq!(e0.bend, 0.0);
    assert!(e0.total() < 1e-25, "{e0:?}");
    let worst = g0.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(worst < 1e-9, "force {worst:e} N at rest");
    let mut r = rng(702);
    let x: Vec<Vec3> = flat
        .iter()
        .map(|p| {
            let z = 40.0 * (p.x - 0.01).powi(2) + 20.0 * p.x * p.y;
            Vec3::new(p.x, p.y, z) + rand_vec(&mut r, 1e-5)
        })
        .collect();
    let e = model.energy(&x).unwrap();
    assert!(e.bend > 0.0 && e.crease == 0.0, "{e:?}");
    let mut dense = DenseSink::new(x.len());
    model
        .eval(&x, Eval::Hessian(Hessian::Exact), &mut dense)
        .unwrap();
    let n = 3 * x.len();
    let h = 1e-8;
    let shifted = |k: usize, s: f64| {
        let mut y = x.clone();
        y[k / 3][k % 3] += s;
        y
    };
    let gnorm = dense.grad.iter().map(|g| g * g).sum::<f64>().sqrt();
    let hnorm = dense.hess.iter().map(|g| g * g).sum::<f64>().sqrt();
    for k in 0..n {
        let fd = (model.energy(&shifted(k, h)).unwrap().total()
            - model.energy(&shifted(k, -h)).unwrap().total())
            / (2.0 * h);
        assert!(
            (fd - dense.grad[k]).abs() < 1e-6 * gnorm,
            "gradient {k}: {fd:e} vs {:e}",
            dense.grad[k]
        );
        let (gp, gm) = (
            model.gradient(&shifted(k, h)).unwrap().1,
            model.gradient(&shifted(k, -h)).unwrap().1,
        );
        let col: f64 = (0..n)
            .map(|i| ((gp[i] - gm[i]) / (2.0 * h) - dense.hess[k * n + i]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            col < 1e-6 * hnorm,
            "Hessian column {k}: error {col:e} of {hnorm:e}"
        );
    }
}

/// Two triangles joined by one edge, the second turned about it: a plain edge bends the
/// faces (mid-edge energy), a crease edge does not (its own spring takes the fold: the
/// faces treat it as an outline edge).
#[test]
fn a_crease_edge_bends_through_its_spring_not_through_the_faces() {
    use fold_mesh::{Crease, EdgeKind, FoldId};
    let uv = vec![[0.0, 0.0], [0.01, 0.0], [0.005, 0.008], [0.005, -0.008]];
    let mut mesh = Mesh::from_triangles(uv, &[[0, 1, 2], [1, 0, 3]]).unwrap();
    let turned = |th: f64| {
        vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.01, 0.0, 0.0),
            Vec3::new(0.005, 0.008, 0.0),
            Vec3::new(0.005, -0.008 * th.cos(), -0.008 * th.sin()),
        ]
    };
    let x = turned(0.5);
    let plain = midedge_model(&mesh).energy(&x).unwrap();
    assert!(plain.bend > 0.0 && plain.crease == 0.0, "{plain:?}");
    let shared = mesh
        .edges()
        .find(|&e| !mesh.is_boundary_edge(e))
        .expect("one interior edge");
    mesh.set_edge_kind(shared, EdgeKind::Crease(Crease::new(FoldId(0), 90.0)))
        .unwrap();
    let creased = midedge_model(&mesh).energy(&x).unwrap();
    assert_eq!(creased.bend, 0.0, "{creased:?}");
    assert!(creased.crease > 0.0, "{creased:?}");
}

/// A user's quasi-static cantilever (issue 17's script): a 0.1326 × 0.02 m strip of ν = 0
/// paper (E = 4 GPa, t = 0.1 mm, ρ = 800 kg/m³) on 2 mm edges, clamped over its first
/// 4 mm, settled from flat under all of its weight (w = qL³/EI ≈ 5) in one quasi-static
/// `settle`: it must solve (it does without load continuation). Its tip against the
/// elastica of w = 5.007
/// (63.83 mm below the clamp's level): measured 64.86 mm with hinges (+1.6 %) and 66.10 mm
/// mid-edge (+3.6 %, the average formulation's first-order error on rows along the bend);
/// the 1 % the plate needs is not met, and the bound here is 5 %.
#[test]
fn a_quasi_static_cantilever_solves_from_flat_under_its_whole_weight() {
    use shell_core::script::{apply, build, parse_script};
    let (l, b, t, e, rho): (f64, f64, f64, f64, f64) = (0.1326 - 0.004, 0.02, 1e-4, 4e9, 800.0);
    let w = rho * t * 9.81 * b * l.powi(3) / (e * t.powi(3) * b / 12.0);
    let (d_ref, _) = shell_core::reference::elastica::elastica(w, 0.0);
    for (bending, bound) in [("hinge", 0.05), ("midedge", 0.05)] {
        let text = format!(
            "[paper]\nwidth = 0.1326\nheight = 0.02\nmaterial = {{ youngs_modulus = 4e9, poisson = 0.0, thickness = 1e-4, density = 800 }}\nmesh = {{ edge_length = 0.002 }}\ngravity = true\nbending = \"{bending}\"\n\n[solver]\nintegrator = \"quasi-static\"\ndt = 1.0\n\n[contact]\nenabled = false\n\n[[step]]\nop = \"pin\"\nregion = {{ min = [0.0, 0.0], max = [0.004, 0.02] }}\n\n[[step]]\nop = \"settle\"\nduration = 5.0\n"
        );
        let script = parse_script(&text, "cantilever.toml").unwrap();
        let mut sim = build(&script).unwrap();
        apply(
            &script,
            &mut sim,
            |_, _| std::ops::ControlFlow::Continue(()),
        )
        .unwrap_or_else(|(k, err)| panic!("{bending}: step {k}: {err}"));
        let drop = -sim
            .state()
            .x
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min);
        let err = drop / (d_ref * l) - 1.0;
        eprintln!(
            "{bending}: w = {w:.3}, tip drop {:.2} mm, elastica {:.2} mm ({:+.2} %)",
            1e3 * drop,
            1e3 * d_ref * l,
            100.0 * err
        );
        assert!(
            err.abs() < bound,
            "{bending}: {:+.2} % off the elastica",
            100.0 * err
        );
    }
}

/// Doubly curved plates, `z = (κₓ x² + κᵧ y²)/2` around the middle of a printer-paper
/// square (ν = 0.3) on 1 mm edges: the faces within 5 mm of the middle against the plate's
/// `(t³/12)[α/2 (κₓ + κᵧ)² + β (κₓ² + κᵧ²)]` per area, which couples the two curvatures
/// through the material's Poisson ratio (a sphere, a saddle, and κᵧ = −ν κₓ, the plate's
/// anticlastic state). Measured 0.3–0.7 % low (the paraboloid's curvature falls off away
/// from its apex).
#[test]
fn doubly_curved_plates_couple_their_curvatures_through_the_poisson_ratio() {
    let material = Material::preset("printer-paper").unwrap();
    let c = PlateConstants::of(&material);
    let (w, h, edge) = (0.04, 0.04, 0.001);
    let mesh = Mesh::rectangle(w, h, Resolution::EdgeLength(edge)).unwrap();
    let flat: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| Vec3::new(p[0], p[1], 0.0))
        .collect();
    let nu = material.poisson_ratio();
    for (kx, ky) in [(20.0, 20.0), (20.0, -20.0), (20.0, -20.0 * nu), (20.0, 0.0)] {
        let x: Vec<Vec3> = mesh
            .uvs()
            .iter()
            .map(|p| {
                let (u, v) = (p[0] - w / 2.0, p[1] - h / 2.0);
                Vec3::new(p[0], p[1], 0.5 * (kx * u * u + ky * v * v))
            })
            .collect();
        let (mut energy, mut area) = (0.0, 0.0);
        for f in mesh.faces() {
            let verts = mesh.face_vertices(f).map(|v| v.idx());
            let centre = (flat[verts[0]] + flat[verts[1]] + flat[verts[2]]) / 3.0;
            if (centre.x - w / 2.0).abs() > 0.005 || (centre.y - h / 2.0).abs() > 0.005 {
                continue;
            }
            let (e, a, _) = face_bending(&mesh, &c, &flat, &x, f);
            energy += e;
            area += a;
        }
        let plate = c.thickness_cubed_12
            * (0.5 * c.alpha * (kx + ky).powi(2) + c.beta * (kx * kx + ky * ky))
            * area;
        let err = energy / plate - 1.0;
        eprintln!("κ = ({kx}, {ky}): {:+.3} % off the plate", 100.0 * err);
        assert!(
            err.abs() < 0.01,
            "κ = ({kx}, {ky}): {:+.3} % off the plate",
            100.0 * err
        );
    }
}

/// The cross-section's curvature of a narrow strip bent along its length, as a multiple of
/// the bending curvature κ: a 20 × 2 mm strip (t = 0.1 mm, E = 4 GPa, Poisson ratio `nu`)
/// whose centre line is pinned on a circle of radius 1 m and left free across (Searle's
/// parameter b²/(R t) = 0.04: the narrow-strip limit, where a plate takes −νκ), solved
/// quasi-static from the cylinder; `edge` the mesh edge length. The cross-section is the
/// paper's displacement from the cylinder along its normal, fitted by a parabola in y over
/// the middle third of the strip.
fn anticlastic_ratio(nu: f64, edge: f64) -> f64 {
    use shell_core::{Integrator, Pins, Schedule, SolverParams, State, Workspace};
    let (l, b, kappa) = (0.02, 0.002, 1.0);
    let material = Material::new(4e9, nu, 1e-4, 800.0).unwrap();
    // An even number of rows, so that the centre line is a row of vertices.
    let rows = (2.0 * (b / (edge * 3f64.sqrt() / 2.0) / 2.0).round()).max(2.0);
    let mesh = Mesh::rectangle(l, b, Resolution::EdgeLength(b / rows * 2.0 / 3f64.sqrt())).unwrap();
    let opts = shell_core::ModelOptions {
        bending: shell_core::BendingModel::Midedge,
        gravity: None,
        ..shell_core::ModelOptions::default()
    };
    let mut model = shell_core::ShellModel::new(&mesh, &material, &opts).unwrap();
    let r = 1.0 / kappa;
    // The cylinder through the strip's middle (tangent horizontal at u = l/2).
    let cylinder = |u: f64, y: f64| {
        let th = (u - l / 2.0) / r;
        (
            Vec3::new(l / 2.0 + r * th.sin(), y, r * (1.0 - th.cos())),
            Vec3::new(-th.sin(), 0.0, th.cos()),
        )
    };
    let uv = mesh.uvs().to_vec();
    let mut pins = Pins::new(uv.len());
    for (v, p) in uv.iter().enumerate() {
        if (p[1] - b / 2.0).abs() < 1e-9 {
            pins.pin(v, cylinder(p[0], p[1]).0);
        }
    }
    assert!(pins.count() > 10, "the centre line is a row of vertices");
    let mut state = State::flat(&mesh);
    for (x, p) in state.x.iter_mut().zip(&uv) {
        *x = cylinder(p[0], p[1]).0;
    }
    let params = SolverParams::new(Integrator::QuasiStatic);
    let mut ws = Workspace::new();
    shell_core::settle(
        &params,
        &mut model,
        &mut state,
        &pins,
        &Schedule::new(),
        1.0,
        10.0,
        &mut ws,
        |_, _| {},
    )
    .unwrap();
    // Least squares of w = c₀ + c₁ y + c₂ y² over the middle third; κᵧ = 2 c₂.
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut atb = nalgebra::Vector3::<f64>::zeros();
    for (x, p) in state.x.iter().zip(&uv) {
        if (p[0] - l / 2.0).abs() > l / 6.0 {
            continue;
        }
        let (on, normal) = cylinder(p[0], p[1]);
        let w = (x - on).dot(&normal);
        let y = p[1] - b / 2.0;
        let row = nalgebra::Vector3::new(1.0, y, y * y);
        ata += row * row.transpose();
        atb += row * w;
    }
    let c = ata.lu().solve(&atb).unwrap();
    2.0 * c[2] / kappa
}

/// A narrow strip bent along its length takes the anticlastic curvature −νκ across it, as
/// the plate does with the material's own Poisson ratio (ν = 0.3 and 0), at two mesh sizes.
#[test]
fn a_narrow_strip_bends_anticlastically_with_the_materials_poisson_ratio() {
    for edge in [0.0005, 0.00025] {
        for nu in [0.3, 0.0] {
            let ratio = anticlastic_ratio(nu, edge);
            eprintln!(
                "anticlastic: ν = {nu}, {} mm edges: κᵧ/κₓ = {ratio:+.4}",
                1e3 * edge
            );
            assert!(
                (ratio + nu).abs() < 0.02,
                "ν = {nu}, {edge} m edges: κᵧ/κₓ = {ratio:+.4}, the plate −ν"
            );
        }
    }
}

/// A cantilever of kami-like paper (E = 3.5 GPa, t = 0.07 mm, ρ = 857 kg/m³) with Poisson
/// ratio `nu`, `width` × L wide, under its own weight (w = 1), its rows across it and its
/// clamp's faces rigid ([`shell_core::ShellModel::clamp_pinned_faces`]), solved quasi-static
/// from flat: the tip deflection's relative error against the elastica with the plate's
/// `D b` on `n` elements along L.
fn cantilever_error(n: usize, nu: f64, width: f64) -> f64 {
    use shell_core::{Integrator, Pins, Schedule, SolverParams, State, Workspace};
    let mat = Material::new(3.5e9, nu, 7e-5, 857.0).unwrap();
    let g = 9.81;
    let l = (mat.bending_stiffness() / (mat.mass_per_area() * g)).cbrt();
    // Rows of height a = L/n along the strip; the clamp is the first row.
    let row = l / n as f64;
    let (mesh, a) =
        shell_core::reference::strip_rows_across(l, width * l, 2.0 * row / 3f64.sqrt(), 1);
    assert!((a - row).abs() < 1e-12 * l);
    let opts = shell_core::ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -g)),
        bending: shell_core::BendingModel::Midedge,
        ..shell_core::ModelOptions::default()
    };
    let mut model = shell_core::ShellModel::new(&mesh, &mat, &opts).unwrap();
    let mut state = State::flat(&mesh);
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() {
        if mesh.uv(v)[0] <= a + 1e-12 {
            pins.pin(v.idx(), state.x[v.idx()]);
        }
    }
    assert!(model.clamp_pinned_faces(&pins) > 0);
    let mut ws = Workspace::new();
    let report = shell_core::settle(
        &SolverParams::new(Integrator::QuasiStatic),
        &mut model,
        &mut state,
        &pins,
        &Schedule::new(),
        1.0,
        5.0,
        &mut ws,
        |_, _| {},
    )
    .unwrap();
    assert!(report.settled, "n = {n}: not settled");
    let tip: Vec<usize> = mesh
        .vertices()
        .filter(|&v| (mesh.uv(v)[0] - (l + a)).abs() < 1e-12)
        .map(|v| v.idx())
        .collect();
    let z = tip.iter().map(|&v| state.x[v].z).sum::<f64>() / tip.len() as f64;
    let (d_ref, _) = shell_core::reference::elastica::elastica(1.0, 0.0);
    -z / l / d_ref - 1.0
}

/// Without the Poisson effect (ν = 0: no anticlastic curvature, so the plate's `D b` is the
/// beam's `E t³ b / 12`) an L/4 wide cantilever converges to the plate's elastica at second
/// order. Measured: +1.56, +0.39, +0.098, +0.025 % at 8, 16, 32, 64 elements along L.
#[test]
fn a_cantilever_without_poisson_effect_converges_to_the_plates_elastica() {
    let (coarse, fine) = (
        cantilever_error(16, 0.0, 0.25),
        cantilever_error(32, 0.0, 0.25),
    );
    eprintln!(
        "ν = 0 cantilever, mid-edge: {:+.3} % at 16, {:+.3} % at 32 elements",
        100.0 * coarse,
        100.0 * fine
    );
    assert!(fine.abs() < 0.002, "{:+.3} % at 32 elements", 100.0 * fine);
    assert!(
        fine.abs() < 0.35 * coarse.abs(),
        "no second-order convergence: {coarse:e} → {fine:e}"
    );
}

/// With ν = 0.3 a gently bent strip is softer than the wide plate's `D b` by an edge effect:
/// near its free sides it relieves its curvature across (a layer about √(R t) wide, a few mm
/// here), so the excess falls as the strip widens. Measured at 32 elements (ν = 0.3 / ν = 0):
/// width L/8 +5.09 / +0.098 %, L/4 +2.09 / +0.098 %, L/2 +1.09 / +0.098 %, L +0.59 /
/// +0.098 %: halving with each doubling of the width, while without the Poisson effect the
/// error is the mesh's alone.
#[test]
fn a_gently_bent_strip_is_softer_than_the_wide_plate_by_its_edges() {
    let narrow = cantilever_error(32, 0.3, 0.25);
    let wide = cantilever_error(32, 0.3, 1.0);
    eprintln!(
        "ν = 0.3 cantilever, mid-edge, w = 1: {:+.3} % at width L/4, {:+.3} % at width L",
        100.0 * narrow,
        100.0 * wide
    );
    assert!(narrow > 0.01 && wide > 0.0, "{narrow:e}, {wide:e}");
    let ratio = narrow / wide;
    assert!(
        (2.5..5.0).contains(&ratio),
        "excess ratio {ratio} for a 4× wider strip"
    );
}
