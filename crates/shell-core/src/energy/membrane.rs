//! Membrane (stretching) energy: constant-strain triangles on the flat rest shape.
//!
//! A face with material (rest) coordinates `u0, u1, u2` and world positions `x0, x1, x2` has
//! the constant deformation gradient `F = Σ_a x_a b_aᵀ` (3×2), where `b_a` is the gradient of
//! the barycentric coordinate of vertex `a` in material space. With the right Cauchy–Green
//! tensor `C = FᵀF` and the Green strain `E = (C − I)/2`:
//!
//! - St. Venant–Kirchhoff: `W = t Ā [α/2 tr(E)² + β tr(E²)]` with the plane-stress Lamé
//!   parameters `α = Eν/(1−ν²)`, `β = E/(2(1+ν))` ([`crate::Material::lame_alpha`],
//!   [`crate::Material::lame_beta`]). A polynomial in the positions: finite for every
//!   configuration, degenerate and inverted ones included.
//! - Neo-Hookean (compressible, 2D): `W = t Ā [β/2 (tr C − 2) − β ln J + α/2 (ln J)²]` with
//!   `J = √det C` (the area ratio). Same small-strain limit as St. Venant–Kirchhoff, but it
//!   resists compression to zero area: the energy is `+∞` when a triangle collapses
//!   (`det C ≤ 0`, i.e. zero deformed area), a barrier a line search must respect.
//!
//! Both are written as a function of the three independent entries `c = (C₀₀, C₁₁, C₀₁)`;
//! the chain rule through `C₀₀ = f₀·f₀`, `C₁₁ = f₁·f₁`, `C₀₁ = f₀·f₁` (the columns `f_i` of
//! `F`) gives closed-form gradients and Hessians. Energies are in joules.

use nalgebra::{SMatrix, SVector, Vector3};

use crate::{Hessian, Material, Vec3};

/// Gradient of one face's energy: `[∂x0, ∂x1, ∂x2]`, 3 entries per vertex.
pub type Vec9 = SVector<f64, 9>;
/// Hessian of one face's energy (9×9, symmetric).
pub type Mat9 = SMatrix<f64, 9, 9>;

/// Which membrane energy density the model uses.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum MembraneModel {
    /// St. Venant–Kirchhoff (the default): quadratic in the Green strain.
    #[default]
    StVenantKirchhoff,
    /// Compressible neo-Hookean: `+∞` at zero deformed area (see the module docs).
    NeoHookean,
}

/// Rest data of one membrane triangle.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct FaceRest {
    /// Rows of `D_m⁻¹` per vertex: `F = Σ_a x_a b[a]ᵀ`; `b[0] = −b[1] − b[2]`.
    pub b: [[f64; 2]; 3],
    /// Rest (material) area Ā, in m².
    pub area: f64,
}

impl FaceRest {
    /// Rest data from the material coordinates of a counter-clockwise triangle; `None` when
    /// its area is not positive.
    pub fn new(uv: [[f64; 2]; 3]) -> Option<FaceRest> {
        let d1 = [uv[1][0] - uv[0][0], uv[1][1] - uv[0][1]];
        let d2 = [uv[2][0] - uv[0][0], uv[2][1] - uv[0][1]];
        let det = d1[0] * d2[1] - d1[1] * d2[0];
        if !(det > 0.0 && det.is_finite()) {
            return None;
        }
        // Dm = [d1 d2]; Dm⁻¹ = [[d2y, -d2x], [-d1y, d1x]] / det. Row r of Dm⁻¹ belongs to vertex r+1.
        let b1 = [d2[1] / det, -d2[0] / det];
        let b2 = [-d1[1] / det, d1[0] / det];
        let b0 = [-b1[0] - b2[0], -b1[1] - b2[1]];
        Some(FaceRest {
            b: [b0, b1, b2],
            area: 0.5 * det,
        })
    }
}

/// The material constants a membrane kernel needs: `t α` and `t β` (N/m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct MembraneParams {
    /// Thickness times the plane-stress first Lamé parameter.
    pub t_alpha: f64,
    /// Thickness times the shear modulus.
    pub t_beta: f64,
}

