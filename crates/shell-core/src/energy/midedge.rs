//! Mid-edge bending: the plate's bending energy on a discrete second fundamental form
//! (the "average" mid-edge formulation of Weischedel 2012 and of libshell, with the
//! St. Venant–Kirchhoff plate energy of Chen et al. 2018, "Physical validation of
//! simulators in computer graphics").
//!
//! A face `(q₀, q₁, q₂)` bends with the normals at its edges' midpoints. The edge opposite
//! `qᵢ` has the normal `mᵢ = n + nᵢ`, the sum of the face's normal and its neighbour's across
//! that edge (both `(b − a) × (c − a)`, twice the area long, so larger faces weigh more); an
//! edge with no neighbour, or a crease edge, takes the face's own normal (`nᵢ = 0`: a crease
//! bends through its own spring, not through the faces beside it). With
//! `wᵢ = q_{i+1} + q_{i+2} − 2qᵢ` (twice the vector from `qᵢ` to the edge's midpoint) and
//! `Iᵢ = wᵢ · mᵢ / |mᵢ|` (the face's own normal drops out, as `wᵢ` lies in the face), the
//! second fundamental form in the face's barycentric basis `(q₁ − q₀, q₂ − q₀)` is
//!
//! `II = [[I₀ + I₁, I₀], [I₀, I₀ + I₂]]`,
//!
//! and the face's energy is the St. Venant–Kirchhoff plate energy of its change from the
//! rest form `ĪI`:
//!
//! `E = (t³/12) Ā [α/2 tr(M)² + β tr(M²)]`, `M = ā⁻¹ (II − ĪI)`,
//!
//! with `ā` the rest first fundamental form (`āⱼₖ = ēⱼ · ēₖ` of the rest edges `ē₁ = q̄₁ − q̄₀`,
//! `ē₂ = q̄₂ − q̄₀`), `Ā = ½√det ā` the rest area, and the plane-stress Lamé constants
//! `α = Eν/(1 − ν²)`, `β = E/(2(1 + ν))`. For a uniform curvature `κ` along a unit direction
//! the density is `(t³/12)(α/2 + β) κ² = (D/2) κ²`, `D = E t³/(12(1 − ν²))`: the plate, with
//! the material's own Poisson ratio (unlike the hinge, whose energy on near-equilateral
//! meshes has a bending Poisson ratio set by the mesh, not the material).
//!
//! An edge shared with a clamp (a face held rigid, [`MidedgeRest::held`]) counts twice,
//! `Iᵢ = 2 wᵢ · mᵢ / |mᵢ|`: the clamp holds the paper's slope there, so the normal at the
//! edge is the clamp's, whose angle to the face is twice the average's (to first order).
//! Taking the clamp's normal itself would give `|wᵢ| sin θ` for a face turned by θ against
//! the clamp, which falls back to zero as the face folds flat onto it (a roll-up found that
//! state); the doubled average grows with θ up to 180° as every other edge does.
//!
//! Derivatives: exact, by the chain rule through the three entries (the energy is quadratic
//! in them) with each entry's derivatives in closed form ([`midedge_energy_derivatives`]),
//! over the element's 18 coordinates (`q₀, q₁, q₂` and the three opposite vertices; a
//! missing one has no coordinates that matter); [`midedge_energy_derivatives_dual`]
//! computes the same by dual numbers, as the tests' reference.

use nalgebra::{Matrix2, SMatrix, SVector};
use num_dual::{hessian, Dual2SVec64, DualNum};

use crate::dual::V3;
use crate::energy::{Mat12, Vec12};
use crate::Vec3;

/// How plain (non-crease) paper bends.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum BendingModel {
    /// Discrete Shells' hinges on the interior edges (`k = D/6` per edge).
    #[default]
    Hinge,
    /// The plate's energy on each face's mid-edge second fundamental form (this module).
    Midedge,
}

impl BendingModel {
    /// The model's name, as [`BendingModel::from_name`] reads it.
    pub fn name(&self) -> &'static str {
        match self {
            BendingModel::Hinge => "hinge",
            BendingModel::Midedge => "midedge",
        }
    }

    /// The model named `name` ("hinge" or "midedge").
    ///
    /// # Errors
    /// A message naming the choices.
    pub fn from_name(name: &str) -> Result<BendingModel, String> {
        match name {
            "hinge" => Ok(BendingModel::Hinge),
            "midedge" => Ok(BendingModel::Midedge),
            other => Err(format!(
                "unknown bending model \"{other}\"; choices: hinge, midedge"
            )),
        }
    }
}

