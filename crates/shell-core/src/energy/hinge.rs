//! The discrete hinge: signed dihedral angle with closed-form derivatives, and the bending
//! energy of Discrete Shells in the θ and tan parametrisations.
//!
//! # Conventions
//! A hinge is fold_mesh's [`fold_mesh::Hinge`]: `x = [x0, x1, x2, x3]`, the edge runs x0 → x1
//! in face A = (x0, x1, x2) and x1 → x0 in face B = (x1, x0, x3); both faces are
//! counter-clockwise in material space, so on the flat sheet their normals
//! `n_A = (x1−x0)×(x2−x0)` and `n_B = (x0−x1)×(x3−x1)` point to +z, the *front*.
//!
//! The signed dihedral (turning) angle is
//! `θ = atan2((n_B × n_A)·ê, n_A·n_B)`, `ê = (x1−x0)/|x1−x0|`,
//! the angle the normals turn through: 0 when flat, in (−π, π], smooth through 0 and up to ±π.
//! It is **valley positive**: θ > 0 when the two flaps rise towards each other on the front
//! (+z) side, e.g. x3 rotating about the edge to +z while x2 stays put or also rises; the
//! value does not depend on which end of the edge fold_mesh calls x0.
//!
//! # Derivatives
//! With `e = x1 − x0`, `L = |e|` and, per wing `(r, n) = (x2, n_A)` or `(x3, ñ_B = e × (x3 − x0)
//! = −n_B)`, `g = L n/|n|²` and `s = (r − x0)·e/L²` (where the foot of `r` lies on the edge):
//! `∂θ/∂x2 = g_A`, `∂θ/∂x3 = −g_B̃`, `∂θ/∂x0 = −(1−s_A) g_A + (1−s_B) g_B̃`,
//! `∂θ/∂x1 = −s_A g_A + s_B g_B̃` (Bridson, Marino, Fedkiw 2003; Tamstorf & Grinspun,
//! "Discrete bending forces and their Jacobians", GMOD 2013). Each wing's terms depend on its
//! own three vertices only, so the Hessian of θ is the sum of two 9×9 Jacobians, differentiated
//! in closed form here (`∂g = n eᵀ/(L|n|²) ∂e + (L/|n|²)(I − 2 n̂n̂ᵀ) ∂n`, `∂n = −[a]×∂e + [e]×∂a`):
//! every 3×3 block is `n wᵀ + [y]×` for vectors `w`, `y` per block, and the x2–x3 block is zero.
//! The energy Hessian `W'∇²θ + W''∇θ∇θᵀ` is written block by block, the lower blocks mirrored,
//! so it is exactly symmetric. Fixed-size nalgebra types and arrays; nothing allocates.
//!
//! # Energy
//! `W = c_e (φ(θ) − φ(θ̄))²` with the per-hinge coefficient `c_e` (see
//! [`bending_coefficient`] and [`crate::energy::crease`]) and the parametrisation φ
//! ([`AngleParam`]): φ(θ) = θ, or the reparametrisation of the Discrete Shells origami paper,
//! φ(θ) = 2 tan(θ/2) = θ + θ³/12 + …, which stiffens a fold as it nears ±180° (the paper uses
//! it to make up for the lack of collision handling: flaps resist folding flat onto each other).
//!
//! ## The tan form near ±180°
//! - Rest angles must satisfy |θ̄| < π ([`HingeParams::new`] rejects |θ̄| ≥ π with an error).
//!   At θ̄ = 179° the local stiffness `d²W/dθ² = 2c_e φ'(θ̄)²` with `φ' = 1/cos²(θ/2)` is about
//!   1.7·10⁸ times the flat value; at 179.9° about 1.7·10¹²: legal but very stiff.
//! - The current angle is a barrier: the energy grows like `tan²(θ/2)` as |θ| → π and is
//!   `+∞` once `π − |θ| ≤` [`TAN_BARRIER_GAP`] (10⁻¹² rad: f64's `tan(π/2)` is finite, ≈1.6·10¹⁶,
//!   so without the cut-off the exact fold-flat state would get a huge but finite, sign-ambiguous
//!   value). At the barrier the gradient and Hessian are returned as zeros, never NaN; a line
//!   search must reject steps whose energy is `+∞`.
//!
//! ## The θ form at ±180°
//! θ wraps from π to −π when the flaps pass through each other: the energy stays finite but
//! jumps there (the branch cut of atan2). Use the tan form where folds may reach 180°.

