//! End-to-end tests across the crates, in one binary (one module per file), so that the
//! suite links once.

mod assets;
mod cli;
mod common;
mod docs;
