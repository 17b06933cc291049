//! The assembled model: rest data of every element of a sheet, and its evaluation.

use fold_mesh::{EdgeKind, Hinge, Mesh};

use crate::energy::{
    crease::CreaseModel,
    gravity::{gravity_energy, lumped_masses, point_force_energy},
    hinge::{
        bending_coefficient, dihedral_angle, hinge_energy_mode, hinge_energy_only, unwrap_angle,
        AngleParam, HingeParams, Mat12, Vec12,
    },
    membrane::{membrane_kernel, stvk_energy, FaceRest, Mat9, MembraneModel, MembraneParams, Vec9},
    midedge::{
        midedge_energy, midedge_energy_derivatives, second_fundamental_form, BendingModel,
        MidedgeRest, PlateConstants,
    },
};
use crate::sink::{ElementSink, GradientSink, NullSink};
use crate::{CoreError, Element, Material, Vec3};

/// Which element Hessian an evaluation computes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Hessian {
    /// The exact Hessian.
    #[default]
    Exact,
    /// A positive-semidefinite Hessian per element: compressive membrane stress clamped, and
    /// the Gauss–Newton part of each hinge. Energy and gradient stay exact; Newton with it is
    /// "projected Newton", robust far from equilibrium.
    Projected,
    /// The exact Hessian less the membrane's stress (geometric) term `σ ⊗ I`: Gauss–Newton
    /// on the stretch, exact on bending and creases. For a state whose membrane stress is
    /// an artefact of how it was reached (Newton's first iteration from an inertial
    /// prediction).
    NoMembraneStress,
}

/// What [`ShellModel::eval`] computes per element.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Eval {
    /// Energies only (the sink receives zero gradients and no Hessian).
    Energy,
    /// Energies and gradients.
    Gradient,
    /// Energies, gradients and Hessians of this kind.
    Hessian(Hessian),
}

impl Eval {
    /// Whether a Hessian is wanted, and which.
    fn hessian(self) -> (bool, Hessian) {
        match self {
            Eval::Energy | Eval::Gradient => (false, Hessian::Exact),
            Eval::Hessian(h) => (true, h),
        }
    }
}

/// Zero gradients handed to the sink in [`Eval::Energy`] mode (18 = a mid-edge face's 6
/// vertices, the largest element).
const ZEROS: [f64; 18] = [0.0; 18];

/// Options of [`ShellModel::new`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModelOptions {
    /// Membrane energy density (default St. Venant–Kirchhoff).
    pub membrane: MembraneModel,
    /// How plain paper bends (default: hinges). Creases are hinges in either model.
    pub bending: BendingModel,
    /// Angle parametrisation every hinge starts with (default θ); per hinge:
    /// [`ShellModel::set_angle_param`].
    pub angle_param: AngleParam,
    /// Stiffness of crease edges (default: torsional, `κ = D / 5 mm`).
    pub crease: CreaseModel,
    /// Gravitational acceleration (m/s², e.g. `(0, 0, −9.81)`); `None` (the default) is off.
    pub gravity: Option<Vec3>,
    /// Point forces `(vertex, force in N)`.
    pub point_forces: Vec<(usize, Vec3)>,
}

/// The energy of a configuration by kind, in joules.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct EnergyBreakdown {
    /// Membrane (stretching and shearing).
    pub stretch: f64,
    /// Bending of plain hinges.
    pub bend: f64,
    /// Crease hinges.
    pub crease: f64,
    /// Gravity, `−Σ m_v g·x_v`.
    pub gravity: f64,
    /// Point forces, `−Σ f·x_v`.
    pub external: f64,
}

impl EnergyBreakdown {
    /// The sum of all terms (`+∞` at a barrier).
    pub fn total(&self) -> f64 {
        self.stretch + self.bend + self.crease + self.gravity + self.external
    }
}