use nalgebra::{SMatrix, SVector, Vector3};

use crate::Vec3;

/// Gradient of one hinge's energy: `[∂x0, ∂x1, ∂x2, ∂x3]`, 3 entries per vertex.
pub type Vec12 = SVector<f64, 12>;
/// Hessian of one hinge's energy (12×12, symmetric).
pub type Mat12 = SMatrix<f64, 12, 12>;

/// The calibration `k = D · BENDING_CALIBRATION` of the plain-hinge energy
/// `W = k Σ_e (θ_e − θ̄_e)² · 3|ē|²/(Ā₁ + Ā₂)`.
///
/// Derivation (checked numerically by the crate's cylinder test): put a mesh of equilateral
/// triangles of side ℓ (height h = √3ℓ/2) on a cylinder of curvature κ, with every vertex on
/// the surface. For an edge whose in-plane normal m makes the angle ψ with the direction of
/// curvature, the two flat faces interpolate the height ½κ(c·x)², and the jump of their
/// slopes across the edge is `θ = [f(x2) + f(x3) − f(x0) − f(x1)]/h = κℓ/(2√3) (1 + 2 cos 2ψ)`
/// (the chord planes have the surface's slope at the mid-height of each face, not at the
/// centroid). Over the three edge directions ψ, ψ ± 60° the harmonics cancel:
/// `Σθ² = ¾κ²ℓ²`. Each triangle owns half an edge of each direction, each with the factor
/// `3ℓ²/(2Ā) = 2√3`, so the energy per triangle is `k · 2√3 · ½ · ¾κ²ℓ² = (3√3/4) k κ²ℓ²`.
/// Equating with `(D/2)κ²Ā = (√3/8) D κ²ℓ²` gives **k = D/6**. (Taking the face normals at
/// the centroids instead, `θ ≈ κ cosψ (h₁+h₂)/3`, gives k = D/4; the cylinder test measures
/// an energy 1.5 times too large with that constant.)
pub const BENDING_CALIBRATION: f64 = 1.0 / 6.0;

/// The tan-form barrier: the energy is `+∞` once `π − |θ|` is at most this (radians).
pub const TAN_BARRIER_GAP: f64 = 1e-12;

/// The coefficient `c_e = (D/6) · 3|ē|²/(Ā₁ + Ā₂)` of a plain hinge of rest length
/// `edge_length` between rest faces of areas `area1`, `area2`, for bending stiffness `d`.
pub fn bending_coefficient(d: f64, edge_length: f64, area1: f64, area2: f64) -> f64 {
    BENDING_CALIBRATION * d * 3.0 * edge_length * edge_length / (area1 + area2)
}

/// How a hinge measures its angle in the energy.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum AngleParam {
    /// φ(θ) = θ (the default).
    #[default]
    Theta,
    /// φ(θ) = 2 tan(θ/2): a barrier at ±π (see the module docs).
    Tan,
}

impl AngleParam {
    /// φ(θ); `+∞`/`−∞` for the tan form at or beyond its barrier.
    pub fn phi(self, theta: f64) -> f64 {
        match self {
            AngleParam::Theta => theta,
            AngleParam::Tan => {
                if std::f64::consts::PI - theta.abs() <= TAN_BARRIER_GAP {
                    f64::INFINITY.copysign(theta)
                } else {
                    2.0 * (0.5 * theta).tan()
                }
            }
        }
    }

