//! One module per command.

pub mod check;
pub mod inspect;
pub mod run;
pub mod sheet;
