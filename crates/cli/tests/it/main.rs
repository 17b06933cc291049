//! The command line crate's integration tests, in one test binary: the `shellfold` binary
//! as a process, the headless renderer, and the `[view]` of scripts through the commands.

mod binary;
mod render;
mod view;
mod window;