/// An element's gradient (18: the face's three vertices, then the three opposite ones).
pub type Vec18 = SVector<f64, 18>;
/// An element's Hessian.
pub type Mat18 = SMatrix<f64, 18, 18>;

/// Rest data of one face for mid-edge bending.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct MidedgeRest {
    /// `ā⁻¹`.
    pub abar_inv: Matrix2<f64>,
    /// `Ā`, the rest area (m²).
    pub area: f64,
    /// The rest second fundamental form `ĪI` (zero for flat paper).
    pub b_bar: Matrix2<f64>,
    /// Per edge (opposite `qᵢ`): the neighbour across it is held rigid (a clamp), whose
    /// normal the paper takes at the edge (its entry counts twice; module docs).
    pub held: [bool; 3],
}

impl MidedgeRest {
    /// The rest data of the flat (or any) triangle `q̄`, with rest form `b_bar`; `None` for
    /// a degenerate triangle.
    pub fn new(q: [Vec3; 3], b_bar: Matrix2<f64>) -> Option<MidedgeRest> {
        let (e1, e2) = (q[1] - q[0], q[2] - q[0]);
        let abar = Matrix2::new(e1.dot(&e1), e1.dot(&e2), e1.dot(&e2), e2.dot(&e2));
        let det = abar.determinant();
        if !(det > 0.0 && det.is_finite()) {
            return None;
        }
        Some(MidedgeRest {
            abar_inv: abar.try_inverse()?,
            area: 0.5 * det.sqrt(),
            b_bar,
            held: [false; 3],
        })
    }
}

/// The plate constants of the energy: `t³/12`, `α`, `β`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PlateConstants {
    /// `t³/12` (m³).
    pub thickness_cubed_12: f64,
    /// Plane-stress first Lamé constant `Eν/(1 − ν²)` (Pa).
    pub alpha: f64,
    /// Shear modulus `E/(2(1 + ν))` (Pa).
    pub beta: f64,
}

impl PlateConstants {
    /// The constants of `material`.
    pub fn of(material: &crate::Material) -> PlateConstants {
        PlateConstants {
            thickness_cubed_12: material.thickness().powi(3) / 12.0,
            alpha: material.lame_alpha(),
            beta: material.lame_beta(),
        }
    }
}

/// The entries `(I₀, I₁, I₂)` of the face `q` with opposite vertices `o` (`None`: the
/// edge bends as a boundary) and neighbours `held` rigid. The neighbour across the edge
/// opposite `qᵢ` is the face `(q_{i+2}, q_{i+1}, oᵢ)`: the shared edge reversed, as in a
/// consistently oriented mesh.
fn entries<S: DualNum<Primitive = f64> + Copy>(
    q: [V3<S>; 3],
    o: [Option<V3<S>>; 3],
    held: [bool; 3],
) -> [S; 3] {
    let n = q[1].sub(q[0]).cross(q[2].sub(q[0]));
    let unit = |v: V3<S>| {
        let l = v.norm2().sqrt();
        V3 {
            x: v.x / l,
            y: v.y / l,
            z: v.z / l,
        }
    };
    std::array::from_fn(|i| {
        let (a, b) = (q[(i + 1) % 3], q[(i + 2) % 3]);
        let w = a.add(b).sub(q[i].scale(2.0));
        let m = match o[i] {
            Some(oi) => {
                let across = a.sub(b).cross(oi.sub(b));
                unit(n).add(unit(across))
            }
            None => n,
        };
        let entry = w.dot(m) / m.dot(m).sqrt();
        if held[i] {
            entry * 2.0
        } else {
            entry
        }
    })
}