/// Rest data of every element of a sheet, built from a [`fold_mesh::Mesh`] and a
/// [`Material`]: membrane triangles on the flat material coordinates, one hinge per interior
/// edge (plain edges bend with `k = D/6`, crease edges follow the [`CreaseModel`]), lumped
/// masses and loads.
///
/// Rest angles start at 0 (the sheet is flat at rest); fold schedules ramp them with
/// [`ShellModel::set_rest_angle`] towards the creases' targets
/// ([`ShellModel::crease_target_angles`]).
#[derive(Clone, Debug)]
pub struct ShellModel {
    material: Material,
    membrane_model: MembraneModel,
    membrane_params: MembraneParams,
    rest_positions: Vec<Vec3>,
    face_verts: Vec<[usize; 3]>,
    face_rest: Vec<FaceRest>,
    bending: BendingModel,
    plate: PlateConstants,
    midedge: Vec<MidedgeFace>,
    hinges: Vec<Hinge>,
    hinge_verts: Vec<[usize; 4]>,
    hinge_params: Vec<HingeParams>,
    rest_angles: Vec<f64>,
    is_crease: Vec<bool>,
    masses: Vec<f64>,
    gravity: Option<Vec3>,
    point_forces: Vec<(usize, Vec3)>,
}

fn finite3(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

impl ShellModel {
    /// Builds the rest data of `mesh` in `material`.
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] for a bad crease parameter, a non-finite gravity, or a
    /// point force on a missing vertex or with a non-finite value;
    /// [`CoreError::InvalidMesh`] for a rest triangle without positive area.
    pub fn new(
        mesh: &Mesh,
        material: &Material,
        opts: &ModelOptions,
    ) -> Result<ShellModel, CoreError> {
        opts.crease.validate()?;
        let n = mesh.n_vertices();
        if let Some(g) = &opts.gravity {
            if !finite3(g) {
                return Err(CoreError::InvalidOption(format!(
                    "gravity {g:?} is not finite"
                )));
            }
        }
        for (i, (v, f)) in opts.point_forces.iter().enumerate() {
            if *v >= n {
                return Err(CoreError::InvalidOption(format!(
                    "point force {i} acts on vertex {v}, but the mesh has {n} vertices"
                )));
            }
            if !finite3(f) {
                return Err(CoreError::InvalidOption(format!(
                    "point force {i} {f:?} is not finite"
                )));
            }
        }
        let uv = mesh.uvs();
        let rest_positions: Vec<Vec3> = uv.iter().map(|p| Vec3::new(p[0], p[1], 0.0)).collect();
        let mut face_verts = Vec::with_capacity(mesh.n_faces());
        let mut face_rest = Vec::with_capacity(mesh.n_faces());
        for f in mesh.faces() {
            let v = mesh.face_vertices(f).map(|v| v.idx());
            let r = FaceRest::new(v.map(|i| uv[i])).ok_or_else(|| {
                CoreError::InvalidMesh(format!("face {} {v:?} has no positive rest area", f.0))
            })?;
            face_verts.push(v);
            face_rest.push(r);
        }
        let d = material.bending_stiffness();
        let hinges = mesh.hinges();
        let mut hinge_verts = Vec::with_capacity(hinges.len());
        let mut hinge_params = Vec::with_capacity(hinges.len());
        let mut is_crease = Vec::with_capacity(hinges.len());
        for h in &hinges {
            let l = mesh.edge_length(h.edge);
            let a1 = face_rest[h.faces[0].idx()].area;
            let a2 = face_rest[h.faces[1].idx()].area;
            let crease = h.kind.is_crease();
            let c = if crease {
                opts.crease.coefficient(material, l, a1, a2)
            } else {
                bending_coefficient(d, l, a1, a2)
            };
            let p = HingeParams::new(c, 0.0, opts.angle_param).map_err(|why| {
                CoreError::InvalidMesh(format!("hinge on edge {}: {why}", h.edge))
            })?;
            hinge_verts.push(h.verts.map(|v| v.idx()));
            hinge_params.push(p);
            is_crease.push(crease);
        }
        let masses = lumped_masses(
            n,
            face_verts.iter().zip(&face_rest).map(|(v, r)| (*v, r.area)),
            material.mass_per_area(),
        );
        let midedge = match opts.bending {
            BendingModel::Hinge => Vec::new(),
            BendingModel::Midedge => midedge_faces(&face_verts, &hinges, &rest_positions)?,
        };
        Ok(ShellModel {
            bending: opts.bending,
            plate: PlateConstants::of(material),
            midedge,
            material: *material,
            membrane_model: opts.membrane,
            membrane_params: MembraneParams::from_material(material),
            rest_positions,
            face_verts,
            face_rest,
            rest_angles: vec![0.0; hinges.len()],
            hinges,
            hinge_verts,
            hinge_params,
            is_crease,
            masses,
            gravity: opts.gravity,
            point_forces: opts.point_forces.clone(),
        })
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.rest_positions.len()
    }
    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }
    /// The flat rest positions `(u, v, 0)`, a natural initial state.
    pub fn rest_positions(&self) -> &[Vec3] {
        &self.rest_positions
    }
    /// Vertices of every face, in mesh face order.
    pub fn faces(&self) -> &[[usize; 3]] {
        &self.face_verts
    }
    /// Rest data of every face.
    pub fn face_rest(&self) -> &[FaceRest] {
        &self.face_rest
    }
    /// Every hinge (interior edge), in fold_mesh's order; rest angles and parameters are
    /// indexed like this.
    pub fn hinges(&self) -> &[Hinge] {
        &self.hinges
    }
    /// Energy parameters of hinge `i` (coefficient, rest angle, parametrisation).
    pub fn hinge_params(&self, i: usize) -> &HingeParams {
        &self.hinge_params[i]
    }
    /// True when hinge `i` is a crease edge.
    pub fn is_crease(&self, i: usize) -> bool {
        self.is_crease[i]
    }
    /// Per-hinge rest angle in radians (valley positive), indexed like [`ShellModel::hinges`].
    pub fn rest_angles(&self) -> &[f64] {
        &self.rest_angles
    }

    fn hinge_index(&self, i: usize) -> Result<(), CoreError> {
        if i < self.hinges.len() {
            Ok(())
        } else {
            Err(CoreError::NoSuchHinge {
                index: i,
                count: self.hinges.len(),
            })
        }
    }

    /// Sets the rest angle (radians, valley positive) of hinge `i`.
    ///
    /// # Errors
    /// [`CoreError::NoSuchHinge`]; [`CoreError::InvalidRestAngle`] when the angle is not
    /// finite, beyond ±180°, or at ±180° for a tan-form hinge.
    pub fn set_rest_angle(&mut self, i: usize, radians: f64) -> Result<(), CoreError> {
        self.hinge_index(i)?;
        self.hinge_params[i]
            .set_rest_angle(radians)
            .map_err(|why| CoreError::InvalidRestAngle {
                hinge: i,
                radians,
                why,
            })?;
        self.rest_angles[i] = radians;
        Ok(())
    }

    /// The angle parametrisation of hinge `i`.
    ///
    /// # Panics
    /// When `i` is out of range.
    pub fn angle_param(&self, i: usize) -> AngleParam {
        self.hinge_params[i].param()
    }

    /// Sets the angle parametrisation of hinge `i`.
    ///
    /// # Errors
    /// [`CoreError::NoSuchHinge`]; [`CoreError::InvalidRestAngle`] when its rest angle does
    /// not fit the new parametrisation (±180° for the tan form).
    pub fn set_angle_param(&mut self, i: usize, param: AngleParam) -> Result<(), CoreError> {
        self.hinge_index(i)?;
        let radians = self.rest_angles[i];
        self.hinge_params[i]
            .set_param(param)
            .map_err(|why| CoreError::InvalidRestAngle {
                hinge: i,
                radians,
                why,
            })
    }

    /// The creases' target fold angles in radians (valley positive), `None` for plain hinges.
    pub fn crease_target_angles(&self) -> Vec<Option<f64>> {
        self.hinges
            .iter()
            .map(|h| match h.kind {
                EdgeKind::Crease(c) => Some(c.angle_deg.to_radians()),
                _ => None,
            })
            .collect()
    }

    /// Lumped vertex masses `ρ t Σ Ā/3` (kg).
    pub fn lumped_masses(&self) -> Vec<f64> {
        self.masses.clone()
    }

    /// Gravitational acceleration, if on.
    pub fn gravity(&self) -> Option<Vec3> {
        self.gravity
    }
    /// Turns gravity on (`Some(g)`) or off.
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] when `g` is not finite.
    pub fn set_gravity(&mut self, g: Option<Vec3>) -> Result<(), CoreError> {
        if let Some(v) = &g {
            if !finite3(v) {
                return Err(CoreError::InvalidOption(format!(
                    "gravity {v:?} is not finite"
                )));
            }
        }
        self.gravity = g;
        Ok(())
    }
    /// The point forces.
    pub fn point_forces(&self) -> &[(usize, Vec3)] {
        &self.point_forces
    }
    /// Replaces the point forces.
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] for a missing vertex or a non-finite force (nothing is
    /// changed then).
    pub fn set_point_forces(&mut self, forces: Vec<(usize, Vec3)>) -> Result<(), CoreError> {
        for (i, (v, f)) in forces.iter().enumerate() {
            if *v >= self.n_vertices() || !finite3(f) {
                return Err(CoreError::InvalidOption(format!(
                    "point force {i} ({v}, {f:?}): vertex out of range or force not finite"
                )));
            }
        }
        self.point_forces = forces;
        Ok(())
    }

    fn check_positions(&self, x: &[Vec3]) -> Result<(), CoreError> {
        if x.len() != self.n_vertices() {
            return Err(CoreError::PositionCount {
                expected: self.n_vertices(),
                got: x.len(),
            });
        }
        if let Some(v) = x.iter().position(|p| !finite3(p)) {
            return Err(CoreError::NonFinitePosition {
                vertex: v,
                x: x[v].x,
                y: x[v].y,
                z: x[v].z,
            });
        }
        Ok(())
    }

    fn hinge_element(&self, i: usize) -> Element {
        let verts = self.hinge_verts[i];
        if self.is_crease[i] {
            Element::Crease { index: i, verts }
        } else {
            Element::Hinge { index: i, verts }
        }
    }

    /// Whether `energy` is acceptable for an element: finite, or `+∞` where `barrier` allows.
    fn check_energy(energy: f64, barrier: bool, element: Element) -> Result<bool, CoreError> {
        if energy.is_finite() {
            Ok(false)
        } else if barrier && energy == f64::INFINITY {
            Ok(true)
        } else {
            Err(CoreError::NotFinite {
                element,
                what: "energy",
            })
        }
    }

    /// Evaluates all elements at positions `x` (one per vertex): calls `sink.add` for each
    /// element with its global vertex indices, energy, gradient (vertex-major) and, for
    /// [`Eval::Hessian`], its dense Hessian (column-major); loads pass `None` (zero Hessian).
    /// With [`Eval::Energy`] only energies are computed (the fast kernels) and the sink
    /// receives zero gradients.
    ///
    /// Order: faces, hinges (plain and crease, in [`ShellModel::hinges`] order), gravity per
    /// vertex (when on, for vertices with mass), point forces. An element at a barrier
    /// (tan-form hinge at ±180°, collapsed neo-Hookean face) is passed with energy `+∞` and
    /// zero derivatives, and the breakdown's total is `+∞`.
    ///
    /// # Errors
    /// [`CoreError::PositionCount`], [`CoreError::NonFinitePosition`];
    /// [`CoreError::Degenerate`] for a hinge whose angle is undefined (zero-length edge or
    /// zero-area face); [`CoreError::NotFinite`] naming the element when an energy or
    /// derivative is NaN (or infinite other than at a barrier). The sink may have received
    /// some elements before the error.
    pub fn eval(
        &self,
        x: &[Vec3],
        eval: Eval,
        sink: &mut impl ElementSink,
    ) -> Result<EnergyBreakdown, CoreError> {
        self.check_positions(x)?;
        let mut out = EnergyBreakdown::default();
        self.eval_faces(x, eval, &mut out, sink)?;
        self.eval_midedge(x, eval, &mut out, sink)?;
        self.eval_hinges(x, eval, &mut out, sink)?;
        self.eval_loads(x, &mut out, sink)?;
        Ok(out)
    }

    fn eval_faces(
        &self,
        x: &[Vec3],
        eval: Eval,
        out: &mut EnergyBreakdown,
        sink: &mut impl ElementSink,
    ) -> Result<(), CoreError> {
        let (hessian, kind) = eval.hessian();
        let nh = self.membrane_model == MembraneModel::NeoHookean;
        let mut g9 = Vec9::zeros();
        let mut h9 = Mat9::zeros();
        for (i, (v, rest)) in self.face_verts.iter().zip(&self.face_rest).enumerate() {
            let xs = [x[v[0]], x[v[1]], x[v[2]]];
            let p = &self.membrane_params;
            let e = match (eval, self.membrane_model) {
                (Eval::Energy, MembraneModel::StVenantKirchhoff) => stvk_energy(rest, p, &xs),
                (Eval::Energy, m) => {
                    membrane_kernel(m, rest, p, &xs, &mut g9, None, Hessian::Exact)
                }
                (_, m) => {
                    membrane_kernel(m, rest, p, &xs, &mut g9, hessian.then_some(&mut h9), kind)
                }
            };
            let element = || Element::Face {
                index: i,
                verts: *v,
            };
            let at_barrier = Self::check_energy(e, nh, element())?;
            out.stretch += e;
            let derivs = Derivatives {
                grad: g9.as_slice(),
                hess: hessian.then(|| h9.as_slice()),
            };
            derivs.emit(sink, v, e, eval, at_barrier, element)?;
        }
        Ok(())
    }

    fn eval_hinges(
        &self,
        x: &[Vec3],
        eval: Eval,
        out: &mut EnergyBreakdown,
        sink: &mut impl ElementSink,
    ) -> Result<(), CoreError> {
        let (hessian, kind) = eval.hessian();
        let project = kind == Hessian::Projected;
        let mut g12 = Vec12::zeros();
        let mut h12 = Mat12::zeros();
        for (i, (v, p)) in self.hinge_verts.iter().zip(&self.hinge_params).enumerate() {
            if !self.bends_at_hinge(i) {
                continue;
            }
            let xs = [x[v[0]], x[v[1]], x[v[2]], x[v[3]]];
            let e = if eval == Eval::Energy {
                hinge_energy_only(p, &xs)
            } else {
                hinge_energy_mode(p, &xs, &mut g12, hessian.then_some(&mut h12), project)
            }
            .map_err(|d| CoreError::Degenerate {
                element: self.hinge_element(i),
                why: d.as_str(),
            })?;
            let barrier = p.param() == AngleParam::Tan;
            let at_barrier = Self::check_energy(e, barrier, self.hinge_element(i))?;
            if self.is_crease[i] {
                out.crease += e;
            } else {
                out.bend += e;
            }
            let derivs = Derivatives {
                grad: g12.as_slice(),
                hess: hessian.then(|| h12.as_slice()),
            };
            derivs.emit(sink, v, e, eval, at_barrier, || self.hinge_element(i))?;
        }
        Ok(())
    }

    /// True when hinge `i` is an element: every crease, and plain hinges under
    /// [`BendingModel::Hinge`] (under [`BendingModel::Midedge`] the faces bend instead).
    fn bends_at_hinge(&self, i: usize) -> bool {
        self.is_crease[i] || self.bending == BendingModel::Hinge
    }

    fn eval_midedge(
        &self,
        x: &[Vec3],
        eval: Eval,
        out: &mut EnergyBreakdown,
        sink: &mut impl ElementSink,
    ) -> Result<(), CoreError> {
        let (hessian, kind) = eval.hessian();
        let project = kind == Hessian::Projected;
        let mut verts = Vec::with_capacity(6);
        let mut grad = Vec::with_capacity(18);
        let mut hess = Vec::with_capacity(18 * 18);
        for (i, f) in self.midedge.iter().enumerate() {
            if f.rigid {
                continue;
            }
            let q = f.verts.map(|v| x[v]);
            let o = f.opposite.map(|v| v.map(|v| x[v]));
            let element = || Element::MidedgeFace {
                index: i,
                verts: f.verts,
            };
            verts.clear();
            verts.extend(f.vertices());
            if eval == Eval::Energy {
                let e = midedge_energy(&f.rest, &self.plate, &q, &o);
                Self::check_energy(e, false, element())?;
                out.bend += e;
                sink.add(&verts, e, &ZEROS[..3 * verts.len()], None);
                continue;
            }
            let (e, g, h) = midedge_energy_derivatives(&f.rest, &self.plate, &q, &o, project);
            Self::check_energy(e, false, element())?;
            out.bend += e;
            // The rows of the vertices present, in `verts` order.
            let mut rows = [0usize; 18];
            let mut nr = 0;
            for k in (0..6).filter(|&k| k < 3 || f.opposite[k - 3].is_some()) {
                for r in 3 * k..3 * k + 3 {
                    rows[nr] = r;
                    nr += 1;
                }
            }
            let rows = &rows[..nr];
            grad.clear();
            grad.extend(rows.iter().map(|&r| g[r]));
            hess.clear();
            if hessian {
                // Column-major over the rows present.
                hess.extend(
                    rows.iter()
                        .flat_map(|&b| rows.iter().map(move |&a| h[(a, b)])),
                );
            }
            let derivs = Derivatives {
                grad: &grad,
                hess: hessian.then_some(hess.as_slice()),
            };
            derivs.emit(sink, &verts, e, eval, false, element)?;
        }
        Ok(())
    }

    /// Makes the current shape of plain paper its rest bending under
    /// [`BendingModel::Midedge`] (each face's rest form the current one); no effect under
    /// hinges (their rest angles are set per hinge).
    pub fn set_rest_bending_to_current(&mut self, x: &[Vec3]) -> Result<(), CoreError> {
        self.check_positions(x)?;
        for f in &mut self.midedge {
            let q = f.verts.map(|v| x[v]);
            let o = f.opposite.map(|v| v.map(|v| x[v]));
            f.rest.b_bar = second_fundamental_form(&q, &o, f.rest.held);
        }
        Ok(())
    }

    /// The mid-edge faces' rest forms by vertex triple (empty under hinges, or when every
    /// face is flat at rest).
    pub fn rest_bending(&self) -> std::collections::HashMap<[usize; 3], nalgebra::Matrix2<f64>> {
        if self
            .midedge
            .iter()
            .all(|f| f.rest.b_bar == nalgebra::Matrix2::zeros())
        {
            return Default::default();
        }
        self.midedge
            .iter()
            .map(|f| (f.verts, f.rest.b_bar))
            .collect()
    }

    /// After surgery: faces with the same vertices as before keep their rest forms
    /// (`old`, from [`ShellModel::rest_bending`]); new faces of a sheet that had curved
    /// rest forms take the current shape's (the surgery leaves them where they are, as a
    /// cut carries the shape over unchanged).
    ///
    /// # Errors
    /// As [`ShellModel::set_rest_bending_to_current`].
    pub fn carry_rest_bending(
        &mut self,
        old: &std::collections::HashMap<[usize; 3], nalgebra::Matrix2<f64>>,
        x: &[Vec3],
    ) -> Result<(), CoreError> {
        if old.is_empty() || self.midedge.is_empty() {
            return Ok(());
        }
        self.check_positions(x)?;
        for f in &mut self.midedge {
            f.rest.b_bar = match old.get(&f.verts) {
                Some(b) => *b,
                None => second_fundamental_form(
                    &f.verts.map(|v| x[v]),
                    &f.opposite.map(|v| v.map(|v| x[v])),
                    f.rest.held,
                ),
            };
        }
        Ok(())
    }

    /// Under [`BendingModel::Midedge`]: the faces marked `rigid` (by face index) are a clamp,
    /// outside the sheet (no bending energy), and a free face beside one holds their shared
    /// edge ([`MidedgeRest::held`]: the clamp holds the paper's slope there). Returns how many
    /// edges are held; no effect under hinges.
    pub(crate) fn hold_midedge_clamps(&mut self, rigid: &[bool]) -> usize {
        if self.midedge.is_empty() {
            return 0;
        }
        for (f, &r) in self.midedge.iter_mut().zip(rigid) {
            f.rigid = r;
        }
        let mut held = 0;
        for h in self.hinges.iter().filter(|h| !h.kind.is_crease()) {
            let [_, _, a, b] = h.verts.map(|v| v.idx());
            let [fa, fb] = h.faces.map(|f| f.idx());
            // Face `fa`'s edge opposite `a` is shared with `fb`, and the other way round.
            for (free, own, other) in [(fa, a, fb), (fb, b, fa)] {
                if rigid[other] && !rigid[free] {
                    let face = &mut self.midedge[free];
                    let k = face
                        .verts
                        .iter()
                        .position(|&v| v == own)
                        .expect("hinge vertex in its face");
                    face.rest.held[k] = true;
                    held += 1;
                }
            }
        }
        held
    }

    /// The bending model.
    pub fn bending(&self) -> BendingModel {
        self.bending
    }

    /// The vertices of every element with a Hessian, in [`ShellModel::eval`]'s order (faces,
    /// mid-edge faces, bending hinges), padded with `usize::MAX`: what a sparse pattern is
    /// built for.
    pub fn element_vertices(&self) -> impl Iterator<Item = [usize; 6]> + '_ {
        let pad = |v: &[usize]| {
            let mut e = [usize::MAX; 6];
            e[..v.len()].copy_from_slice(v);
            e
        };
        self.face_verts
            .iter()
            .map(move |f| pad(f))
            .chain(self.midedge.iter().map(|f| {
                let mut e = [usize::MAX; 6];
                for (slot, v) in e.iter_mut().zip(f.vertices()) {
                    *slot = v;
                }
                e
            }))
            .chain(
                self.hinge_verts
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| self.bends_at_hinge(*i))
                    .map(move |(_, h)| pad(h)),
            )
    }

    fn eval_loads(
        &self,
        x: &[Vec3],
        out: &mut EnergyBreakdown,
        sink: &mut impl ElementSink,
    ) -> Result<(), CoreError> {
        if let Some(g) = &self.gravity {
            for (v, &m) in self.masses.iter().enumerate() {
                if m == 0.0 {
                    continue;
                }
                let (e, gr) = gravity_energy(m, g, &x[v]);
                Self::check_energy(e, false, Element::Gravity { vertex: v })?;
                out.gravity += e;
                sink.add(&[v], e, gr.as_slice(), None);
            }
        }
        for (i, (v, f)) in self.point_forces.iter().enumerate() {
            let (e, gr) = point_force_energy(f, &x[*v]);
            let element = Element::PointForce {
                index: i,
                vertex: *v,
            };
            Self::check_energy(e, false, element)?;
            out.external += e;
            sink.add(&[*v], e, gr.as_slice(), None);
        }
        Ok(())
    }

    /// The energy at `x`, without derivatives: [`ShellModel::eval`] with [`Eval::Energy`].
    ///
    /// # Errors
    /// As [`ShellModel::eval`] (the same states are errors).
    pub fn energy(&self, x: &[Vec3]) -> Result<EnergyBreakdown, CoreError> {
        self.eval(x, Eval::Energy, &mut NullSink)
    }

    /// The energy and its gradient as a flat vector of length 3N (`[x0, y0, z0, x1, …]`).
    ///
    /// # Errors
    /// As [`ShellModel::eval`].
    pub fn gradient(&self, x: &[Vec3]) -> Result<(EnergyBreakdown, Vec<f64>), CoreError> {
        let mut sink = GradientSink::new(self.n_vertices());
        let e = self.eval(x, Eval::Gradient, &mut sink)?;
        Ok((e, sink.grad))
    }

    /// The current signed dihedral angle (radians, valley positive) of every hinge; 0 for a
    /// hinge with a degenerate face (NaN positions give NaN: this does not validate `x`).
    ///
    /// # Panics
    /// When `x` has fewer entries than the model has vertices.
    pub fn angles(&self, x: &[Vec3]) -> Vec<f64> {
        self.hinge_verts
            .iter()
            .zip(&self.hinge_params)
            .map(|(v, p)| {
                let raw = dihedral_angle(&[x[v[0]], x[v[1]], x[v[2]], x[v[3]]]);
                match p.param() {
                    AngleParam::Theta => unwrap_angle(raw, p.branch()),
                    AngleParam::Tan => raw,
                }
            })
            .collect()
    }

    /// Sets hinge `i`'s energy coefficient (J): surgery keeps the coefficients of the hinges
    /// it does not create, so that cutting a crease leaves energy and forces unchanged.
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] for a negative or non-finite value, or a hinge out of range.
    pub fn set_hinge_stiffness(&mut self, i: usize, stiffness: f64) -> Result<(), CoreError> {
        self.hinge_index(i)?;
        self.hinge_params[i]
            .set_stiffness(stiffness)
            .map_err(CoreError::InvalidOption)
    }

    /// Sets hinge `i`'s unwrapping branch (radians); see [`ShellModel::update_angle_branches`].
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] for a hinge out of range.
    pub fn set_angle_branch(&mut self, i: usize, branch: f64) -> Result<(), CoreError> {
        self.hinge_index(i)?;
        self.hinge_params[i].set_branch(branch);
        Ok(())
    }

    /// Moves every θ-form hinge's unwrapping branch to its angle at `x`: call after each
    /// accepted step, so the energy stays continuous when a fold passes ±180°
    /// ([`crate::energy::unwrap_angle`]). The solver's step driver does.
    pub fn update_angle_branches(&mut self, x: &[Vec3]) {
        let angles = self.angles(x);
        for (p, a) in self.hinge_params.iter_mut().zip(angles) {
            p.set_branch(a);
        }
    }
}

