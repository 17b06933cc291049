//! Each reference problem of `shell_core::reference` at one cheap configuration, asserting
//! its error bound so that accuracy cannot silently regress. The bounds are what the model
//! reaches there (see each test), against the plate's references.

use shell_core::reference::{
    cantilever, crease, elastica::elastica, rollup, swing, Config, Outcome, Run,
};
use shell_core::{BendingModel, Integrator};

fn cfg(integrator: Integrator, dt: f64, edge_length: f64) -> Config {
    Config {
        integrator,
        dt,
        edge_length,
        reuse: true,
        bending: BendingModel::Hinge,
    }
}

fn show(r: &Run) {
    eprintln!(
        "{}: {:?} {} error {:.4} {:?} newton {} steps {} dofs {} wall {:.2}s",
        r.problem,
        r.config.integrator.name(),
        r.outcome.name(),
        r.error,
        r.errors,
        r.newton,
        r.steps,
        r.dofs,
        r.wall_seconds
    );
}

#[test]
fn elastica_matches_the_published_values() {
    for (w, k, d, s) in [
        (1.0, 0.0, 0.12347, 0.00875),
        (5.0, 0.0, 0.49591, 0.15334),
        (10.0, 0.0, 0.70020, 0.34365),
        (0.0, 1.0, 0.30172, 0.05643),
        (0.0, 4.0, 0.66996, 0.32894),
        (0.0, 10.0, 0.81061, 0.55500),
    ] {
        let (dd, ss) = elastica(w, k);
        assert!(
            (dd - d).abs() < 2e-5 && (ss - s).abs() < 2e-5,
            "w = {w}, k = {k}: {dd}, {ss}"
        );
    }
}

#[test]
fn rollup_to_a_circle() {
    // φ = 2π on 20 elements along L, rows across the strip, quasi-static in 4 increments. At
    // this curvature the kami strip is a wide plate (Searle parameter b²/(R t) ≈ 560), so it
    // bends nearly cylindrically with the plate stiffness D: the reference is EI = D·b.
    // Measured: moment 0.01 % and energy 0.06 % off, every free vertex within 0.10 % of L of
    // the circle.
    let r = rollup::run(
        std::f64::consts::TAU,
        &cfg(Integrator::QuasiStatic, 1.0 / 4.0, rollup::LENGTH / 20.0),
    );
    show(&r);
    assert_eq!(r.outcome, Outcome::Stable);
    let get = |n: &str| r.get(n).unwrap();
    assert!(
        get("moment") < 0.01,
        "moment off D·bφ/L by {}",
        get("moment")
    );
    assert!(
        get("energy") < 0.01,
        "energy off D·bφ²/2L by {}",
        get("energy")
    );
    assert!(get("circle") < 0.005, "circle {}", get("circle"));
}

/// Regression: the hinges along the clamps' edges were weighted like interior hinges,
/// though half their stencil lies in the rigid clamp, so the strip was soft by about half an
/// element per clamp (30 elements: moment 2.9 % low, energy 2.8 % low). Also checks the
/// rows-along-the-strip mesh, where the outline's missing hinges and chord faces that cannot
/// all lie on the cylinder leave O(element size) errors (measured: moment 1.4 %, energy
/// 2.0 % low).
#[test]
fn rollup_clamps_are_not_soft_on_either_mesh() {
    let c = cfg(Integrator::QuasiStatic, 1.0 / 4.0, rollup::LENGTH / 30.0);
    let across = rollup::run_on(std::f64::consts::TAU, &c, rollup::Rows::Across);
    let along = rollup::run_on(std::f64::consts::TAU, &c, rollup::Rows::Along);
    for r in [&across, &along] {
        show(r);
        assert_eq!(r.outcome, Outcome::Stable);
    }
    // Measured 0.05 % and 0.15 %.
    assert!(across.get("moment").unwrap() < 0.005);
    assert!(across.get("energy").unwrap() < 0.005);
    assert!(along.get("moment").unwrap() < 0.02);
    assert!(along.get("energy").unwrap() < 0.03);
}

/// Regression: the arc that carries the end grip began at x = 0 instead of at the clamp's
/// inner column (x = one element), so the strip was one element too long for the gap and
/// buckled into an S at small angles (at φ = 36°: 6.9 % of L off the arc, energy 3× the
/// reference; at 2π still 2.5 % off the circle).
#[test]
fn rollup_at_a_small_angle_stays_on_the_arc() {
    let r = rollup::run(
        36f64.to_radians(),
        &cfg(Integrator::QuasiStatic, 1.0 / 4.0, rollup::LENGTH / 20.0),
    );
    show(&r);
    assert_eq!(r.outcome, Outcome::Stable);
    let get = |n: &str| r.get(n).unwrap();
    // Measured 0.01 % of L, and the energy 1.2 % low: at R = 160 mm the edge layer √(Rt)
    // is 3 mm of the 23 mm width, so the strip is no longer quite a wide plate.
    assert!(get("circle") < 0.005, "circle {}", get("circle"));
    assert!(get("energy") < 0.03, "energy off by {}", get("energy"));
}