/// The face's energy in any scalar.
fn energy_of<S: DualNum<Primitive = f64> + Copy>(
    rest: &MidedgeRest,
    c: &PlateConstants,
    q: [V3<S>; 3],
    o: [Option<V3<S>>; 3],
) -> S {
    let [i0, i1, i2] = entries(q, o, rest.held);
    // D = II − ĪI (symmetric), M = ā⁻¹ D.
    let d = [
        [i0 + i1 - rest.b_bar[(0, 0)], i0 - rest.b_bar[(0, 1)]],
        [i0 - rest.b_bar[(1, 0)], i0 + i2 - rest.b_bar[(1, 1)]],
    ];
    let a = rest.abar_inv;
    let m = |r: usize, k: usize| d[0][k] * a[(r, 0)] + d[1][k] * a[(r, 1)];
    let (m00, m01, m10, m11) = (m(0, 0), m(0, 1), m(1, 0), m(1, 1));
    let tr = m00 + m11;
    let tr_m2 = m00 * m00 + m01 * m10 * 2.0 + m11 * m11;
    (tr * tr * (0.5 * c.alpha) + tr_m2 * c.beta) * (c.thickness_cubed_12 * rest.area)
}

/// The second fundamental form `II` of the face `q` with opposite vertices `o` and
/// neighbours `held` rigid ([`MidedgeRest::held`]), in its barycentric basis.
pub fn second_fundamental_form(
    q: &[Vec3; 3],
    o: &[Option<Vec3>; 3],
    held: [bool; 3],
) -> Matrix2<f64> {
    let [i0, i1, i2] = entries::<f64>(
        q.map(|v| V3::lift(&v)),
        o.map(|v| v.map(|v| V3::lift(&v))),
        held,
    );
    Matrix2::new(i0 + i1, i0, i0, i0 + i2)
}

/// The face's bending energy at `q` (its three vertices) with opposite vertices `o`.
pub fn midedge_energy(
    rest: &MidedgeRest,
    c: &PlateConstants,
    q: &[Vec3; 3],
    o: &[Option<Vec3>; 3],
) -> f64 {
    energy_of::<f64>(
        rest,
        c,
        q.map(|v| V3::lift(&v)),
        o.map(|v| v.map(|v| V3::lift(&v))),
    )
}

/// The energy with its gradient and Hessian over the 18 coordinates `(q₀, q₁, q₂, o₀, o₁,
/// o₂)` (the rows of a missing opposite vertex are zero), by the chain rule through the
/// entries: the energy is quadratic in `(I₀, I₁, I₂)`, so
/// `∇E = Σ ∂E/∂Iₖ ∇Iₖ` and `∇²E = Σ ∂²E/∂Iₖ∂Iₗ ∇Iₖ ∇Iₗᵀ + Σ ∂E/∂Iₖ ∇²Iₖ`, each entry's
/// derivatives over its own four vertices (dual numbers over 12 coordinates). An entry of
/// an edge without a neighbour is 0 whatever the positions (`wₖ` lies in the face).
///
/// `gauss_newton`: keep only the first sum, positive-semidefinite as the energy is a convex
/// quadratic in the entries (the projected Hessian, as the hinges' Gauss–Newton part).
pub fn midedge_energy_derivatives(
    rest: &MidedgeRest,
    c: &PlateConstants,
    q: &[Vec3; 3],
    o: &[Option<Vec3>; 3],
    gauss_newton: bool,
) -> (f64, Vec18, Mat18) {
    let mut entry = [0.0; 3];
    let mut d_entry: [Option<(Vec12, Mat12)>; 3] = [None, None, None];
    for k in 0..3 {
        if let Some(ok) = o[k] {
            let (v, g, h) = entry_derivatives(q, ok, k);
            let s = if rest.held[k] { 2.0 } else { 1.0 };
            entry[k] = s * v;
            d_entry[k] = Some((s * g, s * h));
        }
    }
    // D = II − ĪI, M = ā⁻¹ D, and the derivatives of E in the entries.
    let a = rest.abar_inv;
    let d = Matrix2::new(entry[0] + entry[1], entry[0], entry[0], entry[0] + entry[2]) - rest.b_bar;
    let m = a * d;
    let scale = c.thickness_cubed_12 * rest.area;
    let energy = scale * (0.5 * c.alpha * m.trace().powi(2) + c.beta * (m * m).trace());
    let basis = [
        Matrix2::new(1.0, 1.0, 1.0, 1.0),
        Matrix2::new(1.0, 0.0, 0.0, 0.0),
        Matrix2::new(0.0, 0.0, 0.0, 1.0),
    ];
    let ae = basis.map(|e| a * e);
    let f1: [f64; 3] = std::array::from_fn(|k| {
        scale * (c.alpha * m.trace() * ae[k].trace() + 2.0 * c.beta * (m * ae[k]).trace())
    });
    let f2 = |k: usize, l: usize| {
        scale * (c.alpha * ae[k].trace() * ae[l].trace() + 2.0 * c.beta * (ae[k] * ae[l]).trace())
    };
    // Entry k's four vertices in the element's 6 slots.
    let slots = |k: usize| [k, (k + 1) % 3, (k + 2) % 3, 3 + k];
    let mut grad = Vec18::zeros();
    let mut hess = Mat18::zeros();
    for k in 0..3 {
        let Some((gk, hk)) = &d_entry[k] else {
            continue;
        };
        let sk = slots(k);
        for (lv, &gv) in sk.iter().enumerate() {
            for r in 0..3 {
                grad[3 * gv + r] += f1[k] * gk[3 * lv + r];
            }
            if gauss_newton {
                continue;
            }
            for (lw, &gw) in sk.iter().enumerate() {
                let mut block = hess.fixed_view_mut::<3, 3>(3 * gv, 3 * gw);
                block += f1[k] * hk.fixed_view::<3, 3>(3 * lv, 3 * lw);
            }
        }
        for (l, dl) in d_entry.iter().enumerate() {
            let Some((gl, _)) = dl else { continue };
            let sl = slots(l);
            let fkl = f2(k, l);
            for (lv, &gv) in sk.iter().enumerate() {
                for (lw, &gw) in sl.iter().enumerate() {
                    let outer = gk.fixed_rows::<3>(3 * lv) * gl.fixed_rows::<3>(3 * lw).transpose();
                    let mut block = hess.fixed_view_mut::<3, 3>(3 * gv, 3 * gw);
                    block += fkl * outer;
                }
            }
        }
    }
    (energy, grad, hess)
}

