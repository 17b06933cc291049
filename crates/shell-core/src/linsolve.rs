//! The sparse linear solve of each Newton step: faer's supernodal/simplicial Cholesky, with
//! the symbolic factorisation computed once per pattern (the faer model) and, optionally, the
//! numeric factorisation reused across iterations and steps as a preconditioner for conjugate
//! gradients on the current matrix, refactoring only when CG stops converging quickly.
//!
//! Indefinite matrices (a compressed membrane, a hinge bent far from rest, a quasi-static
//! problem with free rigid modes) are handled by a documented regularisation rather than
//! per-element eigenvalue clamping: when the factorisation reports a non-positive pivot, the
//! solve retries with `A + μ·diag(A)` (Levenberg–Marquardt), μ growing tenfold from 1e-8.
//! Clamping every 12×12 hinge Hessian would cost an eigen-decomposition per element per
//! iteration (several µs each, more than the whole hinge kernel), while the shift costs
//! nothing when the matrix is positive definite, which the inertia term of the dynamic
//! integrators makes it almost always.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::LltError;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::assembly::{sym_matvec, Pattern};

/// How the linear systems are solved.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LinearOptions {
    /// Reuse the last numeric factorisation as a CG preconditioner: CG gives up (and the
    /// matrix is refactored) after as many iterations as cost about half a factorisation,
    /// estimated from the factor's size (not from timings, so results are the same on every
    /// machine). Off by default: on the folds measured in docs/solver.md the matrix changes
    /// too much between Newton iterations, CG spends what the skipped factorisations saved,
    /// and steps take longer with it.
    pub reuse_factorization: bool,
    /// CG iterations allowed before giving up on the old factor and refactoring.
    pub max_cg_iterations: usize,
    /// Relative residual CG must reach. Newton needs only an approximate direction (the line
    /// search guards the step), so this is loose.
    pub cg_tolerance: f64,
}

impl Default for LinearOptions {
    fn default() -> Self {
        LinearOptions {
            reuse_factorization: false,
            max_cg_iterations: 20,
            cg_tolerance: 1e-3,
        }
    }
}

/// Counters of the linear solver.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct LinearStats {
    /// Numeric factorisations.
    pub factorizations: usize,
    /// Symbolic factorisations.
    pub symbolic_factorizations: usize,
    /// Conjugate-gradient iterations.
    pub cg_iterations: usize,
    /// Solves that needed the diagonal shift.
    pub regularized: usize,
    /// Solves answered by preconditioned CG with an old factor.
    pub reused: usize,
    /// Seconds spent in numeric factorisation.
    pub factor_seconds: f64,
    /// Seconds spent in triangular solves and CG.
    pub solve_seconds: f64,
}

/// A sparse Cholesky solver bound to one [`Pattern`].
pub struct LinearSolver {
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    have_factor: bool,
    /// Shift the current factor was computed with.
    shift: f64,
    /// The rung of the last shift that factored (`1e-8 × 10^rung`): an indefinite matrix's
    /// retries start a rung below it rather than at 1e-8 (the matrices of one run need
    /// alike shifts).
    last_rung: i32,
    mem: MemBuffer,
    shifted: Vec<f64>,
    /// Counters since creation.
    pub stats: LinearStats,
    /// CG iterations of the last reuse (a refactor is forced when it grows).
    last_cg: usize,
    /// CG iterations that cost about half a numeric factorisation.
    cg_budget: usize,
}

/// Why a linear solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// faer could not analyse the pattern (out of memory, or an index overflow).
    #[error("symbolic factorisation of the {n}×{n} stiffness matrix failed: {reason}")]
    Symbolic {
        /// The matrix size (free dofs).
        n: usize,
        /// faer's error.
        reason: String,
    },
    /// The matrix has a non-positive pivot even with the largest diagonal shift.
    #[error(
        "the stiffness matrix is not positive definite at free dof {dof} \
         (even with a diagonal shift of {shift:e} × diag)"
    )]
    NotPositiveDefinite {
        /// The free dof (row of the matrix, in the pattern's numbering) whose pivot failed
        /// first, without a shift.
        dof: usize,
        /// The largest relative shift tried.
        shift: f64,
    },
}

