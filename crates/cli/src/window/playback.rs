//! Playing a recording back in the window: the frames in time, with play/pause and a
//! timeline, across topology changes (each frame is drawn with the topology it was
//! recorded with).

use std::sync::{Arc, Mutex};
use std::time::Instant;

use crate::record::Recorded;

use super::snapshot::Snapshot;
use super::worker::{Command, Published};

/// Where playback is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timeline {
    /// The time shown, seconds.
    pub time: f64,
    /// The recording's first and last times.
    pub start: f64,
    /// The recording's last time.
    pub end: f64,
}

/// A recording being played.
pub struct Playback {
    rec: Recorded,
    /// The recording's first and last times.
    span: (f64, f64),
    /// Playing since this instant from this recorded time, or paused at the time.
    clock: Mutex<Clock>,
    /// The last frame built, by index.
    cache: Mutex<Option<(usize, Arc<Snapshot>)>>,
}

#[derive(Debug, Clone, Copy)]
struct Clock {
    time: f64,
    playing_since: Option<Instant>,
}

impl Playback {
    /// Playback of `rec`, paused at its start.
    pub fn new(rec: Recorded) -> Playback {
        let times = rec.states.iter().map(|s| s.time);
        let start = times.clone().fold(f64::INFINITY, f64::min);
        let end = times.fold(f64::NEG_INFINITY, f64::max);
        let (start, end) = if start <= end {
            (start, end)
        } else {
            (0.0, 0.0)
        };
        Playback {
            rec,
            span: (start, end),
            clock: Mutex::new(Clock {
                time: start,
                playing_since: None,
            }),
            cache: Mutex::new(None),
        }
    }

    /// The recording.
    pub fn recorded(&self) -> &Recorded {
        &self.rec
    }

    fn span(&self) -> (f64, f64) {
        self.span
    }

    fn now(&self) -> (f64, bool) {
        let mut c = self
            .clock
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let (_, end) = self.span();
        if let Some(since) = c.playing_since {
            let t = c.time + since.elapsed().as_secs_f64();
            if t >= end {
                *c = Clock {
                    time: end,
                    playing_since: None,
                };
                return (end, false);
            }
            return (t, true);
        }
        (c.time, false)
    }

    /// The frame to draw now, with the timeline.
    pub fn published(&self) -> Published {
        let (time, playing) = self.now();
        let k = self.rec.index_at(time);
        let mut cache = self
            .cache
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let snapshot = match &*cache {
            Some((i, s)) if *i == k => Arc::clone(s),
            _ => {
                let s = Arc::new(match self.rec.frame(k) {
                    Ok(f) => Snapshot {
                        frame: f.frame,
                        uv: f.uv,
                        time: f.time,
                        topology: f.topology,
                        ..Snapshot::default()
                    },
                    Err(_) => Snapshot::default(),
                });
                *cache = Some((k, Arc::clone(&s)));
                s
            }
        };
        let (start, end) = self.span();
        Published {
            snapshot,
            running: playing,
            timeline: Some(Timeline { time, start, end }),
            ..Published::default()
        }
    }

    /// Play/pause (`Toggle`; at the end it starts again) and seeking; other commands are
    /// not for recordings.
    pub fn command(&self, c: Command) {
        let (time, playing) = self.now();
        let (start, end) = self.span();
        let mut clock = self
            .clock
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        match c {
            Command::Toggle => {
                *clock = if playing {
                    Clock {
                        time,
                        playing_since: None,
                    }
                } else {
                    Clock {
                        time: if time >= end { start } else { time },
                        playing_since: Some(Instant::now()),
                    }
                };
            }
            Command::Seek(t) => {
                *clock = Clock {
                    time: t.clamp(start, end),
                    playing_since: playing.then(Instant::now),
                };
            }
            _ => {}
        }
    }
}
