//! Pins: vertices held at a position (fixed, or following a target the caller moves).
//!
//! Pinned vertices are eliminated from the linear systems (their degrees of freedom are not
//! unknowns), not modelled as huge masses: they hold exactly, bit for bit.

use crate::Vec3;

/// The pinned vertices and where they are held.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pins {
    target: Vec<Option<Vec3>>,
    count: usize,
}

impl Pins {
    /// No pins, for `n` vertices.
    pub fn new(n: usize) -> Pins {
        Pins {
            target: vec![None; n],
            count: 0,
        }
    }

    /// Pins vertex `v` at `at` (or moves its target there).
    ///
    /// # Panics
    /// Never: an out-of-range vertex grows the table (the solver checks sizes).
    pub fn pin(&mut self, v: usize, at: Vec3) {
        if v >= self.target.len() {
            self.target.resize(v + 1, None);
        }
        if self.target[v].is_none() {
            self.count += 1;
        }
        self.target[v] = Some(at);
    }

    /// Releases vertex `v`.
    pub fn unpin(&mut self, v: usize) {
        if let Some(t) = self.target.get_mut(v) {
            if t.take().is_some() {
                self.count -= 1;
            }
        }
    }

    /// Where `v` is held, if pinned.
    pub fn target(&self, v: usize) -> Option<Vec3> {
        self.target.get(v).copied().flatten()
    }

    /// The same pins with each target a fraction `s` of the way from `from` (one position
    /// per vertex) to it; `s ≥ 1` gives the targets exactly.
    pub fn toward(&self, from: &[Vec3], s: f64) -> Pins {
        if s >= 1.0 {
            return self.clone();
        }
        let target = self
            .target
            .iter()
            .enumerate()
            .map(|(v, t)| t.map(|t| from.get(v).map_or(t, |&f| f + s * (t - f))))
            .collect();
        Pins {
            target,
            count: self.count,
        }
    }

    /// True when any pinned vertex of `x` is away from its target.
    pub fn moves(&self, x: &[Vec3]) -> bool {
        self.target
            .iter()
            .zip(x)
            .any(|(t, p)| t.is_some_and(|t| t != *p))
    }

    /// True when `v` is pinned.
    pub fn is_pinned(&self, v: usize) -> bool {
        self.target(v).is_some()
    }

    /// Number of pinned vertices.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Grows or shrinks the table to `n` vertices (after surgery new vertices are free).
    pub fn resize(&mut self, n: usize) {
        self.target.resize(n, None);
        self.count = self.target.iter().filter(|t| t.is_some()).count();
    }

    /// Number of vertices the table covers.
    pub fn len(&self) -> usize {
        self.target.len()
    }

    /// True for a table of no vertices.
    pub fn is_empty(&self) -> bool {
        self.target.is_empty()
    }

    /// The free vertices' dof index (3 per vertex), `usize::MAX` for pinned ones, and the
    /// number of free dofs.
    pub fn dof_map(&self, n: usize) -> (Vec<usize>, usize) {
        let mut map = vec![usize::MAX; n];
        let mut k = 0;
        for (v, m) in map.iter_mut().enumerate() {
            if !self.is_pinned(v) {
                *m = k;
                k += 3;
            }
        }
        (map, k)
    }
}