/// Entry `Iₖ` of the edge opposite `qₖ` with neighbour vertex `o`, with its gradient and
/// Hessian over `(qₖ, q_{k+1}, q_{k+2}, o)` =: `(p, a, b, o)`, in closed form.
///
/// `I = w·m̂`, `w = a + b − 2p`, `m = n̂₁ + n̂₂` the sum of the unit normals of the two cross
/// products `N₁ = (a − p) × (b − p)` (the face) and `N₂ = (a − b) × (o − b)` (the
/// neighbour), `m̂ = m/ℓ`, `ℓ = |m|`. With `P(x) = (1 − x̂x̂ᵀ)/|x|` (so `dx̂ = P(x) dx`),
/// `P = P(m)`, `Rᵢ = P(Nᵢ)`, the Jacobians `J_w`, `J_Nᵢ` and `J_m = Σ Rᵢ J_Nᵢ`:
/// `∇I = J_wᵀ m̂ + J_mᵀ λ`, `λ = P w`, and
/// `∇²I = J_wᵀ P J_m + J_mᵀ P J_w + J_mᵀ Q(m, w) J_m
///        + Σᵢ [J_Nᵢᵀ Q(Nᵢ, λ) J_Nᵢ + Σ_c (Rᵢλ)_c ∇²Nᵢ,c]`,
/// `Q(x, y) = −[(P(x)y) x̂ᵀ + x̂ (P(x)y)ᵀ + (x̂·y) P(x)]/|x|` the derivative of `P(x) y` in
/// `x`; each cross product `u × v` contributes `∂(u × v)/∂u = −[v]×`, `∂/∂v = [u]×`, and to
/// `μ·∇²(u × v)` the blocks `−[μ]×` (u, v) and `[μ]×` (v, u).
fn entry_derivatives(q: &[Vec3; 3], o: Vec3, k: usize) -> (f64, Vec12, Mat12) {
    use nalgebra::Matrix3;
    let (p, a, b) = (q[k], q[(k + 1) % 3], q[(k + 2) % 3]);
    // The two cross products: (u, v) and the vertices (index, sign) each is made of.
    type Terms = [(usize, f64); 2];
    let crosses: [(Vec3, Terms, Vec3, Terms); 2] = [
        (a - p, [(1, 1.0), (0, -1.0)], b - p, [(2, 1.0), (0, -1.0)]),
        (a - b, [(1, 1.0), (2, -1.0)], o - b, [(3, 1.0), (2, -1.0)]),
    ];
    let unit_proj = |x: &Vec3| -> (Vec3, Matrix3<f64>, f64) {
        let l = x.norm();
        let xh = x / l;
        (xh, (Matrix3::identity() - xh * xh.transpose()) / l, l)
    };
    // Q(x, y), given `py = P(x) y` (which the callers need as well).
    let q_of = |xh: &Vec3, proj: &Matrix3<f64>, l: f64, y: &Vec3, py: &Vec3| -> Matrix3<f64> {
        -(py * xh.transpose() + xh * py.transpose() + xh.dot(y) * proj) / l
    };
    let jns = crosses.map(|(u, tu, v, tv)| {
        let mut jn = SMatrix::<f64, 3, 12>::zeros();
        for (vert, s) in tu {
            let mut blk = jn.fixed_view_mut::<3, 3>(0, 3 * vert);
            blk -= s * v.cross_matrix();
        }
        for (vert, s) in tv {
            let mut blk = jn.fixed_view_mut::<3, 3>(0, 3 * vert);
            blk += s * u.cross_matrix();
        }
        jn
    });
    let units = crosses.map(|(u, _, v, _)| unit_proj(&u.cross(&v)));
    let m: Vec3 = units.iter().map(|(nh, _, _)| nh).sum();
    let jm: SMatrix<f64, 3, 12> = units.iter().zip(&jns).map(|((_, r, _), jn)| r * jn).sum();
    let w = a + b - 2.0 * p;
    let (mh, proj, l) = unit_proj(&m);
    let value = w.dot(&mh);
    let mut jw = SMatrix::<f64, 3, 12>::zeros();
    for (vert, s) in [(0, -2.0), (1, 1.0), (2, 1.0)] {
        jw.fixed_view_mut::<3, 3>(0, 3 * vert)
            .copy_from(&(s * Matrix3::identity()));
    }
    let lam = proj * w;
    let grad = jw.transpose() * mh + jm.transpose() * lam;
    let cross_w = jw.transpose() * proj * jm;
    let mut hess =
        cross_w + cross_w.transpose() + jm.transpose() * q_of(&mh, &proj, l, &w, &lam) * jm;
    for (((_, tu, _, tv), (nh, r, ln)), jn) in crosses.iter().zip(&units).zip(&jns) {
        let r_lam = r * lam;
        hess += jn.transpose() * q_of(nh, r, *ln, &lam, &r_lam) * jn;
        let mu = r_lam.cross_matrix();
        for &(i, si) in tu {
            for &(j, tj) in tv {
                let mut uv = hess.fixed_view_mut::<3, 3>(3 * i, 3 * j);
                uv -= (si * tj) * mu;
                let mut vu = hess.fixed_view_mut::<3, 3>(3 * j, 3 * i);
                vu += (si * tj) * mu;
            }
        }
    }
    (value, grad, hess)
}

/// [`midedge_energy_derivatives`] by dual numbers over all 18 coordinates at once: the
/// reference the chain rule is tested against.
pub fn midedge_energy_derivatives_dual(
    rest: &MidedgeRest,
    c: &PlateConstants,
    q: &[Vec3; 3],
    o: &[Option<Vec3>; 3],
) -> (f64, Vec18, Mat18) {
    let flat = Vec18::from_fn(|i, _| {
        let v = if i < 9 {
            q[i / 3]
        } else {
            o[i / 3 - 3].unwrap_or_else(Vec3::zeros)
        };
        v[i % 3]
    });
    let present = o.map(|v| v.is_some());
    hessian(
        |v: SVector<Dual2SVec64<18>, 18>| {
            let p = |k: usize| V3 {
                x: v[3 * k],
                y: v[3 * k + 1],
                z: v[3 * k + 2],
            };
            let qs = [p(0), p(1), p(2)];
            let os = std::array::from_fn(|i| present[i].then(|| p(3 + i)));
            energy_of(rest, c, qs, os)
        },
        &flat,
    )
}
