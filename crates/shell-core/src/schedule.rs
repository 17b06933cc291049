//! Rest-angle schedules: the paper's gradual folding. A crease's rest angle ramps from its
//! value when the ramp starts to a target over a duration, so the sheet is never told at once
//! that it should be folded (which makes it oscillate violently or blow up).

use crate::{CoreError, ShellModel};

/// The shape of a ramp in time. Scripts, the CLI and Python name it `"linear"` or
/// `"smoothstep"` ([`std::str::FromStr`], serde).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ramp {
    /// Linear in time (the paper's).
    #[default]
    Linear,
    /// Smoothstep `3s² − 2s³`: zero rate at both ends.
    Smoothstep,
}

impl Ramp {
    /// Every ramp, in the order their names are listed in messages.
    pub const ALL: [Ramp; 2] = [Ramp::Linear, Ramp::Smoothstep];

    /// The name scripts use.
    pub fn name(self) -> &'static str {
        match self {
            Ramp::Linear => "linear",
            Ramp::Smoothstep => "smoothstep",
        }
    }

    /// The fraction done at normalised time `s` in [0, 1].
    pub fn at(self, s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        match self {
            Ramp::Linear => s,
            Ramp::Smoothstep => s * s * (3.0 - 2.0 * s),
        }
    }
}

impl std::fmt::Display for Ramp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Ramp {
    type Err = String;

    /// Reads a name [`Ramp::name`] gives; the error lists the known names.
    fn from_str(name: &str) -> Result<Ramp, String> {
        Ramp::ALL
            .into_iter()
            .find(|r| r.name() == name)
            .ok_or_else(|| {
                let known: Vec<&str> = Ramp::ALL.iter().map(|r| r.name()).collect();
                format!("unknown ramp \"{name}\"; known: {}", known.join(", "))
            })
    }
}

/// One hinge's ramp.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AngleRamp {
    /// Hinge index in [`ShellModel::hinges`].
    pub hinge: usize,
    /// Rest angle at `start` (radians, valley positive).
    pub from: f64,
    /// Rest angle at `start + duration`.
    pub to: f64,
    /// Start time (s).
    pub start: f64,
    /// Duration (s); 0 is a sudden change.
    pub duration: f64,
    /// Shape in time.
    pub ramp: Ramp,
}

impl AngleRamp {
    /// The rest angle at time `t` (`from` before the start, `to` after the end).
    pub fn angle_at(&self, t: f64) -> f64 {
        let s = if self.duration > 0.0 {
            (t - self.start) / self.duration
        } else if t >= self.start {
            1.0
        } else {
            0.0
        };
        self.from + (self.to - self.from) * self.ramp.at(s)
    }

    /// True once the ramp has reached its target.
    pub fn done_at(&self, t: f64) -> bool {
        t >= self.start + self.duration
    }
}

/// Every ramp in force. Ramps on different hinges overlap freely; a later ramp of the same
/// hinge takes over from an earlier one once it starts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    ramps: Vec<AngleRamp>,
}

impl Schedule {
    /// No ramps.
    pub fn new() -> Schedule {
        Schedule::default()
    }

    /// Adds a ramp.
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] for a negative or non-finite duration or angle.
    pub fn push(&mut self, r: AngleRamp) -> Result<(), CoreError> {
        if !(r.duration >= 0.0
            && r.duration.is_finite()
            && r.from.is_finite()
            && r.to.is_finite()
            && r.start.is_finite())
        {
            return Err(CoreError::InvalidOption(format!(
                "ramp of hinge {}: duration {} s, angles {} → {} rad must be finite and the duration non-negative",
                r.hinge, r.duration, r.from, r.to
            )));
        }
        self.ramps.push(r);
        Ok(())
    }

    /// The ramps, in the order they were added.
    pub fn ramps(&self) -> &[AngleRamp] {
        &self.ramps
    }

    /// Mutable access (surgery renumbers hinges).
    pub fn ramps_mut(&mut self) -> &mut Vec<AngleRamp> {
        &mut self.ramps
    }

    /// The time at which every ramp has reached its target.
    pub fn end_time(&self) -> f64 {
        self.ramps
            .iter()
            .map(|r| r.start + r.duration)
            .fold(0.0, f64::max)
    }

    /// The largest change of any ramp's rest angle from `t0` to `t1` (radians). Ramps are
    /// monotone in time, so this is the largest change anywhere in between.
    pub fn max_change(&self, t0: f64, t1: f64) -> f64 {
        self.ramps
            .iter()
            .map(|r| (r.angle_at(t1) - r.angle_at(t0)).abs())
            .fold(0.0, f64::max)
    }

    /// Sets every scheduled hinge's rest angle for time `t`.
    ///
    /// # Errors
    /// As [`ShellModel::set_rest_angle`] (a hinge out of range, a tan-form angle at ±180°).
    pub fn apply(&self, model: &mut ShellModel, t: f64) -> Result<(), CoreError> {
        for r in &self.ramps {
            // A later ramp of the same hinge wins once it has started: apply in order, skipping
            // ramps not yet started when an earlier one covers the hinge.
            if t < r.start
                && self
                    .ramps
                    .iter()
                    .any(|o| o.hinge == r.hinge && o.start < r.start)
            {
                continue;
            }
            model.set_rest_angle(r.hinge, r.angle_at(t))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Ramp;

    #[test]
    fn ramps_read_the_names_they_print_and_list_them_when_unknown() {
        for r in Ramp::ALL {
            assert_eq!(r.name().parse::<Ramp>(), Ok(r));
            assert_eq!(r.to_string(), r.name());
        }
        assert_eq!(
            "cubic".parse::<Ramp>(),
            Err("unknown ramp \"cubic\"; known: linear, smoothstep".to_string())
        );
    }

    #[test]
    fn scripts_name_ramps_as_from_str_does() {
        #[derive(serde::Deserialize)]
        struct Step {
            ramp: Ramp,
        }
        for r in Ramp::ALL {
            let s: Step = toml::from_str(&format!("ramp = \"{}\"", r.name())).unwrap();
            assert_eq!(s.ramp, r);
        }
        assert!(toml::from_str::<Step>("ramp = \"cubic\"").is_err());
    }
}