    /// Checks a rest angle: finite and |θ̄| ≤ π for the θ form, |θ̄| < π for the tan form.
    ///
    /// # Errors
    /// Why the angle is rejected.
    pub fn check_rest_angle(self, rest: f64) -> Result<(), String> {
        use std::f64::consts::PI;
        if !rest.is_finite() {
            return Err("not finite".into());
        }
        match self {
            AngleParam::Theta if rest.abs() > PI => {
                Err("|rest angle| exceeds 180° (θ lies in (−180°, 180°])".into())
            }
            AngleParam::Tan if PI - rest.abs() <= TAN_BARRIER_GAP => Err(
                "the tan parametrisation 2 tan(θ/2) is infinite at |θ| = 180°: rest angles must be below 180° in magnitude"
                    .into(),
            ),
            _ => Ok(()),
        }
    }
}

/// Why a hinge's angle has no derivative in the current configuration.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum HingeDegeneracy {
    /// The hinge edge has zero length (coincident end vertices).
    ZeroLengthEdge,
    /// One of the two faces has zero area, so its normal (and θ) is undefined.
    ZeroAreaFace,
}

impl HingeDegeneracy {
    /// A short description.
    pub fn as_str(self) -> &'static str {
        match self {
            HingeDegeneracy::ZeroLengthEdge => "the hinge edge has zero length",
            HingeDegeneracy::ZeroAreaFace => "a hinge face has zero area (normal undefined)",
        }
    }
}

/// The per-hinge parameters of the energy `W = stiffness · (φ(θ) − φ(θ̄))²`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct HingeParams {
    stiffness: f64,
    rest_angle: f64,
    param: AngleParam,
    phi_rest: f64,
    /// The θ-form angle is taken on the branch nearest this (see [`unwrap_angle`]).
    branch: f64,
}

impl HingeParams {
    /// Parameters with coefficient `stiffness` (J, ≥ 0), rest angle `rest_angle` (radians,
    /// valley positive) and parametrisation `param`.
    ///
    /// # Errors
    /// Why, when the stiffness is negative or not finite, or the rest angle fails
    /// [`AngleParam::check_rest_angle`] (for the tan form: |θ̄| ≥ 180°).
    pub fn new(stiffness: f64, rest_angle: f64, param: AngleParam) -> Result<HingeParams, String> {
        if !(stiffness.is_finite() && stiffness >= 0.0) {
            return Err(format!("stiffness {stiffness} must be finite and ≥ 0"));
        }
        param.check_rest_angle(rest_angle)?;
        Ok(HingeParams {
            stiffness,
            rest_angle,
            param,
            phi_rest: param.phi(rest_angle),
            branch: 0.0,
        })
    }
    /// Sets the energy coefficient (J, ≥ 0); a simulation carries it across surgery.
    ///
    /// # Errors
    /// Why, when it is negative or not finite.
    pub fn set_stiffness(&mut self, stiffness: f64) -> Result<(), String> {
        if !(stiffness.is_finite() && stiffness >= 0.0) {
            return Err(format!("stiffness {stiffness} must be finite and ≥ 0"));
        }
        self.stiffness = stiffness;
        Ok(())
    }
    /// The angle the θ form unwraps towards (radians, 0 by default).
    pub fn branch(&self) -> f64 {
        self.branch
    }
    /// Sets the unwrapping reference: a solver sets it to the hinge's angle at the last
    /// accepted state, so the θ-form energy stays continuous as a fold passes ±180°.
    pub fn set_branch(&mut self, branch: f64) {
        if branch.is_finite() {
            self.branch = branch;
        }
    }
    /// The energy coefficient.
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// The rest angle θ̄ (radians).
    pub fn rest_angle(&self) -> f64 {
        self.rest_angle
    }
    /// The angle parametrisation.
    pub fn param(&self) -> AngleParam {
        self.param
    }
    /// Sets the rest angle, validated like [`HingeParams::new`].
    ///
    /// # Errors
    /// Why the angle is rejected; the parameters are unchanged then.
    pub fn set_rest_angle(&mut self, rest_angle: f64) -> Result<(), String> {
        self.param.check_rest_angle(rest_angle)?;
        self.rest_angle = rest_angle;
        self.phi_rest = self.param.phi(rest_angle);
        Ok(())
    }
    /// Sets the parametrisation; fails (and keeps the old one) when the rest angle does not
    /// fit the new one.
    ///
    /// # Errors
    /// Why the rest angle does not fit.
    pub fn set_param(&mut self, param: AngleParam) -> Result<(), String> {
        param.check_rest_angle(self.rest_angle)?;
        self.param = param;
        self.phi_rest = param.phi(self.rest_angle);
        Ok(())
    }
}

