//! Sparse assembly: the Hessian's pattern is computed once per topology and pin set, then
//! filled in place every Newton iteration through a slot table (no triplets rebuilt).

use crate::{CoreError, ElementSink, Eval, ShellModel, Vec3};

/// Lower-triangular CSC pattern of the free-dof Hessian, and where each element's entries go.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// Free dofs.
    pub n: usize,
    /// Vertex → first dof (`usize::MAX` when pinned).
    pub dof: Vec<usize>,
    /// Column pointers (length n + 1).
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column, lower triangle (row ≥ column).
    pub row_idx: Vec<usize>,
    /// Position of each column's diagonal entry in `row_idx`.
    pub diag: Vec<usize>,
    /// Per element (faces and hinges, in evaluation order): offset into `slots`.
    elem_start: Vec<usize>,
    /// For each element, for each entry of its dense `3k × 3k` column-major Hessian: the value
    /// index, or `u32::MAX` when it lands on a pinned dof or in the upper triangle.
    slots: Vec<u32>,
    /// Element vertex lists as recorded (to detect a model that changed under the pattern).
    elem_verts: Vec<[usize; 6]>,
}

const SKIP: u32 = u32::MAX;

/// Records which vertices each element couples.
struct Recorder {
    elems: Vec<[usize; 6]>,
}

impl ElementSink for Recorder {
    fn add(&mut self, verts: &[usize], _: f64, _: &[f64], _: Option<&[f64]>) {
        if verts.len() >= 3 {
            let mut e = [usize::MAX; 6];
            e[..verts.len()].copy_from_slice(verts);
            self.elems.push(e);
        }
    }
}

impl Pattern {
    /// Builds the pattern of `model` with the vertices for which `dof` is `usize::MAX`
    /// eliminated.
    ///
    /// # Errors
    /// As [`ShellModel::eval`] at `x` (used only to enumerate the elements).
    pub fn new(
        model: &ShellModel,
        x: &[Vec3],
        dof: Vec<usize>,
        n: usize,
    ) -> Result<Pattern, CoreError> {
        Pattern::with_couplings(model, x, dof, n, &[])
    }

