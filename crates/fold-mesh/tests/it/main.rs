//! fold-mesh's integration tests, in one binary: FOLD import and export, the primitives, and
//! the random insertion properties.

mod fold_format;
mod insert_props;
mod primitives;