/// An element's gradient and (when asked for) Hessian, as its kernel left them.
struct Derivatives<'a> {
    grad: &'a [f64],
    hess: Option<&'a [f64]>,
}

impl Derivatives<'_> {
    /// Hands the element to the sink: zero gradients under [`Eval::Energy`] (the kernel
    /// computed none), else its derivatives once they are checked finite (at a barrier they
    /// are zero by convention).
    fn emit(
        &self,
        sink: &mut impl ElementSink,
        verts: &[usize],
        energy: f64,
        eval: Eval,
        at_barrier: bool,
        element: impl Fn() -> Element,
    ) -> Result<(), CoreError> {
        if eval == Eval::Energy {
            sink.add(verts, energy, &ZEROS[..self.grad.len()], None);
            return Ok(());
        }
        if !at_barrier {
            check_derivs(self.grad, self.hess, element)?;
        }
        sink.add(verts, energy, self.grad, self.hess);
        Ok(())
    }
}

/// True when every value is finite: a branch-free OR over the exponent bits, which the
/// compiler vectorises (a running sum would be a serial dependency chain).
#[inline]
fn all_finite(v: &[f64]) -> bool {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    let mut bad = 0u64;
    for x in v {
        bad |= ((x.to_bits() & EXP) == EXP) as u64;
    }
    bad == 0
}

