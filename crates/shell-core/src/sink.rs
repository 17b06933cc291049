//! Receivers of per-element energies and derivatives from [`crate::ShellModel::eval`].

/// Receives each element's contribution during [`crate::ShellModel::eval`].
///
/// `verts` are the element's global vertex indices (1 for loads, 3 for faces, 4 for hinges);
/// `grad` has `3 · verts.len()` entries, vertex-major (`[x0, y0, z0, x1, …]` in the element's
/// vertex order); `hess`, when the evaluation asked for Hessians and the element has a nonzero
/// one, is the dense `3n × 3n` symmetric Hessian in column-major order. Loads (gravity, point
/// forces) are linear and pass `None`. Under [`crate::Eval::Energy`] faces and hinges pass
/// zero gradients (only their energies are computed).
///
/// An element at a documented barrier (tan-form hinge at ±180°, collapsed neo-Hookean face)
/// passes `energy = +∞` with a zero gradient and Hessian.
pub trait ElementSink {
    /// One element's contribution.
    fn add(&mut self, verts: &[usize], energy: f64, grad: &[f64], hess: Option<&[f64]>);
}

/// Ignores everything (when only the returned [`crate::EnergyBreakdown`] is wanted).
#[derive(Copy, Clone, Debug, Default)]
pub struct NullSink;

impl ElementSink for NullSink {
    fn add(&mut self, _: &[usize], _: f64, _: &[f64], _: Option<&[f64]>) {}
}

/// Accumulates the global gradient, a flat vector of length `3N`.
#[derive(Clone, Debug)]
pub struct GradientSink {
    /// The gradient so far.
    pub grad: Vec<f64>,
}

impl GradientSink {
    /// A zero gradient for `n_vertices` vertices.
    pub fn new(n_vertices: usize) -> GradientSink {
        GradientSink {
            grad: vec![0.0; 3 * n_vertices],
        }
    }
}

impl ElementSink for GradientSink {
    #[inline]
    fn add(&mut self, verts: &[usize], _: f64, grad: &[f64], _: Option<&[f64]>) {
        for (a, &v) in verts.iter().enumerate() {
            for d in 0..3 {
                self.grad[3 * v + d] += grad[3 * a + d];
            }
        }
    }
}

/// Accumulates the gradient and the dense global Hessian (`3N × 3N`, column-major): for small
/// meshes and tests only.
#[derive(Clone, Debug)]
pub struct DenseSink {
    /// Number of degrees of freedom, 3N.
    pub dim: usize,
    /// The gradient so far.
    pub grad: Vec<f64>,
    /// The Hessian so far, column-major `dim × dim`.
    pub hess: Vec<f64>,
}

impl DenseSink {
    /// Zeros for `n_vertices` vertices.
    pub fn new(n_vertices: usize) -> DenseSink {
        let dim = 3 * n_vertices;
        DenseSink {
            dim,
            grad: vec![0.0; dim],
            hess: vec![0.0; dim * dim],
        }
    }
}

impl ElementSink for DenseSink {
    fn add(&mut self, verts: &[usize], _: f64, grad: &[f64], hess: Option<&[f64]>) {
        let m = 3 * verts.len();
        for (a, &v) in verts.iter().enumerate() {
            for d in 0..3 {
                self.grad[3 * v + d] += grad[3 * a + d];
            }
        }
        let Some(h) = hess else { return };
        for (ca, &cv) in verts.iter().enumerate() {
            for cd in 0..3 {
                let gc = 3 * cv + cd;
                let lc = 3 * ca + cd;
                for (ra, &rv) in verts.iter().enumerate() {
                    for rd in 0..3 {
                        self.hess[gc * self.dim + 3 * rv + rd] += h[lc * m + 3 * ra + rd];
                    }
                }
            }
        }
    }
}

/// Accumulates the gradient and the Hessian as `(row, col, value)` triplets (duplicates to be
/// summed), lower triangle only (`row ≥ col`), ready for a sparse symmetric factorisation.
#[derive(Clone, Debug)]
pub struct TripletSink {
    /// The gradient so far.
    pub grad: Vec<f64>,
    /// Lower-triangle Hessian entries.
    pub triplets: Vec<(usize, usize, f64)>,
}

impl TripletSink {
    /// Empty, for `n_vertices` vertices.
    pub fn new(n_vertices: usize) -> TripletSink {
        TripletSink {
            grad: vec![0.0; 3 * n_vertices],
            triplets: Vec::new(),
        }
    }
}

impl ElementSink for TripletSink {
    fn add(&mut self, verts: &[usize], _: f64, grad: &[f64], hess: Option<&[f64]>) {
        let m = 3 * verts.len();
        for (a, &v) in verts.iter().enumerate() {
            for d in 0..3 {
                self.grad[3 * v + d] += grad[3 * a + d];
            }
        }
        let Some(h) = hess else { return };
        for lc in 0..m {
            let gc = 3 * verts[lc / 3] + lc % 3;
            for lr in 0..m {
                let gr = 3 * verts[lr / 3] + lr % 3;
                if gr >= gc {
                    self.triplets.push((gr, gc, h[lc * m + lr]));
                }
            }
        }
    }
}
