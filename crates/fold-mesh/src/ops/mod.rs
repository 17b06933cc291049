//! Mutations of the sheet, one file each. Primitives keep the mesh valid on their own; the
//! composed ones (`insert_segment`, `delaunay`) are built from them.

mod delaunay;
mod flip;
mod insert_segment;
mod locate;
mod move_vertex;
mod split_edge;
mod split_face;

pub use delaunay::FlipFilter;
pub use insert_segment::{InsertOptions, Insertion};
pub use locate::Location;
pub use move_vertex::MoveFilter;
