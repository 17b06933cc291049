//! fold-mesh's integration tests, in one binary: FOLD import and export, SVG crease patterns,
//! the primitives, the random insertion properties, and the fuzz target's body on random and
//! corpus inputs.

mod fold_format;
mod fuzz_inputs;
mod insert_props;
mod primitives;
mod svg;
