//! What the window shows: a folding session run by the worker thread, or a recording played
//! back.

use std::path::Path;
use std::sync::mpsc;

use super::playback::Playback;
use super::session::Session;
use super::worker::{Command, Published, Worker};

/// The window's content.
pub enum Source {
    /// A session, before the window opened (no worker yet).
    Idle(Box<Session>),
    /// A session on its worker thread.
    Live(Worker),
    /// A recording.
    Playback(Playback),
    /// Nothing (the worker has stopped).
    Stopped,
}

impl Source {
    /// Starts the worker; `notify` wakes the window.
    pub fn start(&mut self, notify: impl Fn() + Send + 'static) {
        if let Source::Idle(_) = self {
            if let Source::Idle(s) = std::mem::replace(self, Source::Stopped) {
                *self = Source::Live(Worker::start(*s, notify));
            }
        }
    }

    /// What to draw now.
    pub fn published(&self) -> Published {
        match self {
            Source::Live(w) => w.published(),
            Source::Playback(p) => p.published(),
            Source::Idle(s) => Published {
                snapshot: std::sync::Arc::new(super::snapshot::Snapshot::of(s)),
                ..Published::default()
            },
            Source::Stopped => Published::default(),
        }
    }

    /// Sends a command; whether it was taken (and will be counted as handled).
    pub fn send(&mut self, c: Command) -> bool {
        match self {
            Source::Live(w) => {
                w.send(c);
                true
            }
            Source::Playback(p) => {
                p.command(c);
                false
            }
            Source::Idle(_) | Source::Stopped => false,
        }
    }

    fn ask(
        &self,
        make: impl FnOnce(mpsc::Sender<Result<(), String>>) -> Command,
    ) -> Result<(), String> {
        match self {
            Source::Live(w) => {
                let (tx, rx) = mpsc::channel();
                w.send(make(tx));
                rx.recv()
                    .map_err(|_| "the simulation thread has stopped".to_string())?
            }
            Source::Playback(_) => Err("a recording has no script to save".into()),
            Source::Idle(_) | Source::Stopped => Err("nothing to save".into()),
        }
    }

    /// Writes the script so far.
    ///
    /// # Errors
    /// A message naming the file.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        self.ask(|tx| Command::Save(path.to_path_buf(), tx))
    }

    /// Writes the current state as FOLD.
    ///
    /// # Errors
    /// A message naming the file.
    pub fn export(&self, path: &Path) -> Result<(), String> {
        self.ask(|tx| Command::ExportFold(path.to_path_buf(), tx))
    }

    /// Stops the worker (after the step it is taking).
    pub fn stop(&mut self) {
        if let Source::Live(w) = self {
            w.stop();
        }
        *self = Source::Stopped;
    }
}
