//! Errors of mesh construction and surgery.

use thiserror::Error;

/// What went wrong building or cutting a mesh. Messages name the offending element or point.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MeshError {
    /// A coordinate or parameter is NaN or infinite.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which input.
        what: String,
        /// Its printed value.
        value: String,
    },
    /// A point lies outside the sheet.
    #[error("point ({x}, {y}) lies outside the sheet")]
    OutsideSheet {
        /// x in material coordinates.
        x: f64,
        /// y in material coordinates.
        y: f64,
    },
    /// A segment is too short to be a fold line.
    #[error("fold from ({x0}, {y0}) to ({x1}, {y1}) has zero length (below {tol})")]
    ZeroLength {
        /// Start x.
        x0: f64,
        /// Start y.
        y0: f64,
        /// End x.
        x1: f64,
        /// End y.
        y1: f64,
        /// The length below which a segment counts as a point.
        tol: f64,
    },
    /// A segment leaves the sheet or runs along its outline.
    #[error("fold from ({x0}, {y0}) to ({x1}, {y1}) {why}")]
    BadSegment {
        /// Start x.
        x0: f64,
        /// Start y.
        y0: f64,
        /// End x.
        x1: f64,
        /// End y.
        y1: f64,
        /// What is wrong with it.
        why: String,
    },
    /// The input triangles do not form a valid sheet.
    #[error("invalid mesh: {0}")]
    Invalid(String),
    /// An operation's precondition does not hold (e.g. flipping a boundary edge).
    #[error("cannot {op}: {why}")]
    Precondition {
        /// The operation.
        op: &'static str,
        /// Why not.
        why: String,
    },
}

pub(crate) fn check_finite(what: impl FnOnce() -> String, p: [f64; 2]) -> Result<(), MeshError> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(())
    } else {
        Err(MeshError::NotFinite {
            what: what(),
            value: format!("({}, {})", p[0], p[1]),
        })
    }
}
