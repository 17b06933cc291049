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
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::assembly::{sym_matvec, Pattern};

/// How the linear systems are solved.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LinearOptions {
    /// Reuse the last numeric factorisation as a CG preconditioner while it pays: CG gives
    /// up (and the matrix is refactored) after as many iterations as cost about half a
    /// factorisation, estimated from the factor's size (not from timings, so results are
    /// the same on every machine).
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
            reuse_factorization: true,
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
    mem: MemBuffer,
    shifted: Vec<f64>,
    /// Counters since creation.
    pub stats: LinearStats,
    /// CG iterations of the last reuse (a refactor is forced when it grows).
    last_cg: usize,
    /// CG iterations that cost about half a numeric factorisation.
    cg_budget: usize,
}

/// The linear solve failed even with regularisation.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveFailed(pub String);

impl LinearSolver {
    /// Computes the symbolic factorisation of `pat`.
    ///
    /// # Errors
    /// [`SolveFailed`] when faer cannot analyse the pattern (out of memory).
    pub fn new(pat: &Pattern) -> Result<LinearSolver, SolveFailed> {
        let sym =
            SymbolicSparseColMatRef::new_checked(pat.n, pat.n, &pat.col_ptr, None, &pat.row_idx);
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| SolveFailed(format!("symbolic factorisation: {e:?}")))?;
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

    fn factor(&mut self, pat: &Pattern, values: &[f64]) -> Result<(), SolveFailed> {
        let t0 = std::time::Instant::now();
        let mean_diag =
            pat.diag.iter().map(|&d| values[d].abs()).sum::<f64>() / pat.n.max(1) as f64;
        let mut mu = 0.0;
        for attempt in 0..12 {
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
            if res.is_ok() {
                if attempt > 0 {
                    self.stats.regularized += 1;
                }
                self.have_factor = true;
                self.shift = mu;
                self.stats.factor_seconds += t0.elapsed().as_secs_f64();
                return Ok(());
            }
            mu = if mu == 0.0 { 1e-8 } else { mu * 10.0 };
        }
        self.have_factor = false;
        self.stats.factor_seconds += t0.elapsed().as_secs_f64();
        Err(SolveFailed(
            "the Hessian is not positive definite even with a diagonal shift of 1e3".into(),
        ))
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
    /// [`SolveFailed`] when the matrix cannot be factored even with regularisation.
    pub fn solve(
        &mut self,
        pat: &Pattern,
        values: &[f64],
        b: &[f64],
        x: &mut [f64],
        opts: &LinearOptions,
    ) -> Result<(), SolveFailed> {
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
