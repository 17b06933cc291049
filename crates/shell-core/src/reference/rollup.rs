//! Roll-up of a strip by a prescribed end rotation φ: a strip clamped at one end (two
//! columns of vertices) whose other end (two columns) is carried rigidly along the circular
//! arc of curvature φ/L, rotating by φ. A uniform moment bends the strip into that arc, so
//! the reaction moment at the end is `D_eff b φ / L` and the elastic energy
//! `D_eff b φ² / (2L)`; at φ = 2π the strip closes into a circle of radius L/2π.
//!
//! `D_eff` is the plate stiffness D (`EI = D·b`): at φ = 2π the kami
//! strip (width 25 mm, R = 16 mm, t = 0.07 mm) has a Searle parameter b²/(R t) ≈ 560, the
//! wide-plate limit, where anticlastic curvature is confined to the edges and the strip
//! bends cylindrically (`tests/it/cylinder.rs` calibrates the hinges to D there). A narrow
//! strip meshed with its rows along it would bend with [`FREE_STRIP_STIFFNESS`]` · D` under
//! hinges (their own limit, not the paper's); the errors against that are reported too
//! (`moment_vs_8_9d`, `energy_vs_8_9d`).
//!
//! The strip is meshed with its rows across it ([`Rows::Across`]; [`run_on`] takes the
//! other way too) and each clamp is one element long; the clamps' faces are rigid, so the
//! hinges along their edges own only their free face ([`ShellModel::clamp_pinned_faces`]):
//! weighted like interior hinges they made the strip soft by about half an element per
//! clamp (on 30 elements: moment 2.9 % low, energy 2.8 % low; re-weighted 0.05 % and 0.15 %).
//!
//! The end rotation ramps linearly over the first second (pins follow moving targets);
//! quasi-static runs take load increments of dt and then settle, dynamic runs settle within
//! [`MAX_TIME`] s.

use super::{
    pin_where, rectangle, rel, strip_rows_across, whole_steps, Config, Meter, Outcome, Run,
    FREE_STRIP_STIFFNESS,
};
use fold_mesh::Mesh;

use crate::{step, Integrator, Material, Schedule, ShellModel, State, Vec3, Workspace};

/// Simulated time a dynamic run may take to come to rest (s).
pub const MAX_TIME: f64 = 6.0;

/// The free length of the strip (m).
pub const LENGTH: f64 = 0.1;

/// The strip's width (m).
pub const WIDTH: f64 = 0.025;

/// Where the rest point (`u`, `y`) goes when the strip from the clamp's inner column at
/// `u = start` to `start + L` is bent to the arc of turning `phi` (points before `start`:
/// inside the clamp; past `start + L`: inside the end grip).
fn arc(u: f64, y: f64, phi: f64, start: f64) -> Vec3 {
    let s = u - start;
    if phi.abs() < 1e-12 {
        return Vec3::new(u, y, 0.0);
    }
    let r = LENGTH / phi;
    let along = s.clamp(0.0, LENGTH);
    let th = along / r;
    let p = Vec3::new(start + r * th.sin(), y, r * (1.0 - th.cos()));
    // Rigid continuation along the tangent beyond either end.
    p + (s - along) * Vec3::new(th.cos(), 0.0, th.sin())
}

/// How the strip's rows of equilateral triangles run.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Rows {
    /// Across the strip (the default): a column of edges lies along every generator of the
    /// bent cylinder, so the mesh can take the exact cylindrical shape (a prism, every face
    /// unstrained, all the turning at the column edges, the diagonals flat) and the hinge
    /// energy of that shape is exactly `D κ²/2` per area, up to the outline. What is left to
    /// measure is the solver, the calibration `k = D/6` and the clamps.
    #[default]
    Across,
    /// Along the strip (what [`fold_mesh::Mesh::rectangle`] gives a long rectangle): every
    /// edge direction carries some of the bending, the chord faces cannot all lie on the
    /// cylinder, and the outline edges carry no hinge (an outline triangle keeps 8/9 of its
    /// energy in this direction). Measured on 30 elements: energy 2.0 % low, moment 1.4 %
    /// low, both O(element size).
    Along,
}

/// The strip, clamps included, for target edge length `edge`: the mesh and the length of
/// one element along the strip (each clamp is one element long).
fn strip_mesh(rows: Rows, edge: f64) -> (Mesh, f64) {
    match rows {
        Rows::Along => {
            // WIDTH in whole rows: the rectangle mesher would otherwise squeeze or stretch
            // its rows to fit (by up to half a row), and the hinge energy is sensitive to
            // that: on 30 elements along L, 9 rows where 8.66 fit made the strip 2 % stiffer,
            // on 31 elements 2.5 % softer, on 29 elements 8.6 % softer (bending energy at
            // φ = 2π against D·b·φ²/2L).
            let h = LENGTH / (LENGTH / edge).round().max(2.0);
            let b = whole_steps(WIDTH, h * 3f64.sqrt() / 2.0);
            (rectangle(LENGTH + 2.0 * h, b, h), h)
        }
        Rows::Across => strip_rows_across(LENGTH, WIDTH, edge, 2),
    }
}

/// The reference reaction moment and energy for turning `phi` (N·m, J), with D and with
/// 8/9 D, for the strip of width `b`.
pub fn reference(phi: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    let d = Material::preset("kami").expect("kami").bending_stiffness();
    let at = |k: f64| (k * b * phi / LENGTH, k * b * phi * phi / (2.0 * LENGTH));
    (at(d), at(FREE_STRIP_STIFFNESS * d))
}

