//! What an edge is: sheet boundary, crease, or a plain edge of the triangulation.

use crate::FoldId;

/// Mountain/valley assignment of a crease, as in FOLD's `edges_assignment`.
#[derive(Copy, Clone, PartialEq, Eq, Debug, Hash)]
pub enum Assignment {
    /// `M`: folds away from the viewer of the front side (negative angle).
    Mountain,
    /// `V`: folds towards the viewer of the front side (positive angle).
    Valley,
    /// `F`: a crease line that stays flat.
    Flat,
    /// `U`: unassigned.
    Unassigned,
}

impl Assignment {
    /// The FOLD letter.
    pub fn letter(self) -> char {
        match self {
            Assignment::Mountain => 'M',
            Assignment::Valley => 'V',
            Assignment::Flat => 'F',
            Assignment::Unassigned => 'U',
        }
    }

    /// The assignment that a fold angle in degrees implies (+ valley, − mountain, 0 flat).
    pub fn from_angle(angle_deg: f64) -> Assignment {
        if angle_deg > 0.0 {
            Assignment::Valley
        } else if angle_deg < 0.0 {
            Assignment::Mountain
        } else {
            Assignment::Flat
        }
    }
}

/// A crease: which fold made it, its assignment and its target fold angle.
#[derive(Copy, Clone, PartialEq, Debug)]
pub struct Crease {
    /// The fold (crease line) this edge belongs to.
    pub fold: FoldId,
    /// Mountain, valley, flat or unassigned.
    pub assignment: Assignment,
    /// Target fold angle in degrees, valley positive (FOLD's `edges_foldAngle`).
    pub angle_deg: f64,
}

impl Crease {
    /// A crease of fold `fold` with target `angle_deg`, its assignment implied by the sign.
    pub fn new(fold: FoldId, angle_deg: f64) -> Crease {
        Crease {
            fold,
            assignment: Assignment::from_angle(angle_deg),
            angle_deg,
        }
    }
}

/// The kind of an edge.
#[derive(Copy, Clone, PartialEq, Debug)]
pub enum EdgeKind {
    /// An edge of the triangulation only: never a fold line; free to be flipped.
    Plain,
    /// An edge of the sheet's outline.
    Boundary,
    /// Part of a crease line: never flipped.
    Crease(Crease),
}

impl EdgeKind {
    /// The crease data, if this edge is a crease.
    pub fn crease(&self) -> Option<&Crease> {
        match self {
            EdgeKind::Crease(c) => Some(c),
            _ => None,
        }
    }

    /// True for crease edges.
    pub fn is_crease(&self) -> bool {
        matches!(self, EdgeKind::Crease(_))
    }
}
