//! The worker thread: it owns the [`Session`], takes commands from the window, steps the
//! simulation while running, and publishes a [`Snapshot`] after every change, so the window
//! redraws at the display rate whatever a step costs.

use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use shell_core::script::Step;

use super::session::{Advanced, Session};
use super::snapshot::Snapshot;

/// What the window asks the worker to do.
#[derive(Debug)]
pub enum Command {
    /// Append a script step (a fold, pin, new vertex).
    Push(Step),
    /// Run if paused, pause if running.
    Toggle,
    /// Run the queued steps, then pause.
    RunQueued,
    /// Take one time step (while paused).
    StepOnce,
    /// Undo the last fold.
    Undo,
    /// Write the script so far to this file; the result comes back on the sender.
    Save(PathBuf, Sender<Result<(), String>>),
    /// Write the current state as FOLD (crease pattern and folded frame) to this file.
    ExportFold(PathBuf, Sender<Result<(), String>>),
    /// Show a recording at this time (playback only).
    Seek(f64),
    /// Stop the thread.
    Quit,
}

/// What the worker shares with the window.
#[derive(Debug, Clone, Default)]
pub struct Published {
    /// The latest state.
    pub snapshot: Arc<Snapshot>,
    /// Whether it is running.
    pub running: bool,
    /// Commands taken so far (the window waits on this to know a command was handled).
    pub handled: u64,
    /// The last error, if any (a step that failed, a fold that could not be cut).
    pub error: Option<String>,
    /// Where playback of a recording is (`None` for a session).
    pub timeline: Option<super::playback::Timeline>,
}

/// The worker thread and its channel.
pub struct Worker {
    commands: Sender<Command>,
    shared: Arc<Mutex<Published>>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts a worker on `session`; `notify` is called after every published change (it
    /// wakes the window).
    pub fn start(session: Session, notify: impl Fn() + Send + 'static) -> Worker {
        let (tx, rx) = mpsc::channel();
        let shared = Arc::new(Mutex::new(Published {
            snapshot: Arc::new(Snapshot::of(&session)),
            ..Published::default()
        }));
        let state = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("shellfold-sim".into())
            .spawn(move || {
                Loop {
                    session,
                    rx,
                    shared: state,
                    notify: Box::new(notify),
                }
                .run()
            })
            .ok();
        Worker {
            commands: tx,
            shared,
            thread,
        }
    }

    /// Sends `c` (ignored once the thread has ended).
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// A copy of what is published now.
    pub fn published(&self) -> Published {
        lock(&self.shared).clone()
    }

    /// Asks the thread to stop and waits for it (after the step it is taking).
    pub fn stop(&mut self) {
        self.send(Command::Quit);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.stop();
    }
}

fn lock(m: &Mutex<Published>) -> std::sync::MutexGuard<'_, Published> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

struct Loop {
    session: Session,
    rx: Receiver<Command>,
    shared: Arc<Mutex<Published>>,
    notify: Box<dyn Fn() + Send>,
}

impl Loop {
    fn run(mut self) {
        let mut running = false;
        let mut until_queue_empty = false;
        loop {
            // While running, commands are taken between steps; while paused, the thread
            // sleeps until one comes.
            let c = if running {
                match self.rx.try_recv() {
                    Ok(c) => Some(c),
                    Err(mpsc::TryRecvError::Empty) => None,
                    Err(mpsc::TryRecvError::Disconnected) => return,
                }
            } else {
                match self.rx.recv_timeout(Duration::from_secs(3600)) {
                    Ok(c) => Some(c),
                    Err(RecvTimeoutError::Timeout) => continue,
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            };
            let mut step = running;
            if let Some(c) = c {
                let handled = match c {
                    Command::Quit => return,
                    Command::Seek(_) => Ok(()),
                    Command::Toggle => {
                        running = !running;
                        until_queue_empty = false;
                        step = false;
                        Ok(())
                    }
                    Command::RunQueued => {
                        running = self.session.queued() > 0;
                        until_queue_empty = running;
                        step = false;
                        Ok(())
                    }
                    Command::StepOnce => {
                        step = true;
                        Ok(())
                    }
                    Command::Push(s) => self.session.push(s).map(|_| ()).map_err(|e| e.to_string()),
                    Command::Undo => self
                        .session
                        .undo_fold()
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    Command::Save(path, reply) => {
                        let _ =
                            reply.send(super::save::write_script(&self.session.script(), &path));
                        Ok(())
                    }
                    Command::ExportFold(path, reply) => {
                        let r =
                            crate::export::write_fold(self.session.sim(), "shellfold view", &path);
                        let _ = reply.send(r);
                        Ok(())
                    }
                };
                self.publish(running, handled.err(), 1);
            }
            if step {
                match self.session.advance() {
                    Ok(Advanced::Stepped(_) | Advanced::Surgery) => {
                        if until_queue_empty && self.session.queued() == 0 {
                            running = false;
                            until_queue_empty = false;
                        }
                        self.publish(running, None, 0)
                    }
                    Err(e) => {
                        running = false;
                        self.publish(
                            running,
                            Some(format!("t = {:.4} s: {e}", self.session.time())),
                            0,
                        );
                    }
                }
            }
        }
    }

    fn publish(&self, running: bool, error: Option<String>, handled: u64) {
        let snapshot = Arc::new(Snapshot::of(&self.session));
        {
            let mut p = lock(&self.shared);
            p.snapshot = snapshot;
            p.running = running;
            p.handled += handled;
            if error.is_some() {
                p.error = error;
            }
        }
        (self.notify)();
    }
}
