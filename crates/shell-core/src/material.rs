//! Sheet materials: isotropic, linear-elastic constants in SI units, and presets.
//!
//! Paper is orthotropic (its machine direction is typically about twice as stiff as its cross
//! direction) and its moduli vary with moisture; the presets use one isotropic modulus near the
//! geometric mean of the two directions. They are typical values for the class of paper, not
//! measurements of a particular product: see each preset for where the numbers come from.

use crate::CoreError;

/// An isotropic thin-sheet material: Young's modulus `E` (Pa), Poisson ratio `ν`, thickness `t`
/// (m), density `ρ` (kg/m³) and the coefficient of friction `μ` of the sheet on itself.
/// Construct with [`Material::new`] (validated) or [`Material::preset`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Material {
    e: f64,
    nu: f64,
    t: f64,
    rho: f64,
    mu: f64,
}

/// The coefficient of friction of paper on paper every material starts with: 0.4.
/// Paper-on-paper coefficients measured with the standard horizontal-plane (TAPPI T 549) and
/// inclined-plane (TAPPI T 815) methods lie at roughly 0.3–0.6 for uncoated papers, and
/// differ with the method, the pressure and the paper's surface (G. de Silveira and
/// I. M. Hutchings, "Determination of the friction of paper and board", Trans. XIth Fund.
/// Res. Symp., Cambridge 1997, pp. 1329–1353); 0.4 is a value inside that range, not a
/// measurement of a particular paper. Set another with [`Material::with_friction`].
pub const PAPER_FRICTION: f64 = 0.4;

/// The preset names [`Material::preset`] knows, in order.
pub const PRESET_NAMES: [&str; 4] = ["kami", "printer-paper", "cardstock", "cloth-like"];

impl Material {
    /// A material from Young's modulus `e` (Pa), Poisson ratio `nu`, thickness `t` (m) and
    /// density `rho` (kg/m³).
    ///
    /// # Errors
    /// [`CoreError::InvalidMaterial`] unless all are finite, `e > 0`, `-1 < nu < 0.5`, `t > 0`
    /// and `rho > 0`.
    pub fn new(e: f64, nu: f64, t: f64, rho: f64) -> Result<Material, CoreError> {
        let check = |name: &str, v: f64, ok: bool, range: &str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(CoreError::InvalidMaterial(format!(
                    "{name} = {v} must be finite and {range}"
                )))
            }
        };
        check("Young's modulus E", e, e > 0.0, "> 0 Pa")?;
        check(
            "Poisson ratio nu",
            nu,
            nu > -1.0 && nu < 0.5,
            "in (-1, 0.5)",
        )?;
        check("thickness t", t, t > 0.0, "> 0 m")?;
        check("density rho", rho, rho > 0.0, "> 0 kg/m^3")?;
        Ok(Material {
            e,
            nu,
            t,
            rho,
            mu: PAPER_FRICTION,
        })
    }

    /// The same material with friction coefficient `mu` (0: frictionless).
    ///
    /// # Errors
    /// [`CoreError::InvalidMaterial`] unless `mu` is finite and at least 0.
    pub fn with_friction(self, mu: f64) -> Result<Material, CoreError> {
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(CoreError::InvalidMaterial(format!(
                "friction coefficient mu = {mu} must be finite and >= 0"
            )));
        }
        Ok(Material { mu, ..self })
    }

    /// A named preset: one of [`PRESET_NAMES`].
    ///
    /// - `"kami"`: thin origami paper, t = 0.07 mm, 60 g/m² (so ρ ≈ 857 kg/m³), E = 3.5 GPa,
    ///   ν = 0.3. Kami is sold as about 0.07 mm thick at 55–70 g/m² (manufacturers' sheets).
    /// - `"printer-paper"`: 80 g/m² office paper (the ISO 536 grammage printed on the ream),
    ///   t = 0.1 mm (typical ISO 534 caliper of 80 g/m² copy paper), so ρ = 800 kg/m³;
    ///   E = 4 GPa, ν = 0.3.
    /// - `"cardstock"`: 250 g/m² card, t = 0.3 mm (ρ ≈ 833 kg/m³), E = 3 GPa, ν = 0.3.
    /// - `"cloth-like"`: a soft sheet for tests, not a calibrated fabric: E = 0.5 MPa, ν = 0.3,
    ///   t = 0.5 mm, 200 g/m² (ρ = 400 kg/m³, the areal mass of a medium cotton fabric). Its
    ///   stretching stiffness E t/(1−ν²) ≈ 275 N/m is in the range cloth simulators use.
    ///
    /// All take the friction coefficient [`PAPER_FRICTION`].
    ///
    /// The paper moduli are isotropic stand-ins for the in-plane moduli of machine-made papers,
    /// which lie between about 2 GPa (cross direction) and 8 GPa (machine direction), with
    /// in-plane Poisson ratios of about 0.1–0.4 (K. Niskanen (ed.), *Paper Physics*, 2nd ed.,
    /// Paperi ja Puu 2008, ch. 5; M. Alava and K. Niskanen, "The physics of paper",
    /// Rep. Prog. Phys. 69 (2006) 669).
    ///
    /// # Errors
    /// [`CoreError::UnknownPreset`], listing the known names, for any other name.
    pub fn preset(name: &str) -> Result<Material, CoreError> {
        // Densities are grammage / thickness, so the areal mass is the documented one.
        let (e, nu, t, rho) = match name {
            "kami" => (3.5e9, 0.3, 0.07e-3, 0.060 / 0.07e-3),
            "printer-paper" => (4.0e9, 0.3, 0.1e-3, 0.080 / 0.1e-3),
            "cardstock" => (3.0e9, 0.3, 0.3e-3, 0.250 / 0.3e-3),
            "cloth-like" => (0.5e6, 0.3, 0.5e-3, 0.200 / 0.5e-3),
            _ => {
                return Err(CoreError::UnknownPreset {
                    name: name.to_string(),
                    known: PRESET_NAMES.join(", "),
                })
            }
        };
        Material::new(e, nu, t, rho)
    }

    /// Young's modulus E (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        self.e
    }
    /// Poisson ratio ν.
    pub fn poisson_ratio(&self) -> f64 {
        self.nu
    }
    /// Thickness t (m).
    pub fn thickness(&self) -> f64 {
        self.t
    }
    /// Density ρ (kg/m³).
    pub fn density(&self) -> f64 {
        self.rho
    }
    /// Coefficient of friction μ of the sheet sliding on itself.
    pub fn friction(&self) -> f64 {
        self.mu
    }

    /// Stretching (membrane) stiffness E t / (1 − ν²), in N/m.
    pub fn stretching_stiffness(&self) -> f64 {
        self.e * self.t / (1.0 - self.nu * self.nu)
    }
    /// Bending stiffness D = E t³ / (12 (1 − ν²)), in N·m.
    pub fn bending_stiffness(&self) -> f64 {
        self.e * self.t.powi(3) / (12.0 * (1.0 - self.nu * self.nu))
    }
    /// Mass per area ρ t, in kg/m².
    pub fn mass_per_area(&self) -> f64 {
        self.rho * self.t
    }
    /// Plane-stress first Lamé parameter α = E ν / (1 − ν²), in Pa.
    pub fn lame_alpha(&self) -> f64 {
        self.e * self.nu / (1.0 - self.nu * self.nu)
    }
    /// Plane-stress second Lamé parameter (shear modulus) β = E / (2 (1 + ν)), in Pa.
    pub fn lame_beta(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }
}
