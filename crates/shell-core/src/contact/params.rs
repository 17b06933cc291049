//! Contact options.

use super::barrier::Barrier;
use super::set::default_stiffness;
use crate::Material;

/// How layers of the sheet keep apart.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactParams {
    /// The barrier's range ĝ as a fraction of the paper's thickness, in (0, 1]: pairs closer
    /// than `t + ĝ` push apart. Default 0.5, so touching layers' mid-surfaces end between `t`
    /// and `1.5 t` apart.
    pub barrier_fraction: f64,
    /// The barrier stiffness κ (J/m²); `None`: [`default_stiffness`] of the material.
    pub stiffness: Option<f64>,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            barrier_fraction: 0.5,
            stiffness: None,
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
        Ok(())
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
