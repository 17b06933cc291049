//! The MCAP recording of a run: protobuf messages, zstd chunks, log time = simulation time.
//! It is written as `<name>.mcap.part` and renamed when finished; each frame closes a chunk
//! and goes to the system at once, so a killed run's part file holds every frame but the
//! one being written (readers that stop at a cut-off record recover them).
//!
//! Channels: `/viz/paper` and `/viz/creases` (`foxglove.SceneUpdate`, self-contained per frame
//! so players can seek), `/sim/state`, `/sim/topology` (at the start and after each surgery),
//! `/sim/edges`, `/sim/diagnostics` (shellfold's own messages, `proto/shellfold.proto`), and a
//! Metadata record with the script and the program version.

pub mod messages;
mod read;
mod schema;
mod writer;

pub use read::{Recorded, RecordedFrame};
pub use schema::descriptor_set;
pub use writer::Recorder;