/// The signed dihedral angle θ ∈ (−π, π] of a hinge (valley positive; see the module docs).
/// Returns 0 when a face is degenerate (its normal is zero).
#[inline]
pub fn dihedral_angle(x: &[Vec3; 4]) -> f64 {
    let e = x[1] - x[0];
    let na = e.cross(&(x[2] - x[0]));
    let nbt = e.cross(&(x[3] - x[0])); // = −n_B
    let l = e.norm();
    if l == 0.0 {
        return 0.0;
    }
    let sin_part = na.cross(&nbt).dot(&e) / l;
    let cos_part = -na.dot(&nbt);
    sin_part.atan2(cos_part)
}

/// The hinge's geometry, shared by the angle, its derivatives and the energy.
struct Geometry {
    e: Vector3<f64>,
    l: f64,
    inv_l2: f64,
    /// `x2 − x0`, `x3 − x0`.
    a: [Vector3<f64>; 2],
    /// `n_A = e × (x2 − x0)`, `ñ_B = e × (x3 − x0) = −n_B`.
    n: [Vector3<f64>; 2],
    /// `1/|n|²` per wing.
    inv_n2: [f64; 2],
    theta: f64,
}

#[inline(always)]
fn geometry(x: &[Vec3; 4]) -> Result<Geometry, HingeDegeneracy> {
    let e = x[1] - x[0];
    let a2 = x[2] - x[0];
    let a3 = x[3] - x[0];
    let na = e.cross(&a2);
    let nbt = e.cross(&a3);
    let l2 = e.norm_squared();
    let na2 = na.norm_squared();
    let nb2 = nbt.norm_squared();
    let inv_l2 = 1.0 / l2;
    let inv_na2 = 1.0 / na2;
    let inv_nb2 = 1.0 / nb2;
    if !(l2 > 0.0 && inv_l2.is_finite()) {
        return Err(HingeDegeneracy::ZeroLengthEdge);
    }
    if !(na2 > 0.0 && nb2 > 0.0 && inv_na2.is_finite() && inv_nb2.is_finite()) {
        return Err(HingeDegeneracy::ZeroAreaFace);
    }
    let l = l2.sqrt();
    let theta = (na.cross(&nbt).dot(&e) / l).atan2(-na.dot(&nbt));
    Ok(Geometry {
        e,
        l,
        inv_l2,
        a: [a2, a3],
        n: [na, nbt],
        inv_n2: [inv_na2, inv_nb2],
        theta,
    })
}

/// Per wing w (0: A with r = x2, 1: B with r = x3, entering with sign ∓):
/// `g = L n/|n|²`, `s = a·e/L²`, gradient terms `t = [(s−1) g, −s g, g]` at `(x0, x1, r)`.
#[inline(always)]
fn wing_gradient(geo: &Geometry, w: usize) -> (f64, [Vector3<f64>; 3]) {
    let g = geo.n[w] * (geo.l * geo.inv_n2[w]);
    let s = geo.a[w].dot(&geo.e) * geo.inv_l2;
    (s, [g * (s - 1.0), g * (-s), g])
}

/// The gradient of θ, vertex by vertex, and the wings' `s`.
#[inline(always)]
fn theta_gradient(geo: &Geometry) -> ([Vector3<f64>; 4], [f64; 2]) {
    let (sa, ta) = wing_gradient(geo, 0);
    let (sb, tb) = wing_gradient(geo, 1);
    ([ta[0] - tb[0], ta[1] - tb[1], ta[2], -tb[2]], [sa, sb])
}