impl MembraneParams {
    /// From a material.
    pub fn from_material(m: &Material) -> MembraneParams {
        MembraneParams {
            t_alpha: m.thickness() * m.lame_alpha(),
            t_beta: m.thickness() * m.lame_beta(),
        }
    }
}

/// The columns of `F` for a face.
#[inline(always)]
fn deformation_columns(rest: &FaceRest, x: &[Vec3; 3]) -> [Vector3<f64>; 2] {
    let b = &rest.b;
    [
        x[0] * b[0][0] + x[1] * b[1][0] + x[2] * b[2][0],
        x[0] * b[0][1] + x[1] * b[1][1] + x[2] * b[2][1],
    ]
}

/// Energy density as a function of c = (C00, C11, C01): value, gradient and Hessian in c
/// (already multiplied by the rest area).
struct Density {
    w: f64,
    dw: [f64; 3],
    d2w: [[f64; 3]; 3],
}

#[inline(always)]
fn stvk_density(c: [f64; 3], p: &MembraneParams, area: f64) -> Density {
    let (ta, tb) = (p.t_alpha * area, p.t_beta * area);
    let e00 = 0.5 * (c[0] - 1.0);
    let e11 = 0.5 * (c[1] - 1.0);
    let e01 = 0.5 * c[2];
    let tr = e00 + e11;
    let w = 0.5 * ta * tr * tr + tb * (e00 * e00 + e11 * e11 + 2.0 * e01 * e01);
    let dw = [
        0.5 * ta * tr + tb * e00,
        0.5 * ta * tr + tb * e11,
        tb * c[2],
    ];
    let a = 0.25 * ta + 0.5 * tb;
    let d2w = [[a, 0.25 * ta, 0.0], [0.25 * ta, a, 0.0], [0.0, 0.0, tb]];
    Density { w, dw, d2w }
}

#[inline(always)]
fn neo_hookean_density(c: [f64; 3], p: &MembraneParams, area: f64) -> Option<Density> {
    let (ta, tb) = (p.t_alpha * area, p.t_beta * area);
    let d = c[0] * c[1] - c[2] * c[2];
    // Also rejects NaN.
    if d.is_nan() || d <= 0.0 {
        return None;
    }
    let l = d.ln();
    let gd = [c[1], c[0], -2.0 * c[2]];
    let gl = [gd[0] / d, gd[1] / d, gd[2] / d];
    // Hessian of d: [[0,1,0],[1,0,0],[0,0,-2]].
    let hd = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -2.0]];
    let phi = -0.5 * tb * l + 0.125 * ta * l * l;
    let dphi = -0.5 * tb + 0.25 * ta * l;
    let d2phi = 0.25 * ta;
    let w = 0.5 * tb * (c[0] + c[1] - 2.0) + phi;
    let dw = [
        0.5 * tb + dphi * gl[0],
        0.5 * tb + dphi * gl[1],
        dphi * gl[2],
    ];
    let mut d2w = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let hl = hd[i][j] / d - gl[i] * gl[j];
            d2w[i][j] = d2phi * gl[i] * gl[j] + dphi * hl;
        }
    }
    Some(Density { w, dw, d2w })
}

