//! A plain penalty spring on the gap: the baseline the barrier is measured against.
//!
//! `p(g) = ½ k (ĝ − g)²` for `g < ĝ`, 0 beyond: the usual penalty contact (a spring that
//! starts pushing at the same reach `t + ĝ` as the barrier). It is finite at every gap, so
//! nothing stops a fast or large step from carrying a pair through zero gap, and past it the
//! unsigned distance grows again and the spring pushes the layers further through: the
//! penalty method tunnels. It takes no continuous collision detection (its steps are never
//! capped). Its stiffness is the barrier's curvature at half its range,
//! `k = b″(ĝ/2) = κ (4 + 2 ln 2 + 1) ≈ 6.39 κ`: the same stiffness where touching layers
//! rest, so the two differ in their law, not their budget.

use super::barrier::{Barrier, GapLaw};

/// The penalty spring's constants.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Penalty {
    /// Spring stiffness k (J/m², energy per pair per squared metre of overlap).
    pub stiffness: f64,
    /// The range ĝ of gaps it acts on (m).
    pub range: f64,
    /// The distance the gap is measured from: the paper's thickness (m).
    pub thickness: f64,
}

impl Penalty {
    /// The penalty with `barrier`'s reach and its curvature at half the range.
    pub fn matching(barrier: &Barrier) -> Penalty {
        Penalty {
            stiffness: barrier.scalar(0.5 * barrier.range).2,
            range: barrier.range,
            thickness: barrier.thickness,
        }
    }
}

impl GapLaw for Penalty {
    fn scalar(&self, g: f64) -> (f64, f64, f64) {
        let u = self.range - g;
        if u <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let k = self.stiffness;
        (0.5 * k * u * u, -k * u, k)
    }
    fn range(&self) -> f64 {
        self.range
    }
    fn thickness(&self) -> f64 {
        self.thickness
    }
}
