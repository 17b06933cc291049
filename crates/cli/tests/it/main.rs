//! The command line crate's integration tests, in one test binary: the `shellfold` binary
//! as a process, and the headless renderer.

mod binary;
mod render;
