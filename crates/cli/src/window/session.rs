//! An interactive folding session without the window: the simulation, the script that
//! records it, and the steps still to run. What the user does becomes script steps, run in
//! order exactly as `shellfold run` runs them ([`shell_core::script::begin_step`] and
//! [`StepRun::advance`]); running with nothing left to do is recorded as `settle` steps
//! of an exact count of time steps. So the saved script reproduces the session's final
//! state bit for bit.

use shell_core::script::{begin_step, Script, SettleStep, Step, StepRun};
use shell_core::{SimError, Simulation, StepDiagnostics};

/// Makes the session's sheet as it was before any step: used again to undo.
pub type FreshSheet = Box<dyn Fn() -> Result<Simulation, SimError> + Send>;

/// What one call of [`Session::advance`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum Advanced {
    /// One time step (a script step's, or free running).
    Stepped(Box<StepDiagnostics>),
    /// A step began that changed the mesh (no time passed).
    Surgery,
}

/// A session: a script being written and the simulation it describes.
pub struct Session {
    script: Script,
    sim: Simulation,
    fresh: FreshSheet,
    /// The step being run (begun, with time steps left) and its index.
    running: Option<(usize, StepRun)>,
    /// The first step not begun yet.
    next: usize,
    /// Time steps run freely since the last recorded step (not yet written as a settle).
    free_steps: u64,
    /// Simulated time.
    time: f64,
    /// The last time step's diagnostics.
    last: Option<StepDiagnostics>,
}

impl Session {
    /// A session on the sheet `fresh` makes, recording into `script` (whose steps are
    /// queued: they run first). `fresh` must make the sheet `script` describes before its
    /// first step.
    ///
    /// # Errors
    /// `fresh`'s error, or the first queued instant step's (pins, new vertices).
    pub fn new(script: Script, fresh: FreshSheet) -> Result<Session, SimError> {
        let sim = fresh()?;
        let mut s = Session {
            script,
            sim,
            fresh,
            running: None,
            next: 0,
            free_steps: 0,
            time: 0.0,
            last: None,
        };
        s.begin_pending()?;
        Ok(s)
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// Simulated time, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The last time step's diagnostics.
    pub fn last(&self) -> Option<&StepDiagnostics> {
        self.last.as_ref()
    }

    /// Script steps given but not finished (the one running included).
    pub fn queued(&self) -> usize {
        self.script.steps.len() - self.next + usize::from(self.running.is_some())
    }

    /// The script so far: every step given, free running written as exact settles.
    pub fn script(&self) -> Script {
        let mut s = self.script.clone();
        if self.free_steps > 0 {
            s.steps.push(self.free_settle());
        }
        s
    }

    fn free_settle(&self) -> Step {
        Step::Settle(SettleStep {
            duration: self.free_steps as f64 * self.script.solver.dt,
            until_rest: false,
            steps: Some(self.free_steps),
        })
    }

    /// Appends `step` to the script; it runs after those before it. A step that takes no
    /// time (pin, unpin, add-vertex), or a fold's cut, happens now when nothing is running.
    ///
    /// # Errors
    /// The step's error when it begins now; it is then taken back out of the script.
    pub fn push(&mut self, step: Step) -> Result<Option<Advanced>, SimError> {
        if self.free_steps > 0 && self.running.is_none() && self.next == self.script.steps.len() {
            let settle = self.free_settle();
            self.script.steps.push(settle);
            self.next += 1;
            self.free_steps = 0;
        }
        self.script.steps.push(step);
        match self.begin_pending() {
            Ok(surgery) => Ok(surgery.then_some(Advanced::Surgery)),
            Err(e) => {
                self.script.steps.pop();
                self.next = self.next.min(self.script.steps.len());
                Err(e)
            }
        }
    }

    /// Begins queued steps while none is running: those that take no time all happen, the
    /// first that takes time becomes the running one. Returns whether the mesh changed.
    fn begin_pending(&mut self) -> Result<bool, SimError> {
        let mut surgery = false;
        while self.running.is_none() && self.next < self.script.steps.len() {
            let run = begin_step(&self.script, self.next, &mut self.sim)?;
            surgery |= run.surgery;
            if !run.is_done() {
                self.running = Some((self.next, run));
            }
            self.next += 1;
        }
        Ok(surgery)
    }

    /// Takes one time step: of the running step, or, with nothing to run, of free running.
    ///
    /// # Errors
    /// The step's [`SimError`]; the simulation keeps its last good state, and the step that
    /// failed stays in the script (running it fails there too).
    pub fn advance(&mut self) -> Result<Advanced, SimError> {
        let d = match self.running.as_mut() {
            Some((_, run)) => run.advance(&mut self.sim)?,
            None => None,
        };
        let d = match d {
            Some(d) => d,
            None => {
                // One step of dt: what `settle` with `steps` takes per step.
                let d = self.sim.step(self.script.solver.dt)?;
                self.free_steps += 1;
                d
            }
        };
        self.time += d.dt;
        let done = self.running.as_ref().is_some_and(|(_, r)| r.is_done());
        if done {
            self.running = None;
        }
        self.begin_pending()?;
        self.last = Some(d.clone());
        Ok(Advanced::Stepped(Box::new(d)))
    }

    /// Whether the last fold can be undone.
    pub fn can_undo(&self) -> bool {
        self.last_fold().is_some()
    }

    fn last_fold(&self) -> Option<usize> {
        self.script
            .steps
            .iter()
            .rposition(|s| matches!(s, Step::Fold(_)))
    }

    /// Undoes the last fold and everything after it: the script is cut before that fold and
    /// the sheet rebuilt by running what is left (the same calls, so the same state).
    /// Returns false when there was no fold.
    ///
    /// # Errors
    /// The rebuild's error (the session is then at the start of its sheet).
    pub fn undo_fold(&mut self) -> Result<bool, SimError> {
        let Some(k) = self.last_fold() else {
            return Ok(false);
        };
        self.script.steps.truncate(k);
        self.free_steps = 0;
        self.running = None;
        self.next = 0;
        self.time = 0.0;
        self.last = None;
        self.sim = (self.fresh)()?;
        self.begin_pending()?;
        while self.running.is_some() {
            self.advance()?;
        }
        Ok(true)
    }
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("steps", &self.script.steps.len())
            .field("next", &self.next)
            .field("free_steps", &self.free_steps)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}