/// One wing's Jacobian blocks `J[out][in]` of its gradient terms, for out ≥ in in
/// `(p, q, r) = (x0, x1, r)`, each written as `n wᵀ + [y]×` (scaled by `scale`):
/// returns `(w, y)` for `[pp, qp, qq, rp, rq, rr]`.
///
/// With `∂g = n eᵀ/(L N) ∂e + P ∂n`, `P = (L/N)(I − 2nnᵀ/N)`, `∂n = −[a]×∂e + [e]×∂a` and
/// `n̂ᵀ[v]× = (n̂ × v)ᵀ`: `∂g/∂e = n αₑᵀ + [βₑ]×` with `αₑ = e/(LN) + (2L/N²)(n × a)`,
/// `βₑ = −(L/N) a`; `∂g/∂a = n αₐᵀ + [βₐ]×` with `αₐ = −(2L/N²)(n × e)`, `βₐ = (L/N) e`;
/// `∂s/∂e = (a − 2se)/L²`, `∂s/∂a = e/L²`; `(p, q, r)` see `(−∂e − ∂a, ∂e, ∂a)`.
#[inline(always)]
fn wing_blocks(geo: &Geometry, w: usize, s: f64, scale: f64) -> [(Vector3<f64>, Vector3<f64>); 6] {
    let (e, a, n) = (&geo.e, &geo.a[w], &geo.n[w]);
    let l = geo.l;
    let inv_n = geo.inv_n2[w];
    let ln = l * inv_n;
    let two_ln2 = 2.0 * ln * inv_n;
    let alpha_q = e * (inv_n / l) + n.cross(a) * two_ln2;
    let beta_q = a * (-ln);
    let alpha_r = n.cross(e) * (-two_ln2);
    let beta_r = e * ln;
    let alpha_p = -(alpha_q + alpha_r);
    let beta_p = -(beta_q + beta_r);
    // γ = (L/N) ∂s.
    let gamma_q = (a - e * (2.0 * s)) * (geo.inv_l2 * ln);
    let gamma_r = e * (geo.inv_l2 * ln);
    let gamma_p = -(gamma_q + gamma_r);
    let (cq, cp) = (-s * scale, (s - 1.0) * scale);
    [
        // J[p][p] = n((s−1)α_p + γ_p)ᵀ + [(s−1)β_p]×
        ((alpha_p * cp) + gamma_p * scale, beta_p * cp),
        // J[q][p] = n(−sα_p − γ_p)ᵀ + [−sβ_p]×
        ((alpha_p * cq) - gamma_p * scale, beta_p * cq),
        // J[q][q]
        ((alpha_q * cq) - gamma_q * scale, beta_q * cq),
        // J[r][p], J[r][q], J[r][r] = n α_inᵀ + [β_in]×
        (alpha_p * scale, beta_p * scale),
        (alpha_q * scale, beta_q * scale),
        (alpha_r * scale, beta_r * scale),
    ]
}

/// Writes `na waᵀ + nb wbᵀ + [y]× + d2 gi gjᵀ` at block row `BI`, column `BJ` of the
/// column-major 12×12 `h`, and its transpose at (`BJ`, `BI`) (for a diagonal block the last
/// write of each mirrored pair wins, so the result is exactly symmetric). Compile-time block
/// indices keep the stores unrolled; zero terms are passed as zero vectors and folded away by
/// the `TERMS` constant (`0`: rank-one part only, `1`: `na` term, `2`: both).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn put_block<const BI: usize, const BJ: usize, const TERMS: usize>(
    h: &mut [f64; 144],
    na: Vector3<f64>,
    wa: Vector3<f64>,
    nb: Vector3<f64>,
    wb: Vector3<f64>,
    y: Vector3<f64>,
    d2: f64,
    gi: Vector3<f64>,
    gj: Vector3<f64>,
) {
    let gi = gi * d2;
    let cross = [[0.0, -y.z, y.y], [y.z, 0.0, -y.x], [-y.y, y.x, 0.0]];
    for r in 0..3 {
        for c in 0..3 {
            let mut v = gi[r] * gj[c];
            if TERMS >= 1 {
                v += na[r] * wa[c] + cross[r][c];
            }
            if TERMS >= 2 {
                v += nb[r] * wb[c];
            }
            h[(3 * BJ + c) * 12 + 3 * BI + r] = v;
            h[(3 * BI + r) * 12 + 3 * BJ + c] = v;
        }
    }
}

