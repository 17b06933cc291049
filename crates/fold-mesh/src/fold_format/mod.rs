//! FOLD 1.x import and export.
