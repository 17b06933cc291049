//! What can be wrong with a FOLD file.

use std::path::PathBuf;

use thiserror::Error;

use crate::MeshError;

/// Why a FOLD file could not be read. Every message names the key, the index or the element
/// where the problem is (`edges_vertices[7]`, `faces_vertices[3]`, vertex 12).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FoldError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The text is not JSON; `message` ends with serde_json's "at line L column C".
    #[error("invalid JSON: {message}")]
    Json {
        /// Line of the error, starting at 1.
        line: usize,
        /// Column of the error, starting at 1.
        column: usize,
        /// serde_json's message, with the position.
        message: String,
    },
    /// The top level of the file is not a JSON object.
    #[error("a FOLD file must be a JSON object, found {found}")]
    NotAnObject {
        /// What the top level is.
        found: String,
    },
    /// A key that the import needs is absent.
    #[error("missing key {key}{hint}")]
    MissingKey {
        /// The key.
        key: &'static str,
        /// More context (empty or starting with a separator).
        hint: String,
    },
    /// A value has the wrong JSON type or shape.
    #[error("{at} must be {expected}, found {found}")]
    Type {
        /// Where: a key, possibly with indices (`edges_vertices[3][1]`).
        at: String,
        /// What was expected.
        expected: &'static str,
        /// What was found.
        found: String,
    },
    /// Two per-edge (or per-vertex) arrays disagree in length.
    #[error("{key} has {len} entries but {other} has {other_len}")]
    Length {
        /// The array with the unexpected length.
        key: &'static str,
        /// Its length.
        len: usize,
        /// The array that defines the count.
        other: &'static str,
        /// That array's length.
        other_len: usize,
    },
    /// An index refers to an element that does not exist.
    #[error(
        "{at} refers to {what} {index}, but there are {count} {}",
        plural(what)
    )]
    Index {
        /// Where the index is (`edges_vertices[7]`).
        at: String,
        /// What kind of element it refers to ("vertex").
        what: &'static str,
        /// The index.
        index: u64,
        /// How many such elements there are.
        count: usize,
    },
    /// An `edges_assignment` entry is not one of B, M, V, F, U, C, J.
    #[error("edges_assignment[{index}] is {letter:?}, not one of B, M, V, F, U, C, J")]
    Assignment {
        /// The edge.
        index: usize,
        /// The offending entry as written.
        letter: String,
    },
    /// A value is out of its allowed range or contradicts another key.
    #[error("{at} {why}")]
    Value {
        /// Where (`edges_foldAngle[4]`).
        at: String,
        /// What is wrong.
        why: String,
    },
    /// 3D coordinates that do not lie in one plane: this is a folded state, not a crease
    /// pattern.
    #[error("crease pattern is not flat: vertex {vertex} lies {distance:e} from the plane of the others (tolerance {tol:e})")]
    NotFlat {
        /// The vertex farthest from the fitted plane.
        vertex: usize,
        /// Its distance from the plane.
        distance: f64,
        /// The tolerance.
        tol: f64,
    },
    /// The same pair of vertices is joined by two edges.
    #[error("edges_vertices[{first}] and edges_vertices[{second}] both join vertices {u} and {v} (duplicate edge)")]
    DuplicateEdge {
        /// The first edge.
        first: usize,
        /// The second edge.
        second: usize,
        /// One vertex.
        u: usize,
        /// The other vertex.
        v: usize,
    },
    /// Two edges meet other than at a shared end vertex.
    #[error("the pattern intersects itself: edges_vertices[{a}] and edges_vertices[{b}] {how} near ({x}, {y})")]
    Intersection {
        /// One edge.
        a: usize,
        /// The other edge.
        b: usize,
        /// "cross", "overlap", "touch (vertex 5 lies on the other edge)".
        how: String,
        /// Where, in the sheet's 2D coordinates: x.
        x: f64,
        /// y.
        y: f64,
    },
    /// Two vertices at the same place.
    #[error("vertices {a} and {b} coincide at ({x}, {y})")]
    CoincidentVertices {
        /// One vertex.
        a: usize,
        /// The other.
        b: usize,
        /// x in the sheet's 2D coordinates.
        x: f64,
        /// y.
        y: f64,
    },
    /// A face (given in `faces_vertices` or traced from the edges) is not a simple polygon.
    #[error("{at} is not a simple polygon: {why}")]
    Face {
        /// `faces_vertices[3]`, or a description of a traced face.
        at: String,
        /// What is wrong.
        why: String,
    },
    /// The edges, their assignments and the faces do not make one sheet of paper.
    #[error("{0}")]
    Pattern(String),
    /// Building the mesh failed.
    #[error("{context}: {source}")]
    Mesh {
        /// What was being built.
        context: String,
        /// The mesh error.
        source: MeshError,
    },
}

impl From<serde_json::Error> for FoldError {
    fn from(e: serde_json::Error) -> Self {
        FoldError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }
    }
}

fn plural(what: &str) -> String {
    match what {
        "vertex" => "vertices".into(),
        w => format!("{w}s"),
    }
}

/// A short description of a JSON value for error messages.
pub(crate) fn describe(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => {
            let mut t: String = s.chars().take(40).collect();
            if t.len() < s.len() {
                t.push('…');
            }
            format!("the string {t:?}")
        }
        Value::Array(a) => format!("an array of {} entries", a.len()),
        Value::Object(o) => format!("an object with {} keys", o.len()),
    }
}