impl LinearSolver {
    /// Computes the symbolic factorisation of `pat`.
    ///
    /// # Errors
    /// [`SolveError::Symbolic`] when faer cannot analyse the pattern (out of memory).
    pub fn new(pat: &Pattern) -> Result<LinearSolver, SolveError> {
        let sym =
            SymbolicSparseColMatRef::new_checked(pat.n, pat.n, &pat.col_ptr, None, &pat.row_idx);
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| SolveError::Symbolic {
            n: pat.n,
            reason: format!("{e:?}"),
        })?;
        let scratch = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let l_values = vec![0.0; symbolic.len_val()];
        // A factorisation costs about nnz(L)²/n flops, a CG iteration about 2 nnz(L) (two
        // triangular solves; the product with A is cheaper): half a factorisation buys about
        // nnz(L)/(4n) iterations.
        let cg_budget = ((symbolic.len_val() as f64 / (4.0 * pat.n.max(1) as f64)).round()
            as usize)
            .clamp(2, 60);
        Ok(LinearSolver {
            symbolic,
            l_values,
            have_factor: false,
            shift: 0.0,
            last_rung: 0,
            mem: MemBuffer::new(scratch),
            shifted: Vec::new(),
            stats: LinearStats {
                symbolic_factorizations: 1,
                ..LinearStats::default()
            },
            last_cg: 0,
            cg_budget,
        })
    }

    /// Forgets the numeric factor (the next solve refactors).
    pub fn invalidate(&mut self) {
        self.have_factor = false;
    }

    fn factor(&mut self, pat: &Pattern, values: &[f64]) -> Result<(), SolveError> {
        let t0 = std::time::Instant::now();
        let mean_diag =
            pat.diag.iter().map(|&d| values[d].abs()).sum::<f64>() / pat.n.max(1) as f64;
        // Unshifted first, then `1e-8 × 10^rung` from a rung below the last that worked.
        let mut rung: Option<i32> = None;
        let mut mu = 0.0;
        let mut first_failure = None;
        for attempt in 0..12 {
            mu = rung.map_or(0.0, |k| 1e-8 * 10f64.powi(k));
            let a: &[f64] = if mu == 0.0 {
                values
            } else {
                self.shifted.clear();
                self.shifted.extend_from_slice(values);
                for &d in &pat.diag {
                    // Scale by the diagonal, floored so that zero rows (free rigid modes of a
                    // quasi-static sheet) are shifted too.
                    self.shifted[d] += mu * values[d].abs().max(1e-6 * mean_diag);
                }
                &self.shifted
            };
            let sym = SymbolicSparseColMatRef::new_checked(
                pat.n,
                pat.n,
                &pat.col_ptr,
                None,
                &pat.row_idx,
            );
            let mat = SparseColMatRef::new(sym, a);
            let res = self.symbolic.factorize_numeric_llt::<f64>(
                &mut self.l_values,
                mat,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.mem),
                Default::default(),
            );
            self.stats.factorizations += 1;
            match res {
                Ok(_) => {
                    if attempt > 0 {
                        self.stats.regularized += 1;
                    }
                    self.have_factor = true;
                    self.shift = mu;
                    if let Some(k) = rung {
                        self.last_rung = k;
                    }
                    self.stats.factor_seconds += t0.elapsed().as_secs_f64();
                    return Ok(());
                }
                Err(LltError::NonPositivePivot { index }) => {
                    first_failure = first_failure.or_else(|| self.failed_dof(index));
                }
            }
            rung = Some(rung.map_or((self.last_rung - 1).max(0), |k| k + 1));
        }
        self.have_factor = false;
        self.stats.factor_seconds += t0.elapsed().as_secs_f64();
        Err(SolveError::NotPositiveDefinite {
            dof: first_failure.unwrap_or(0),
            shift: mu,
        })
    }

    /// The original row of the pivot faer reports as non-positive. faer counts the pivot in
    /// the fill-reducing ordering: the simplicial factorisation reports it one-based, the
    /// supernodal one zero-based.
    fn failed_dof(&self, index: usize) -> Option<usize> {
        let n = self.symbolic.ncols();
        let permuted = match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(_) => index.checked_sub(1)?,
            SymbolicCholeskyRaw::Supernodal(_) => index,
        };
        if permuted >= n {
            return None;
        }
        Some(match self.symbolic.perm() {
            Some(p) => p.arrays().0[permuted],
            None => permuted,
        })
    }

    fn apply_factor(&mut self, rhs: &mut [f64]) {
        let llt = LltRef::<'_, usize, f64>::new(&self.symbolic, &self.l_values);
        let n = rhs.len();
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.mem),
        );
    }

    /// Solves `A x = b` for the symmetric matrix in `pat` / `values` (lower triangle).
    ///
    /// With reuse on and a factor at hand, runs CG preconditioned by the old factor; falls
    /// back to (re)factoring when CG does not converge within the budget.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] when the matrix cannot be factored even with
    /// regularisation.
    pub fn solve(
        &mut self,
        pat: &Pattern,
        values: &[f64],
        b: &[f64],
        x: &mut [f64],
        opts: &LinearOptions,
    ) -> Result<(), SolveError> {
        let t0 = std::time::Instant::now();
        let try_reuse = opts.reuse_factorization
            && self.have_factor
            && self.last_cg <= opts.max_cg_iterations.min(self.cg_budget) / 2;
        if try_reuse && self.pcg(pat, values, b, x, opts) {
            self.stats.reused += 1;
            self.stats.solve_seconds += t0.elapsed().as_secs_f64();
            return Ok(());
        }
        let f0 = self.stats.factor_seconds;
        self.factor(pat, values)?;
        x.copy_from_slice(b);
        self.apply_factor(x);
        self.last_cg = 0;
        // Everything but the factorisation, failed CG attempts included.
        self.stats.solve_seconds += t0.elapsed().as_secs_f64() - (self.stats.factor_seconds - f0);
        Ok(())
    }

    /// Preconditioned CG from x = 0; true when it converged.
    fn pcg(
        &mut self,
        pat: &Pattern,
        values: &[f64],
        b: &[f64],
        x: &mut [f64],
        opts: &LinearOptions,
    ) -> bool {
        let n = b.len();
        let bnorm = norm(b);
        x.fill(0.0);
        if bnorm == 0.0 {
            return true;
        }
        let mut r = b.to_vec();
        let mut z = r.clone();
        self.apply_factor(&mut z);
        let mut p = z.clone();
        let mut ap = vec![0.0; n];
        let mut rz = dot(&r, &z);
        let budget = opts.max_cg_iterations.min(self.cg_budget);
        for it in 1..=budget {
            sym_matvec(pat, values, &p, &mut ap);
            let pap = dot(&p, &ap);
            if pap.is_nan() || pap <= 0.0 || !pap.is_finite() {
                self.stats.cg_iterations += it;
                self.last_cg = usize::MAX;
                return false;
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            if norm(&r) <= opts.cg_tolerance * bnorm {
                self.stats.cg_iterations += it;
                self.last_cg = it;
                return true;
            }
            z.copy_from_slice(&r);
            self.apply_factor(&mut z);
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        self.stats.cg_iterations += budget;
        self.last_cg = usize::MAX;
        false
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 3D grid Laplacian (7-point stencil, shifted to be positive definite) on `k³` nodes:
    /// its pattern and values.
    fn grid_laplacian(k: usize) -> (Pattern, Vec<f64>) {
        let id = |i: usize, j: usize, l: usize| (i * k + j) * k + l;
        let mut cols = Vec::new();
        let mut vals = Vec::new();
        for i in 0..k {
            for j in 0..k {
                for l in 0..k {
                    let mut c = vec![id(i, j, l)];
                    let mut v = vec![6.5];
                    for (di, dj, dl) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                        if i + di < k && j + dj < k && l + dl < k {
                            c.push(id(i + di, j + dj, l + dl));
                            v.push(-1.0);
                        }
                    }
                    let mut order: Vec<usize> = (0..c.len()).collect();
                    order.sort_by_key(|&a| c[a]);
                    cols.push(order.iter().map(|&a| c[a]).collect::<Vec<_>>());
                    vals.extend(order.iter().map(|&a| v[a]));
                }
            }
        }
        (Pattern::from_lower_columns(&cols), vals)
    }

    fn failing_dof(k: usize, bad: usize, supernodal: bool) -> usize {
        let (pat, mut vals) = grid_laplacian(k);
        let mut solver = LinearSolver::new(&pat).unwrap();
        assert_eq!(
            matches!(solver.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_)),
            supernodal,
            "faer chose the other factorisation for this size"
        );
        let b = vec![1.0; pat.n];
        let mut x = vec![0.0; pat.n];
        solver
            .solve(&pat, &vals, &b, &mut x, &LinearOptions::default())
            .unwrap();
        vals[pat.diag[bad]] = f64::NAN;
        match solver.solve(&pat, &vals, &b, &mut x, &LinearOptions::default()) {
            Err(SolveError::NotPositiveDefinite { dof, .. }) => dof,
            other => panic!("expected a failed factorisation, got {other:?}"),
        }
    }

    #[test]
    fn a_failed_pivot_names_its_dof_in_the_simplicial_factorisation() {
        for bad in [0, 7, 26] {
            assert_eq!(failing_dof(3, bad, false), bad);
        }
    }

    #[test]
    fn a_failed_pivot_names_its_dof_in_the_supernodal_factorisation() {
        for bad in [0, 500, 3374] {
            assert_eq!(failing_dof(15, bad, true), bad);
        }
    }

    /// An indefinite matrix (the grid Laplacian's diagonal lowered below its stencil's
    /// spread) factors with the shift 0.1 after eight failures from 1e-8 up; the next one
    /// starts a decade below that shift, and solves the same system with the same shift.
    #[test]
    fn shifted_factorisations_start_from_the_last_shift_that_worked() {
        let (pat, mut vals) = grid_laplacian(3);
        for &d in &pat.diag {
            vals[d] = 4.0;
        }
        let mut solver = LinearSolver::new(&pat).unwrap();
        let b: Vec<f64> = (0..pat.n).map(|i| (i as f64 * 0.37).sin()).collect();
        // Factorisations, shift and solution of one solve.
        let solve = |solver: &mut LinearSolver, vals: &[f64]| {
            let before = solver.stats.factorizations;
            let mut x = vec![0.0; pat.n];
            solver
                .solve(&pat, vals, &b, &mut x, &LinearOptions::default())
                .unwrap();
            (solver.stats.factorizations - before, solver.shift, x)
        };
        let (first, shift1, x1) = solve(&mut solver, &vals);
        let (second, shift2, x2) = solve(&mut solver, &vals);
        assert_eq!(
            (first, shift1),
            (9, 1e-8 * 1e7),
            "unshifted, then 1e-8 … 1e-1"
        );
        assert_eq!((second, shift2), (3, shift1), "unshifted, 1e-2, then 1e-1");
        assert_eq!(x1, x2);
        // A matrix that needs no shift still factors unshifted.
        for &d in &pat.diag {
            vals[d] = 6.5;
        }
        let (third, shift3, _) = solve(&mut solver, &vals);
        assert_eq!((third, shift3), (1, 0.0));
    }

    #[test]
    fn solve_errors_are_std_errors_with_the_dof() {
        let e: Box<dyn std::error::Error> = Box::new(SolveError::NotPositiveDefinite {
            dof: 12,
            shift: 1e3,
        });
        assert!(e.to_string().contains("free dof 12"), "{e}");
    }
}