    /// [`Pattern::new`] with room for the vertex pairs `couplings` as well (contact pairs,
    /// whose Hessians [`Pattern::add_element`] adds).
    ///
    /// # Errors
    /// As [`Pattern::new`].
    pub fn with_couplings(
        model: &ShellModel,
        x: &[Vec3],
        dof: Vec<usize>,
        n: usize,
        couplings: &[(usize, usize)],
    ) -> Result<Pattern, CoreError> {
        let mut rec = Recorder { elems: Vec::new() };
        model.eval(x, Eval::Gradient, &mut rec)?;
        // Column sets (lower triangle) from vertex adjacency.
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (j, c) in cols.iter_mut().enumerate() {
            c.push(j);
        }
        for e in &rec.elems {
            let k = e.iter().take_while(|&&v| v != usize::MAX).count();
            for a in 0..k {
                for b in 0..k {
                    let (da, db) = (dof[e[a]], dof[e[b]]);
                    if da == usize::MAX || db == usize::MAX {
                        continue;
                    }
                    for r in 0..3 {
                        for c in 0..3 {
                            let (gr, gc) = (da + r, db + c);
                            if gr >= gc {
                                cols[gc].push(gr);
                            }
                        }
                    }
                }
            }
        }
        for &(a, b) in couplings {
            let (da, db) = (dof[a], dof[b]);
            if da == usize::MAX || db == usize::MAX {
                continue;
            }
            let (lo, hi) = (da.min(db), da.max(db));
            for c in 0..3 {
                for r in 0..3 {
                    cols[lo + c].push(hi + r);
                }
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut diag = Vec::with_capacity(n);
        col_ptr.push(0);
        for (j, c) in cols.iter_mut().enumerate() {
            c.sort_unstable();
            c.dedup();
            diag.push(row_idx.len() + c.iter().position(|&r| r == j).expect("diagonal present"));
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        drop(cols);
        let find = |r: usize, c: usize| -> u32 {
            let s = &row_idx[col_ptr[c]..col_ptr[c + 1]];
            (col_ptr[c] + s.binary_search(&r).expect("entry in pattern")) as u32
        };
        let mut elem_start = Vec::with_capacity(rec.elems.len() + 1);
        let mut slots = Vec::new();
        for e in &rec.elems {
            elem_start.push(slots.len());
            let k = e.iter().take_while(|&&v| v != usize::MAX).count();
            let m = 3 * k;
            // Column-major over the element's dense Hessian.
            for jc in 0..m {
                for ir in 0..m {
                    let (da, db) = (dof[e[ir / 3]], dof[e[jc / 3]]);
                    if da == usize::MAX || db == usize::MAX {
                        slots.push(SKIP);
                        continue;
                    }
                    let (gr, gc) = (da + ir % 3, db + jc % 3);
                    slots.push(if gr >= gc { find(gr, gc) } else { SKIP });
                }
            }
        }
        elem_start.push(slots.len());
        Ok(Pattern {
            n,
            dof,
            col_ptr,
            row_idx,
            diag,
            elem_start,
            slots,
            elem_verts: rec.elems,
        })
    }

    /// A pattern with no elements from the sorted lower-triangle rows of each column (each
    /// holding its diagonal): for tests of the linear solver on hand-made matrices.
    #[cfg(test)]
    pub(crate) fn from_lower_columns(cols: &[Vec<usize>]) -> Pattern {
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        let mut diag = Vec::new();
        for (j, c) in cols.iter().enumerate() {
            diag.push(row_idx.len() + c.iter().position(|&r| r == j).expect("diagonal"));
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        Pattern {
            n: cols.len(),
            dof: Vec::new(),
            col_ptr,
            row_idx,
            diag,
            elem_start: vec![0],
            slots: Vec::new(),
            elem_verts: Vec::new(),
        }
    }

    /// Number of stored (lower-triangle) entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// The value index of lower-triangle entry `(row, col)` (`row ≥ col`), if stored.
    fn entry(&self, row: usize, col: usize) -> Option<usize> {
        let s = &self.row_idx[self.col_ptr[col]..self.col_ptr[col + 1]];
        s.binary_search(&row).ok().map(|i| self.col_ptr[col] + i)
    }

    /// True when the Hessian has room for the coupling of vertices `a` and `b` (always, when
    /// one of them is pinned).
    pub fn couples(&self, a: usize, b: usize) -> bool {
        let (da, db) = (self.dof[a], self.dof[b]);
        da == usize::MAX || db == usize::MAX || self.entry(da.max(db), da.min(db)).is_some()
    }

    /// Adds an element that is not one of the model's (a contact pair) into `values` and
    /// `grad`: its gradient over `verts` (vertex-major) and dense Hessian (column-major).
    /// Entries the pattern has no room for are dropped; returns how many were.
    pub fn add_element(
        &self,
        values: &mut [f64],
        grad: &mut [f64],
        verts: &[usize],
        g: &[f64],
        h: &[f64],
    ) -> usize {
        let m = 3 * verts.len();
        let mut dropped = 0;
        for (a, &va) in verts.iter().enumerate() {
            let da = self.dof[va];
            if da == usize::MAX {
                continue;
            }
            for c in 0..3 {
                grad[da + c] += g[3 * a + c];
            }
            for (b, &vb) in verts.iter().enumerate() {
                let db = self.dof[vb];
                if db == usize::MAX {
                    continue;
                }
                for r in 0..3 {
                    for c in 0..3 {
                        let (gr, gc) = (da + r, db + c);
                        if gr < gc {
                            continue;
                        }
                        match self.entry(gr, gc) {
                            Some(k) => values[k] += h[(3 * b + c) * m + 3 * a + r],
                            None => dropped += 1,
                        }
                    }
                }
            }
        }
        dropped
    }

    /// True when `model` still has the elements this pattern was built for.
    pub fn matches(&self, model: &ShellModel) -> bool {
        let mut it = model.element_vertices();
        self.elem_verts.iter().all(|e| it.next() == Some(*e)) && it.next().is_none()
    }
}

/// Fills values, gradient and energy in one [`ShellModel::eval`] pass.
pub struct Assembler<'a> {
    pat: &'a Pattern,
    /// Hessian values (lower triangle, pattern order).
    pub values: &'a mut [f64],
    /// Gradient over free dofs.
    pub grad: &'a mut [f64],
    elem: usize,
    /// Total energy of the elements seen.
    pub energy: f64,
}

impl<'a> Assembler<'a> {
    /// Zeroes `values` and `grad` and starts a fill.
    pub fn new(pat: &'a Pattern, values: &'a mut [f64], grad: &'a mut [f64]) -> Assembler<'a> {
        values.fill(0.0);
        grad.fill(0.0);
        Assembler {
            pat,
            values,
            grad,
            elem: 0,
            energy: 0.0,
        }
    }
}

impl ElementSink for Assembler<'_> {
    #[inline]
    fn add(&mut self, verts: &[usize], energy: f64, grad: &[f64], hess: Option<&[f64]>) {
        self.energy += energy;
        for (a, &v) in verts.iter().enumerate() {
            let d = self.pat.dof[v];
            if d != usize::MAX {
                for c in 0..3 {
                    self.grad[d + c] += grad[3 * a + c];
                }
            }
        }
        if verts.len() >= 3 {
            let k = self.elem;
            self.elem += 1;
            debug_assert!(self.pat.elem_verts[k][..verts.len()] == *verts);
            if let Some(h) = hess {
                let slots = &self.pat.slots[self.pat.elem_start[k]..self.pat.elem_start[k + 1]];
                for (s, &hv) in slots.iter().zip(h) {
                    if *s != SKIP {
                        self.values[*s as usize] += hv;
                    }
                }
            }
        }
    }
}

/// `y = A x` for the symmetric matrix stored as its lower triangle in `pat` / `values`.
pub fn sym_matvec(pat: &Pattern, values: &[f64], x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    for j in 0..pat.n {
        let xj = x[j];
        let mut acc = 0.0;
        let range = pat.col_ptr[j]..pat.col_ptr[j + 1];
        for (&i, &a) in pat.row_idx[range.clone()].iter().zip(&values[range]) {
            if i == j {
                acc += a * xj;
            } else {
                y[i] += a * xj;
                acc += a * x[i];
            }
        }
        y[j] += acc;
    }
}