/// The cantilevers on 16 elements along L (rows across the strip, the clamp's faces rigid),
/// quasi-static in 4 load increments, with either bending model, against the elastica with
/// the plate's `D·b`. Measured (hinge / mid-edge): w = 1 +2.04 / +1.77 %, w = 5 0.39 /
/// 0.43 %, k = 1 0.81 / 0.72 %, k = 4 0.19 / 0.24 %. The gentlest, w = 1, is a narrow strip
/// for its curvature (Searle's b²/(R t) ≈ 25 at the clamp), which kami (ν = 0.3) relieves
/// across near its free sides: softer than the wide plate (the mid-edge model converges to
/// +2.4 % at 64 elements; the beam's `(1 − ν²) D b` would be about +9 %).
#[test]
fn cantilevers_match_the_plates_elastica() {
    for bending in [BendingModel::Hinge, BendingModel::Midedge] {
        for (load, bound) in [
            (cantilever::Load::Weight(1.0), 0.03),
            (cantilever::Load::Weight(5.0), 0.01),
            (cantilever::Load::Tip(1.0), 0.01),
            (cantilever::Load::Tip(4.0), 0.01),
        ] {
            let l = cantilever::length(load);
            let config = Config {
                bending,
                ..cfg(Integrator::QuasiStatic, 0.25, l / 16.0)
            };
            let r = cantilever::run(load, &config);
            show(&r);
            assert_eq!(r.outcome, Outcome::Stable, "{}", r.problem);
            assert!(
                r.error < bound,
                "{} {bending:?}: deflection off by {}",
                r.problem,
                r.error
            );
            assert!(
                r.get("shortening").unwrap() < 2.0 * bound + 0.01,
                "{} {bending:?}: shortening off by {:?}",
                r.problem,
                r.get("shortening")
            );
        }
    }
}

#[test]
fn crease_reaches_its_target_and_settles_within_a_degree() {
    for integ in [Integrator::QuasiStatic, Integrator::BackwardEuler] {
        let r = crease::run(90.0, &cfg(integ, 1.0 / 60.0, 0.01));
        show(&r);
        assert_eq!(r.outcome, Outcome::Stable, "{}", integ.name());
        assert!(r.error < 1e-3, "{}: angle off by {}", integ.name(), r.error);
        let t = r.get("settle_time").unwrap();
        assert!(
            t <= crease::RAMP + 0.1,
            "{}: settled only at {t} s",
            integ.name()
        );
    }
}

#[test]
fn swing_newmark_converges_in_time_and_backward_euler_damps() {
    let edge = 0.01;
    let dt = 0.01;
    let same = swing::reference(edge, dt / 16.0, swing::HORIZON);
    let fine = swing::reference(edge / 4.0, dt / 16.0, swing::HORIZON);
    let nm = |dt: f64| {
        swing::run(
            &cfg(Integrator::NEWMARK, dt, edge),
            swing::HORIZON,
            &same,
            &fine,
        )
    };
    let (coarse, half) = (nm(dt), nm(dt / 2.0));
    show(&coarse);
    show(&half);
    let temporal = |r: &Run| r.get("temporal").unwrap();
    assert_eq!(coarse.outcome, Outcome::Stable);
    assert!(temporal(&coarse) < 0.15, "temporal {}", temporal(&coarse));
    // Halving dt cuts the error to 0.42 of itself (between first and second order: the
    // average-acceleration rule is second order, the membrane's fast modes are not resolved).
    assert!(
        temporal(&half) < 0.5 * temporal(&coarse),
        "{} then {}",
        temporal(&coarse),
        temporal(&half)
    );
    assert!(coarse.get("amplitude").unwrap() > 0.95);
    // The mesh's own error (lumped masses of the pinned row): under 10 % on 10 mm edges.
    assert!(coarse.get("spatial").unwrap() < 0.1);
    let be = swing::run(
        &cfg(Integrator::BackwardEuler, dt, edge),
        swing::HORIZON,
        &same,
        &fine,
    );
    show(&be);
    // Backward Euler keeps about half the amplitude at 10 ms (0.50 measured), where Newmark
    // keeps all of it. The outcome's "too damped" threshold is at exactly one half, so the
    // amplitude is what is asserted.
    let amplitude = be.get("amplitude").unwrap();
    assert!(
        amplitude < 0.6,
        "backward Euler at 10 ms keeps {amplitude} of the amplitude"
    );
}
