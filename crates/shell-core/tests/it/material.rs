//! Material validation, presets and derived constants.

use shell_core::{CoreError, Material, PRESET_NAMES};

#[test]
fn presets_exist_and_are_physical() {
    for name in ["kami", "printer-paper", "cardstock", "cloth-like"] {
        let m = Material::preset(name).unwrap();
        assert!(m.youngs_modulus() > 0.0 && m.thickness() > 0.0 && m.density() > 0.0);
    }
    assert_eq!(PRESET_NAMES.len(), 4);
    let kami = Material::preset("kami").unwrap();
    assert!((kami.thickness() - 0.07e-3).abs() < 1e-12);
    assert!((kami.mass_per_area() - 0.060).abs() < 1e-12);
    let paper = Material::preset("printer-paper").unwrap();
    assert!((paper.thickness() - 0.1e-3).abs() < 1e-12);
    // 80 g/m² is the grammage printed on the ream.
    assert!((paper.mass_per_area() - 0.080).abs() < 1e-12);
    let card = Material::preset("cardstock").unwrap();
    assert!(card.bending_stiffness() > 10.0 * paper.bending_stiffness());
    let cloth = Material::preset("cloth-like").unwrap();
    // The documented stretching stiffness E t/(1−ν²) = 0.5e6 · 0.5e-3 / 0.91 ≈ 275 N/m, and
    // 200 g/m².
    assert!((cloth.stretching_stiffness() - 275.0).abs() < 1.0);
    assert!((cloth.mass_per_area() - 0.200).abs() < 1e-12);
    assert!(cloth.bending_stiffness() < kami.bending_stiffness());
}

#[test]
fn unknown_preset_lists_the_known_names() {
    let err = Material::preset("vellum").unwrap_err();
    assert!(matches!(err, CoreError::UnknownPreset { .. }));
    let msg = err.to_string();
    assert!(msg.contains("vellum"));
    for n in PRESET_NAMES {
        assert!(msg.contains(n), "{msg} lacks {n}");
    }
}

#[test]
fn new_validates_ranges() {
    assert!(Material::new(1e9, 0.3, 1e-4, 800.0).is_ok());
    assert!(Material::new(1e9, -0.99, 1e-4, 800.0).is_ok());
    assert!(Material::new(1e9, 0.499, 1e-4, 800.0).is_ok());
    for (e, nu, t, rho) in [
        (0.0, 0.3, 1e-4, 800.0),
        (-1.0, 0.3, 1e-4, 800.0),
        (f64::NAN, 0.3, 1e-4, 800.0),
        (f64::INFINITY, 0.3, 1e-4, 800.0),
        (1e9, 0.5, 1e-4, 800.0),
        (1e9, -1.0, 1e-4, 800.0),
        (1e9, f64::NAN, 1e-4, 800.0),
        (1e9, 0.3, 0.0, 800.0),
        (1e9, 0.3, -1e-4, 800.0),
        (1e9, 0.3, f64::INFINITY, 800.0),
        (1e9, 0.3, 1e-4, 0.0),
        (1e9, 0.3, 1e-4, f64::NAN),
    ] {
        let r = Material::new(e, nu, t, rho);
        assert!(
            matches!(r, Err(CoreError::InvalidMaterial(_))),
            "{e} {nu} {t} {rho}: {r:?}"
        );
    }
}

#[test]
fn derived_constants_by_hand() {
    let m = Material::new(2.0e9, 0.25, 2.0e-4, 500.0).unwrap();
    // 1 − ν² = 0.9375.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(m.stretching_stiffness(), 2.0e9 * 2.0e-4 / 0.9375));
    assert!(close(
        m.bending_stiffness(),
        2.0e9 * 8.0e-12 / (12.0 * 0.9375)
    ));
    assert!(close(m.mass_per_area(), 0.1));
    assert!(close(m.lame_alpha(), 2.0e9 * 0.25 / 0.9375));
    assert!(close(m.lame_beta(), 2.0e9 / 2.5));
}