/// Checks that a gradient and (optional) Hessian are finite.
#[inline]
fn check_derivs(
    grad: &[f64],
    hess: Option<&[f64]>,
    element: impl Fn() -> Element,
) -> Result<(), CoreError> {
    if !all_finite(grad) {
        return Err(CoreError::NotFinite {
            element: element(),
            what: "gradient",
        });
    }
    if let Some(h) = hess {
        if !all_finite(h) {
            return Err(CoreError::NotFinite {
                element: element(),
                what: "Hessian",
            });
        }
    }
    Ok(())
}

/// One face's mid-edge bending element.
#[derive(Clone, Debug)]
struct MidedgeFace {
    verts: [usize; 3],
    /// The vertex across the edge opposite each vertex; `None` on the outline and across
    /// creases (which bend through their own springs).
    opposite: [Option<usize>; 3],
    rest: MidedgeRest,
    /// Part of a clamp ([`ShellModel::clamp_pinned_faces`]): held rigid, outside the sheet.
    rigid: bool,
}

impl MidedgeFace {
    /// The element's vertices: the face's, then the opposite ones present.
    fn vertices(&self) -> impl Iterator<Item = usize> + '_ {
        self.verts
            .iter()
            .chain(self.opposite.iter().flatten())
            .copied()
    }
}

/// The mid-edge elements of every face, flat at rest.
fn midedge_faces(
    faces: &[[usize; 3]],
    hinges: &[Hinge],
    rest: &[Vec3],
) -> Result<Vec<MidedgeFace>, CoreError> {
    let mut opposite = vec![[None; 3]; faces.len()];
    for h in hinges.iter().filter(|h| !h.kind.is_crease()) {
        let [_, _, a, b] = h.verts.map(|v| v.idx());
        for (face, own, other) in [(h.faces[0].idx(), a, b), (h.faces[1].idx(), b, a)] {
            let k = faces[face]
                .iter()
                .position(|&v| v == own)
                .expect("hinge vertex in its face");
            opposite[face][k] = Some(other);
        }
    }
    faces
        .iter()
        .zip(opposite)
        .enumerate()
        .map(|(i, (&verts, opposite))| {
            let r = MidedgeRest::new(verts.map(|v| rest[v]), nalgebra::Matrix2::zeros())
                .ok_or_else(|| {
                    CoreError::InvalidMesh(format!("face {i} {verts:?} has no positive rest area"))
                })?;
            Ok(MidedgeFace {
                verts,
                opposite,
                rest: r,
                rigid: false,
            })
        })
        .collect()
}