/// Writes `d1 ∇²θ + d2 ∇θ ∇θᵀ` (exactly symmetric) into `h`.
#[inline(always)]
fn write_hessian(
    geo: &Geometry,
    g: &[Vector3<f64>; 4],
    s: [f64; 2],
    d1: f64,
    d2: f64,
    h: &mut Mat12,
) {
    let ba = wing_blocks(geo, 0, s[0], d1);
    let bb = wing_blocks(geo, 1, s[1], -d1);
    let (na, nb) = (geo.n[0], geo.n[1]);
    let z = Vector3::zeros();
    let h: &mut [f64; 144] = h.as_mut_slice().try_into().expect("12×12");
    // Shared vertices x0, x1: both wings (the wings' cross parts add).
    put_block::<0, 0, 2>(
        h,
        na,
        ba[0].0,
        nb,
        bb[0].0,
        ba[0].1 + bb[0].1,
        d2,
        g[0],
        g[0],
    );
    put_block::<1, 0, 2>(
        h,
        na,
        ba[1].0,
        nb,
        bb[1].0,
        ba[1].1 + bb[1].1,
        d2,
        g[1],
        g[0],
    );
    put_block::<1, 1, 2>(
        h,
        na,
        ba[2].0,
        nb,
        bb[2].0,
        ba[2].1 + bb[2].1,
        d2,
        g[1],
        g[1],
    );
    // Wing vertices: one wing each.
    put_block::<2, 0, 1>(h, na, ba[3].0, z, z, ba[3].1, d2, g[2], g[0]);
    put_block::<2, 1, 1>(h, na, ba[4].0, z, z, ba[4].1, d2, g[2], g[1]);
    put_block::<2, 2, 1>(h, na, ba[5].0, z, z, ba[5].1, d2, g[2], g[2]);
    put_block::<3, 0, 1>(h, nb, bb[3].0, z, z, bb[3].1, d2, g[3], g[0]);
    put_block::<3, 1, 1>(h, nb, bb[4].0, z, z, bb[4].1, d2, g[3], g[1]);
    put_block::<3, 3, 1>(h, nb, bb[5].0, z, z, bb[5].1, d2, g[3], g[3]);
    // The x2–x3 block of ∇²θ is zero: only the rank-one term.
    put_block::<3, 2, 0>(h, z, z, z, z, z, d2, g[3], g[2]);
}

#[inline(always)]
fn write_gradient(grad: &mut Vec12, g: &[Vector3<f64>; 4], scale: f64) {
    for (v, gv) in g.iter().enumerate() {
        grad.fixed_rows_mut::<3>(3 * v).copy_from(&(gv * scale));
    }
}

#[inline(always)]
fn zero_outputs(grad: &mut Vec12, hess: Option<&mut Mat12>) {
    grad.fill(0.0);
    if let Some(h) = hess {
        h.fill(0.0);
    }
}

/// The dihedral angle with its gradient (into `grad`) and, when given, its Hessian (into
/// `hess`, exactly symmetric).
///
/// # Errors
/// [`HingeDegeneracy`] when the edge has zero length or a face has zero area (the outputs
/// are then zero).
#[inline]
pub fn dihedral_angle_derivatives(
    x: &[Vec3; 4],
    grad: &mut Vec12,
    hess: Option<&mut Mat12>,
) -> Result<f64, HingeDegeneracy> {
    let geo = match geometry(x) {
        Ok(g) => g,
        Err(d) => {
            zero_outputs(grad, hess);
            return Err(d);
        }
    };
    let (g, s) = theta_gradient(&geo);
    write_gradient(grad, &g, 1.0);
    if let Some(h) = hess {
        write_hessian(&geo, &g, s, 1.0, 0.0, h);
    }
    Ok(geo.theta)
}

