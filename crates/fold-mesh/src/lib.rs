//! # fold-mesh
//!
//! The topology of a sheet of paper and the surgery that cuts creases into it. No physics:
//! vertices carry only their flat *material* coordinates (where they sit on the unfolded
//! sheet, in metres); world positions belong to the simulation, which follows every mutation
//! through the [`Transfer`] record it returns.
//!
//! - [`Mesh`]: a manifold triangle mesh with boundary, half-edge based, with Copy handles
//!   ([`VertexId`], [`EdgeId`], [`FaceId`]) that stay valid across mutation.
//! - Sheets: [`Mesh::rectangle`], [`Mesh::polygon`], [`Mesh::from_triangles`].
//! - Primitives: [`Mesh::split_edge`], [`Mesh::split_face`], [`Mesh::flip`],
//!   [`Mesh::move_vertex`]; composed:
//!   [`Mesh::insert_segment`] (a fold line) and [`Mesh::make_delaunay`].
//! - [`Mesh::validate`] checks every invariant; tests run it after each operation.
//! - [`Mesh::hinges`]: the interior edges with their faces, for the bending energy.
//! - [`fold_format`]: FOLD 1.x import and export.
//! - [`svg`] (feature `svg`, on by default): SVG crease patterns in Origami Simulator's
//!   conventions, read into FOLD documents.
//! - [`fuzz`]: fold sequences decoded from bytes, with the invariants checked, for fuzzing.

#![warn(missing_docs)]

mod error;
pub mod fold_format;
pub mod fuzz;
mod geom;
mod handles;
mod hinge;
mod journal;
mod kind;
mod mesh;
mod ops;
mod sheet;
#[cfg(feature = "svg")]
pub mod svg;
mod transfer;
mod triangulate;
mod validate;

pub(crate) use error::check_finite;
pub use error::MeshError;
pub use geom::{orient, point_segment, polygon_area, P2};
pub use handles::{EdgeId, FaceId, FoldId, HalfedgeId, VertexId};
pub use hinge::Hinge;
pub use kind::{Assignment, Crease, EdgeKind};
pub use mesh::{Mesh, Outgoing};
pub use ops::{FlipFilter, InsertOptions, Insertion, Location, MoveFilter};
pub use sheet::Resolution;
pub use transfer::{NewVertex, Transfer};
pub use triangulate::ear_clip;
pub use validate::ValidateOptions;
