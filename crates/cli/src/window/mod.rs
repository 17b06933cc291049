//! `shellfold view`: the interactive folding window of the seed paper. The sheet is turned
//! with a virtual trackball, points are picked on it, folds are made by picking two
//! vertices and typing the angle, vertices are pinned by picking them twice, and the
//! simulation runs on a worker thread while the window redraws. Everything done becomes a
//! fold script that `shellfold run` repeats bit for bit; recordings play back with a
//! timeline.
//!
//! Inside: [`session`] (the script being written and its simulation, no window),
//! [`snapshot`] (what a frame shows), [`worker`] (the thread), [`playback`] (recordings),
//! [`source`] (either), [`pick`] and [`trackball`] (the view's geometry), [`input`] and
//! [`replay`] (events, a person's or a file's), [`ui`] (panel, dialog, marks), [`stats`] (frame times), [`save`] (the script as TOML) and [`app`] (the
//! window and its frame loop).

pub mod app;
pub mod input;
pub mod pick;
pub mod playback;
pub mod replay;
pub mod save;
pub mod session;
pub mod snapshot;
pub mod source;
pub mod stats;
pub mod trackball;
pub mod ui;
pub mod worker;