/// The hinge energy `W = c (φ(θ) − φ(θ̄))²` with gradient (into `grad`) and optional Hessian
/// (into `hess`): `∇W = W'(θ)∇θ`, `∇²W = W'(θ)∇²θ + W''(θ)∇θ∇θᵀ`. Returns `+∞` (with zero
/// gradient and Hessian) at the tan-form barrier.
///
/// # Errors
/// [`HingeDegeneracy`] when θ is undefined (zero-length edge or zero-area face); the outputs
/// are then zero.
#[inline]
pub fn hinge_energy(
    p: &HingeParams,
    x: &[Vec3; 4],
    grad: &mut Vec12,
    hess: Option<&mut Mat12>,
) -> Result<f64, HingeDegeneracy> {
    hinge_energy_mode(p, x, grad, hess, false)
}

/// The signed angle `raw` ∈ (−π, π] moved by a multiple of 2π to the branch nearest
/// `branch`. Tracking the branch from step to step keeps the θ-form energy continuous when a
/// fold passes ±180° (there is no contact to stop it), instead of jumping from (π − θ̄)² to
/// (−π − θ̄)².
#[inline]
pub fn unwrap_angle(raw: f64, branch: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    raw + tau * ((branch - raw) / tau).round()
}

/// [`hinge_energy`] with an optional positive-semidefinite Hessian: with `project`, the
/// Hessian is the Gauss–Newton part `max(W'', 0) ∇θ ∇θᵀ` (the `W' ∇²θ` term, indefinite
/// whenever θ ≠ θ̄, is dropped), for projected Newton. Energy and gradient are exact.
///
/// # Errors
/// As [`hinge_energy`].
pub fn hinge_energy_mode(
    p: &HingeParams,
    x: &[Vec3; 4],
    grad: &mut Vec12,
    hess: Option<&mut Mat12>,
    project: bool,
) -> Result<f64, HingeDegeneracy> {
    let geo = match geometry(x) {
        Ok(g) => g,
        Err(d) => {
            zero_outputs(grad, hess);
            return Err(d);
        }
    };
    let theta = match p.param {
        AngleParam::Theta => unwrap_angle(geo.theta, p.branch),
        AngleParam::Tan => geo.theta,
    };
    let k = p.stiffness;
    // dW/dθ = 2k(φ − φ̄)φ', d²W/dθ² = 2k(φ'² + (φ − φ̄)φ'').
    let (w, d1, d2) = match p.param {
        AngleParam::Theta => {
            let dphi = theta - p.rest_angle;
            (k * dphi * dphi, 2.0 * k * dphi, 2.0 * k)
        }
        AngleParam::Tan => {
            if std::f64::consts::PI - theta.abs() <= TAN_BARRIER_GAP {
                zero_outputs(grad, hess);
                return Ok(f64::INFINITY);
            }
            let tau = (0.5 * theta).tan();
            let phi = 2.0 * tau;
            let dp = 1.0 + tau * tau;
            let ddp = tau * dp;
            let dphi = phi - p.phi_rest;
            (
                k * dphi * dphi,
                2.0 * k * dphi * dp,
                2.0 * k * (dp * dp + dphi * ddp),
            )
        }
    };
    let (g, s) = theta_gradient(&geo);
    write_gradient(grad, &g, d1);
    if let Some(h) = hess {
        if project {
            write_hessian(&geo, &g, s, 0.0, d2.max(0.0), h);
        } else {
            write_hessian(&geo, &g, s, d1, d2, h);
        }
    }
    Ok(w)
}

/// The energy only (no derivatives); `Err` when θ is undefined.
///
/// # Errors
/// [`HingeDegeneracy`] when the edge has zero length or a face has zero area.
pub fn hinge_energy_only(p: &HingeParams, x: &[Vec3; 4]) -> Result<f64, HingeDegeneracy> {
    // The same checks as the derivative path, so both agree on which states are errors.
    let raw = geometry(x)?.theta;
    let theta = match p.param {
        AngleParam::Theta => unwrap_angle(raw, p.branch),
        AngleParam::Tan => raw,
    };
    let d = p.param.phi(theta) - p.phi_rest;
    if d.is_infinite() {
        return Ok(f64::INFINITY);
    }
    Ok(p.stiffness * d * d)
}
