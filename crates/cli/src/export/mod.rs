//! Final-state outputs: OBJ (the folded surface) and FOLD (the crease pattern plus a folded
//! frame with 3D positions and measured fold angles).

mod fold;
mod obj;

pub use fold::write_fold;
pub use obj::write_obj;
