//! Contact options.

use super::barrier::Barrier;
use super::set::default_stiffness;
use crate::Material;

/// The contact law.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum ContactMethod {
    /// The log barrier with continuous collision detection: layers never cross.
    #[default]
    Barrier,
    /// A plain penalty spring without collision detection ([`super::penalty`]): a baseline
    /// that can tunnel, for comparisons.
    Penalty,
}

/// How layers of the sheet keep apart.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactParams {
    /// The contact law. Default: the barrier.
    pub method: ContactMethod,
    /// The barrier's range ĝ as a fraction of the paper's thickness, in (0, 1]: pairs closer
    /// than `t + ĝ` push apart. Default 0.5, so touching layers' mid-surfaces end between `t`
    /// and `1.5 t` apart.
    pub barrier_fraction: f64,
    /// The barrier stiffness κ (J/m²); `None`: [`default_stiffness`] of the material.
    pub stiffness: Option<f64>,
    /// The coefficient of friction μ between layers; `None`: the material's
    /// ([`Material::friction`]); 0: frictionless.
    pub friction: Option<f64>,
    /// Tangential speeds below this (m/s) count as sticking (friction's smoothing
    /// `ε = v_s h`, [`super::friction`]). Default 10⁻⁴ m/s: a layer held by friction creeps
    /// less than 0.1 mm/s.
    pub stick_speed: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            method: ContactMethod::Barrier,
            barrier_fraction: 0.5,
            stiffness: None,
            friction: None,
            stick_speed: 1e-4,
        }
    }
}

impl ContactParams {
    /// Checks ranges.
    ///
    /// # Errors
    /// A message naming the bad parameter.
    pub fn validate(&self) -> Result<(), String> {
        let f = self.barrier_fraction;
        if !(f > 0.0 && f <= 1.0) {
            return Err(format!(
                "contact barrier distance must be above 0 and at most 1 of the thickness, got {f}"
            ));
        }
        if let Some(k) = self.stiffness {
            if !(k > 0.0 && k.is_finite()) {
                return Err(format!(
                    "contact stiffness must be positive and finite, got {k} J/m²"
                ));
            }
        }
        if let Some(mu) = self.friction {
            if !(mu >= 0.0 && mu.is_finite()) {
                return Err(format!(
                    "contact friction coefficient must be finite and at least 0, got {mu}"
                ));
            }
        }
        let v = self.stick_speed;
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!(
                "contact stick speed must be positive and finite, got {v} m/s"
            ));
        }
        Ok(())
    }

    /// The friction coefficient for `material`.
    pub fn friction_for(&self, material: &Material) -> f64 {
        self.friction.unwrap_or_else(|| material.friction())
    }

    /// The barrier these options give for `material`.
    ///
    /// # Errors
    /// As [`ContactParams::validate`].
    pub fn barrier(&self, material: &Material) -> Result<Barrier, String> {
        self.validate()?;
        let thickness = material.thickness();
        let range = self.barrier_fraction * thickness;
        Ok(Barrier {
            stiffness: self
                .stiffness
                .unwrap_or_else(|| default_stiffness(material, range)),
            range,
            thickness,
        })
    }
}