/// Chain rule from the density in c to the positions.
#[inline(always)]
fn assemble(
    rest: &FaceRest,
    f: &[Vector3<f64>; 2],
    d: &Density,
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
    kind: Hessian,
) {
    // ∂W/∂f0 = 2 W0 f0 + W2 f1, ∂W/∂f1 = 2 W1 f1 + W2 f0.
    let gf = [
        f[0] * (2.0 * d.dw[0]) + f[1] * d.dw[2],
        f[1] * (2.0 * d.dw[1]) + f[0] * d.dw[2],
    ];
    let b = &rest.b;
    for (a, ba) in b.iter().enumerate() {
        let g = gf[0] * ba[0] + gf[1] * ba[1];
        grad.fixed_rows_mut::<3>(3 * a).copy_from(&g);
    }
    let Some(h) = hess else { return };
    // In f: with u = ∂c/∂f (c0 = f0·f0, c1 = f1·f1, c2 = f0·f1),
    //   H00 = 4W00 f0f0ᵀ + 2W02 (f0f1ᵀ + f1f0ᵀ) + W22 f1f1ᵀ + 2W0 I,
    //   H11 = 4W11 f1f1ᵀ + 2W12 (f0f1ᵀ + f1f0ᵀ) + W22 f0f0ᵀ + 2W1 I,
    //   H01 = 4W01 f0f1ᵀ + 2W02 f0f0ᵀ + 2W12 f1f1ᵀ + W22 f1f0ᵀ + W2 I = H10ᵀ,
    // and block (a, c) of the 9×9 is Σ_ik b_a[i] b_c[k] H_ik = P f0f0ᵀ + Q f1f1ᵀ + R f0f1ᵀ
    // + S f1f0ᵀ + T I with the scalars below.
    // The stress (geometric) term s ⊗ I with s = 2 ∂W/∂C, and the material term through the
    // density's Hessian in c. Projected: both replaced by their positive-semidefinite parts
    // (compressive stress clamped to zero, the tension-field Hessian), which makes the
    // element Hessian PSD for projected Newton; without stress: the stress term dropped.
    // Energy and gradient stay exact.
    let mut st = [[2.0 * d.dw[0], d.dw[2]], [d.dw[2], 2.0 * d.dw[1]]];
    let mut w = d.d2w;
    match kind {
        Hessian::Exact => {}
        Hessian::Projected => {
            st = clamp_sym2(st);
            w = clamp_sym3(w);
        }
        Hessian::NoMembraneStress => st = [[0.0; 2]; 2],
    }
    let (w00, w11, w22, w01, w02, w12) = (w[0][0], w[1][1], w[2][2], w[0][1], w[0][2], w[1][2]);
    let (f0, f1) = (&f[0], &f[1]);
    let h: &mut [f64; 81] = h.as_mut_slice().try_into().expect("9×9");
    for a in 0..3 {
        for c in 0..=a {
            let (x0, x1, y0, y1) = (b[a][0], b[a][1], b[c][0], b[c][1]);
            let (xy00, xy11, xy01, xy10) = (x0 * y0, x1 * y1, x0 * y1, x1 * y0);
            let p = 4.0 * w00 * xy00 + w22 * xy11 + 2.0 * w02 * (xy01 + xy10);
            let q = w22 * xy00 + 4.0 * w11 * xy11 + 2.0 * w12 * (xy01 + xy10);
            let r = 2.0 * w02 * xy00 + 2.0 * w12 * xy11 + 4.0 * w01 * xy01 + w22 * xy10;
            let s = 2.0 * w02 * xy00 + 2.0 * w12 * xy11 + w22 * xy01 + 4.0 * w01 * xy10;
            let t = st[0][0] * xy00 + st[1][1] * xy11 + st[0][1] * (xy01 + xy10);
            // v_ij = f0_j (p f0_i + s f1_i) + f1_j (r f0_i + q f1_i) + t δ_ij
            let u = f0 * p + f1 * s;
            let w = f0 * r + f1 * q;
            for i in 0..3 {
                for j in 0..3 {
                    let mut v = u[i] * f0[j] + w[i] * f1[j];
                    if i == j {
                        v += t;
                    }
                    // Both triangles: the last write of each mirrored pair wins, so the
                    // result is exactly symmetric.
                    h[(3 * c + j) * 9 + 3 * a + i] = v;
                    h[(3 * a + i) * 9 + 3 * c + j] = v;
                }
            }
        }
    }
}

/// The positive-semidefinite part of a symmetric 2×2 matrix.
fn clamp_sym2(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let (a, b, c) = (m[0][0], m[0][1], m[1][1]);
    let mean = 0.5 * (a + c);
    let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let (l1, l2) = (mean + r, mean - r);
    if l2 >= 0.0 {
        return m;
    }
    if l1 <= 0.0 {
        return [[0.0; 2]; 2];
    }
    // Keep the positive eigenpair l1 v vᵀ.
    let v = if b != 0.0 {
        let v = [l1 - c, b];
        let n = (v[0] * v[0] + v[1] * v[1]).sqrt();
        [v[0] / n, v[1] / n]
    } else if a >= c {
        [1.0, 0.0]
    } else {
        [0.0, 1.0]
    };
    [
        [l1 * v[0] * v[0], l1 * v[0] * v[1]],
        [l1 * v[0] * v[1], l1 * v[1] * v[1]],
    ]
}

