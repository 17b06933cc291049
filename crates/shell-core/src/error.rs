//! Errors of building and evaluating a shell model. Messages name the offending element.

use std::fmt;

use thiserror::Error;

/// The element an evaluation failure belongs to, with its global vertex indices.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Element {
    /// A membrane triangle (index into the mesh's faces).
    Face {
        /// Face index.
        index: usize,
        /// Its vertices.
        verts: [usize; 3],
    },
    /// A bending hinge on a plain interior edge (index into [`crate::ShellModel::hinges`]).
    Hinge {
        /// Hinge index.
        index: usize,
        /// Its vertices `[x0, x1, x2, x3]`.
        verts: [usize; 4],
    },
    /// A crease hinge (index into [`crate::ShellModel::hinges`]).
    Crease {
        /// Hinge index.
        index: usize,
        /// Its vertices `[x0, x1, x2, x3]`.
        verts: [usize; 4],
    },
    /// A face's mid-edge bending element (index into the mesh's faces).
    MidedgeFace {
        /// Face index.
        index: usize,
        /// The face's vertices.
        verts: [usize; 3],
    },
    /// The gravity term of one vertex.
    Gravity {
        /// The vertex.
        vertex: usize,
    },
    /// A point force (index into the model's point-force list).
    PointForce {
        /// Index in the list.
        index: usize,
        /// The vertex it acts on.
        vertex: usize,
    },
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Element::Face { index, verts } => write!(f, "face {index} {verts:?}"),
            Element::Hinge { index, verts } => write!(f, "hinge {index} {verts:?}"),
            Element::Crease { index, verts } => write!(f, "crease hinge {index} {verts:?}"),
            Element::MidedgeFace { index, verts } => {
                write!(f, "mid-edge bending of face {index} {verts:?}")
            }
            Element::Gravity { vertex } => write!(f, "gravity at vertex {vertex}"),
            Element::PointForce { index, vertex } => {
                write!(f, "point force {index} at vertex {vertex}")
            }
        }
    }
}

/// What went wrong building or evaluating a shell model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    /// A material parameter is out of range or not finite.
    #[error("invalid material: {0}")]
    InvalidMaterial(String),
    /// [`crate::Material::preset`] was given a name it does not know.
    #[error("unknown material preset {name:?}; known presets: {known}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The known names, comma separated.
        known: String,
    },
    /// A model option is out of range (e.g. a negative crease stiffness, a force on a missing vertex).
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The rest mesh cannot carry the energies (e.g. a zero-area rest triangle).
    #[error("invalid rest mesh: {0}")]
    InvalidMesh(String),
    /// A hinge index is out of range.
    #[error("hinge {index} does not exist (the model has {count} hinges)")]
    NoSuchHinge {
        /// The index asked for.
        index: usize,
        /// How many hinges there are.
        count: usize,
    },
    /// A rest angle is not finite or outside the range its angle parametrisation allows.
    #[error("rest angle {radians} rad of hinge {hinge} rejected: {why}")]
    InvalidRestAngle {
        /// Hinge index.
        hinge: usize,
        /// The angle given.
        radians: f64,
        /// Why it was rejected.
        why: String,
    },
    /// The position array has the wrong length.
    #[error("expected {expected} vertex positions, got {got}")]
    PositionCount {
        /// The model's vertex count.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A vertex position is NaN or infinite.
    #[error("position of vertex {vertex} is not finite: ({x}, {y}, {z})")]
    NonFinitePosition {
        /// The vertex.
        vertex: usize,
        /// x.
        x: f64,
        /// y.
        y: f64,
        /// z.
        z: f64,
    },
    /// An element's deformed geometry has no defined energy (e.g. a hinge face of zero area,
    /// whose normal and hence dihedral angle are undefined).
    #[error("{element} is degenerate in the deformed state: {why}")]
    Degenerate {
        /// The element.
        element: Element,
        /// What is degenerate.
        why: &'static str,
    },
    /// An element produced a NaN (or a non-barrier infinite) energy or derivative.
    #[error("{element} produced a non-finite {what}")]
    NotFinite {
        /// The element.
        element: Element,
        /// "energy", "gradient" or "Hessian".
        what: &'static str,
    },
}