/// Runs the roll-up to turning `phi` at `config` on rows across the strip ([`Rows::Across`]).
/// Errors: `moment`, `energy` (against D; both are the headline), `moment_vs_8_9d`,
/// `energy_vs_8_9d`, and `circle` (largest distance of a free vertex from the arc of radius
/// L/φ, over L).
pub fn run(phi: f64, config: &Config) -> Run {
    run_on(phi, config, Rows::Across)
}

/// [`run`] with the strip's rows running as `rows` says. The clamps' faces are pinned rigid
/// and their hinges re-weighted ([`ShellModel::clamp_pinned_faces`]).
pub fn run_on(phi: f64, config: &Config, rows: Rows) -> Run {
    let mut meter = Meter::start();
    let mat = Material::preset("kami").expect("kami");
    let (mesh, h) = strip_mesh(rows, config.edge_length);
    let b = mesh.uv_bounds().1[1];
    let mut model = ShellModel::new(&mesh, &mat, &config.model_options()).expect("model");
    let mut state = State::flat(&mesh);
    let tol = 1e-9 * LENGTH;
    let mut pins = pin_where(&mesh, |p| p[0] <= h + tol || p[0] >= LENGTH + h - tol);
    let grip: Vec<usize> = mesh
        .vertices()
        .filter(|&v| mesh.uv(v)[0] >= LENGTH + h - tol)
        .map(|v| v.idx())
        .collect();
    let uv = mesh.uvs().to_vec();
    model.clamp_pinned_faces(&pins);
    let params = config.params();
    let mut ws = Workspace::new();
    let sched = Schedule::new();
    let mut outcome = Outcome::Stable;
    // Ramp the end rotation over one second.
    while state.t < 1.0 - 1e-9 && outcome == Outcome::Stable {
        let dt = config.dt.min(1.0 - state.t);
        let a = phi * ((state.t + dt) / 1.0).min(1.0);
        for &v in &grip {
            pins.pin(v, arc(uv[v][0], uv[v][1], a, h));
        }
        match step(&params, &mut model, &mut state, &pins, &sched, dt, &mut ws) {
            Ok(d) => meter.add(&d),
            Err(e) => outcome = Outcome::Diverged(e.to_string()),
        }
    }
    if outcome == Outcome::Stable {
        let quasi = config.integrator == Integrator::QuasiStatic;
        let (dt, max_time) = if quasi {
            (1.0, 5.0)
        } else {
            (config.dt, MAX_TIME)
        };
        outcome = meter.settle(
            &params, &mut model, &mut state, &pins, &sched, dt, max_time, &mut ws,
        );
    }
    // The reaction moment as the work-conjugate of the end rotation, dM = dE/dφ, by a
    // central difference of quasi-static equilibria at φ ± δ from the settled state. (The
    // grip's reaction forces are no measure: holding the end's position as well as its
    // rotation leaves a small axial misfit that the membrane, 10⁹ times stiffer than bending
    // per unit strain, turns into end forces whose lever arms swamp the moment.)
    let e = model.energy(&state.x).expect("energy");
    let energy_at = |a: f64, model: &mut ShellModel, pins: &mut crate::Pins| -> f64 {
        for &v in &grip {
            pins.pin(v, arc(uv[v][0], uv[v][1], a, h));
        }
        let mut s = state.clone();
        let qs = crate::SolverParams::new(Integrator::QuasiStatic);
        let mut w = Workspace::new();
        match step(&qs, model, &mut s, pins, &sched, 1.0, &mut w) {
            Ok(_) => model
                .energy(&s.x)
                .map(|e| e.stretch + e.bend)
                .unwrap_or(f64::NAN),
            Err(_) => f64::NAN,
        }
    };
    let delta = 1e-3 * phi.abs().max(1e-3);
    let moment = if outcome == Outcome::Stable {
        let ep = energy_at(phi + delta, &mut model, &mut pins);
        let em = energy_at(phi - delta, &mut model, &mut pins);
        ((ep - em) / (2.0 * delta)).abs()
    } else {
        f64::NAN
    };
    let energy = e.stretch + e.bend;
    let ((m_ref, e_ref), (m_n, e_n)) = reference(phi, b);
    // Centre line: distance from the circle of radius L/φ about its centre.
    let circle = if phi.abs() > 1e-12 {
        let r = LENGTH / phi;
        let centre = Vec3::new(h, 0.0, r);
        (0..mesh.n_vertices())
            .filter(|&v| !pins.is_pinned(v))
            .map(|v| {
                let p = state.x[v];
                let d = Vec3::new(p.x - centre.x, 0.0, p.z - centre.z).norm();
                (d - r.abs()).abs() / LENGTH
            })
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    let errors = vec![
        ("moment", rel(moment, m_ref)),
        ("energy", rel(energy, e_ref)),
        ("moment_vs_8_9d", rel(moment, m_n)),
        ("energy_vs_8_9d", rel(energy, e_n)),
        ("circle", circle),
    ];
    meter.finish(
        format!("rollup-{:.0}deg", phi.to_degrees()),
        *config,
        outcome,
        errors,
        &["moment", "energy"],
        &mesh,
        &pins,
    )
}