/// The positive-semidefinite part of a symmetric 3×3 matrix (unchanged when already PSD).
fn clamp_sym3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mm = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    // Cheap exit for the common case (StVK's constant, positive definite density Hessian).
    if mm.cholesky().is_some() {
        return m;
    }
    let eig = mm.symmetric_eigen();
    let mut out = nalgebra::Matrix3::zeros();
    for k in 0..3 {
        let l = eig.eigenvalues[k];
        if l > 0.0 {
            let v = eig.eigenvectors.column(k);
            out += v * v.transpose() * l;
        }
    }
    std::array::from_fn(|i| std::array::from_fn(|j| out[(i, j)]))
}

#[inline(always)]
fn cauchy_green(f: &[Vector3<f64>; 2]) -> [f64; 3] {
    [f[0].dot(&f[0]), f[1].dot(&f[1]), f[0].dot(&f[1])]
}

/// St. Venant–Kirchhoff energy of one face at positions `x`; writes the gradient into `grad`
/// and, when given, the Hessian into `hess`. Always finite for finite input.
#[inline]
pub fn stvk(
    rest: &FaceRest,
    p: &MembraneParams,
    x: &[Vec3; 3],
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
) -> f64 {
    stvk_mode(rest, p, x, grad, hess, Hessian::Exact)
}

#[inline(always)]
fn stvk_mode(
    rest: &FaceRest,
    p: &MembraneParams,
    x: &[Vec3; 3],
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
    kind: Hessian,
) -> f64 {
    let f = deformation_columns(rest, x);
    let d = stvk_density(cauchy_green(&f), p, rest.area);
    assemble(rest, &f, &d, grad, hess, kind);
    d.w
}

/// St. Venant–Kirchhoff energy only.
#[inline]
pub fn stvk_energy(rest: &FaceRest, p: &MembraneParams, x: &[Vec3; 3]) -> f64 {
    let f = deformation_columns(rest, x);
    stvk_density(cauchy_green(&f), p, rest.area).w
}

/// Neo-Hookean energy of one face (see the module docs); `+∞` with a zero gradient and
/// Hessian when the deformed triangle has zero area (`det C ≤ 0`).
#[inline]
pub fn neo_hookean(
    rest: &FaceRest,
    p: &MembraneParams,
    x: &[Vec3; 3],
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
) -> f64 {
    neo_hookean_mode(rest, p, x, grad, hess, Hessian::Exact)
}

#[inline(always)]
fn neo_hookean_mode(
    rest: &FaceRest,
    p: &MembraneParams,
    x: &[Vec3; 3],
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
    kind: Hessian,
) -> f64 {
    let f = deformation_columns(rest, x);
    match neo_hookean_density(cauchy_green(&f), p, rest.area) {
        Some(d) => {
            assemble(rest, &f, &d, grad, hess, kind);
            d.w
        }
        None => {
            grad.fill(0.0);
            if let Some(h) = hess {
                h.fill(0.0);
            }
            f64::INFINITY
        }
    }
}

/// The Green strain `E = (FᵀF − I)/2` of a face as `[E00, E11, E01]` (for tests and output).
pub fn green_strain(rest: &FaceRest, x: &[Vec3; 3]) -> [f64; 3] {
    let c = cauchy_green(&deformation_columns(rest, x));
    [0.5 * (c[0] - 1.0), 0.5 * (c[1] - 1.0), 0.5 * c[2]]
}

/// Dispatches on the membrane model. The Hessian is of kind `kind`: exact, its
/// positive-semidefinite part in stress and density for projected Newton, or without the
/// stress term (see `assemble`); energy and gradient are exact either way.
#[inline]
pub fn membrane_kernel(
    model: MembraneModel,
    rest: &FaceRest,
    p: &MembraneParams,
    x: &[Vec3; 3],
    grad: &mut Vec9,
    hess: Option<&mut Mat9>,
    kind: Hessian,
) -> f64 {
    match model {
        MembraneModel::StVenantKirchhoff => stvk_mode(rest, p, x, grad, hess, kind),
        MembraneModel::NeoHookean => neo_hookean_mode(rest, p, x, grad, hess, kind),
    }
}
