//! The folding engine: one sheet — its mesh, rest data, state, pins and rest-angle ramps —
//! and the operations a fold script (or a Rust or Python user) performs on it: cut creases
//! (surgery, then state transfer, then the ramp), pin and unpin by material position, step,
//! settle.
//!
//! Surgery is energy-neutral: new vertices take interpolated positions and velocities (so
//! split triangles keep their deformation), split edges keep their rest angle, edges made
//! inside a face get the (flat) angle they have, and Delaunay flips are allowed only where
//! the two triangles deform alike and lie flat, so the current shape stays at rest.

use std::collections::HashMap;

use fold_mesh::{Crease, EdgeId, FoldId, InsertOptions, Mesh, MeshError, Transfer};

use crate::energy::AngleParam;
use crate::schedule::{AngleRamp, Ramp, Schedule};
use crate::{
    integrate, CoreError, EnergyBreakdown, Material, ModelOptions, Pins, SettleReport, ShellModel,
    SolverParams, State, StepDiagnostics, StepError, Vec3, Workspace,
};

/// The angles of a [`Simulation::fold_creases`] step.
#[derive(Clone, Debug, PartialEq)]
pub enum CreaseAngles {
    /// A percentage (0–100) of each crease's assigned angle (its FOLD `edges_foldAngle`,
    /// or the angle it was cut with).
    Percent(f64),
    /// One angle per fold, in degrees (valley positive).
    Degrees(Vec<f64>),
}

/// One crease of a fold: a straight line on the flat sheet and its target angle.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CreaseLine {
    /// Start, in material coordinates (m).
    pub from: [f64; 2],
    /// End, in material coordinates (m).
    pub to: [f64; 2],
    /// Target fold angle in degrees: + valley, − mountain, |angle| ≤ 180.
    pub angle_deg: f64,
}

/// Why a change of the sheet's mesh failed.
#[derive(Debug, thiserror::Error)]
pub enum SurgeryError {
    /// The mesh operation refused (a point off the sheet, a zero-length or outline crease…);
    /// the sheet is unchanged.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The model could not be rebuilt on the new mesh or could not take the carried hinge
    /// data (e.g. a zero-area triangle, a rest angle its parametrisation does not allow).
    #[error("the model could not follow the new mesh: {0}")]
    Model(#[from] CoreError),
}

/// What went wrong in the engine.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A crease line could not be cut (outside the sheet, zero length, along the outline…).
    #[error("crease {index}: {source}")]
    Surgery {
        /// Which crease of the fold (0-based).
        index: usize,
        /// Why.
        source: SurgeryError,
    },
    /// A material point could not be made a vertex (off the sheet, not finite).
    #[error("vertex at ({u}, {v}) m: {source}", u = .at[0], v = .at[1])]
    Vertex {
        /// The point, in material coordinates (m).
        at: [f64; 2],
        /// Why.
        source: SurgeryError,
    },
    /// A bad argument (angle out of range, negative duration, …).
    #[error("{0}")]
    Invalid(String),
    /// The model rejected something.
    #[error(transparent)]
    Model(#[from] CoreError),
    /// Stepping failed.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The caller asked to stop (e.g. Ctrl-C); the state is the last step's.
    #[error("interrupted")]
    Interrupted,
}

/// A ramp of one edge's rest angle (kept by edge so it survives surgery).
#[derive(Copy, Clone, Debug)]
struct EdgeRamp {
    edge: EdgeId,
    from: f64,
    to: f64,
    start: f64,
    duration: f64,
    ramp: Ramp,
}

/// Per-edge hinge data carried across surgery.
#[derive(Copy, Clone, Debug)]
struct HingeData {
    rest: f64,
    param: AngleParam,
    branch: f64,
    stiffness: f64,
    length: f64,
    crease: bool,
}

/// A sheet being folded.
pub struct Simulation {
    mesh: Mesh,
    material: Material,
    options: ModelOptions,
    model: ShellModel,
    state: State,
    pins: Pins,
    ramps: Vec<EdgeRamp>,
    schedule: Schedule,
    params: SolverParams,
    workspace: Workspace,
    insert: InsertOptions,
    /// Topology version: bumped by every surgery.
    topology: u64,
}

impl Simulation {
    /// A flat sheet at rest at z = 0.
    ///
    /// # Errors
    /// [`SimError::Model`] when the model cannot be built (bad options), [`SimError::Invalid`]
    /// for bad solver parameters.
    pub fn new(
        mesh: Mesh,
        material: Material,
        options: ModelOptions,
        params: SolverParams,
    ) -> Result<Simulation, SimError> {
        params.validate().map_err(SimError::Invalid)?;
        let model = ShellModel::new(&mesh, &material, &options)?;
        let state = State::flat(&mesh);
        let pins = Pins::new(mesh.n_vertices());
        Ok(Simulation {
            mesh,
            material,
            options,
            model,
            state,
            pins,
            ramps: Vec::new(),
            schedule: Schedule::new(),
            params,
            workspace: Workspace::new(),
            insert: InsertOptions::default(),
            topology: 0,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// The model (rest data).
    pub fn model(&self) -> &ShellModel {
        &self.model
    }
    /// The state.
    pub fn state(&self) -> &State {
        &self.state
    }
    /// The pins.
    pub fn pins(&self) -> &Pins {
        &self.pins
    }
    /// The solver parameters.
    pub fn params(&self) -> &SolverParams {
        &self.params
    }
    /// How many surgeries have changed the topology.
    pub fn topology_version(&self) -> u64 {
        self.topology
    }
    /// The current rest-angle schedule (hinge-indexed, rebuilt after each surgery).
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// Energies at the current state.
    ///
    /// # Errors
    /// As [`ShellModel::energy`].
    pub fn energy(&self) -> Result<EnergyBreakdown, SimError> {
        Ok(self.model.energy(&self.state.x)?)
    }

    /// Replaces positions and velocities (same vertex count).
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a wrong count or non-finite values.
    pub fn set_state(&mut self, x: Vec<Vec3>, v: Vec<Vec3>) -> Result<(), SimError> {
        let n = self.mesh.n_vertices();
        if x.len() != n || v.len() != n {
            return Err(SimError::Invalid(format!(
                "expected {n} positions and velocities, got {} and {}",
                x.len(),
                v.len()
            )));
        }
        if !x.iter().chain(&v).all(|p| p.iter().all(|c| c.is_finite())) {
            return Err(SimError::Invalid(
                "positions and velocities must be finite".into(),
            ));
        }
        self.state.x = x;
        self.state.v = v;
        self.state.a = vec![Vec3::zeros(); n];
        self.model.update_angle_branches(&self.state.x);
        Ok(())
    }

    /// Makes the current bending the rest bending of every plain (non-crease) hinge: the paper
    /// is curled and stays so (the paper's curved sheets). Creases keep their ramps.
    ///
    /// # Errors
    /// As [`ShellModel::set_rest_angle`] (a tan-form hinge at ±180°).
    pub fn set_plain_rest_angles_to_current(&mut self) -> Result<(), SimError> {
        let angles = self.model.angles(&self.state.x);
        for (i, a) in angles.into_iter().enumerate() {
            if !self.model.is_crease(i) {
                self.model.set_rest_angle(i, a)?;
            }
        }
        self.model.set_rest_bending_to_current(&self.state.x)?;
        Ok(())
    }

    /// Cuts the crease lines into the sheet and ramps them together from their current rest
    /// angle to their targets over `duration` seconds starting now (the paper's gradual
    /// folding; several creases at once make reverse folds). Returns the fold id of each.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for |angle| > 180° or a bad duration; [`SimError::Surgery`]
    /// naming the crease that cannot be cut. A failed crease leaves the sheet as it was before
    /// this call's failing crease (earlier creases of the call stay cut but unscheduled).
    pub fn fold(
        &mut self,
        creases: &[CreaseLine],
        duration: f64,
        ramp: Ramp,
        param: AngleParam,
    ) -> Result<Vec<FoldId>, SimError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(SimError::Invalid(format!(
                "fold duration {duration} s must be finite and ≥ 0"
            )));
        }
        for (i, c) in creases.iter().enumerate() {
            if !(c.angle_deg.is_finite() && c.angle_deg.abs() <= 180.0) {
                return Err(SimError::Invalid(format!(
                    "crease {i}: angle {}° is outside [−180°, 180°]",
                    c.angle_deg
                )));
            }
            if param == AngleParam::Tan && c.angle_deg.abs() >= 180.0 {
                return Err(SimError::Invalid(format!(
                    "crease {i}: the 2 tan(θ/2) form cannot fold to ±180° (use at most 179.9°)"
                )));
            }
        }
        let mut ids = Vec::new();
        let now = self.state.t;
        for (i, c) in creases.iter().enumerate() {
            let id = self.mesh.new_fold_id();
            let chain = self
                .cut(c, id)
                .map_err(|source| SimError::Surgery { index: i, source })?;
            ids.push(id);
            // Ramp now, so that a later crease of the same call that splits these edges carries
            // the ramp onto both pieces.
            let target = c.angle_deg.to_radians();
            for e in chain {
                let from = self.model_rest_of_edge(e);
                self.ramps.push(EdgeRamp {
                    edge: e,
                    from,
                    to: target,
                    start: now,
                    duration,
                    ramp,
                });
                if let Some(h) = self.hinge_of_edge(e) {
                    self.model.set_angle_param(h, param)?;
                }
            }
        }
        self.rebuild_schedule()?;
        Ok(ids)
    }

    /// Folds every crease already in the mesh (imported from a FOLD pattern, or cut by
    /// earlier folds) to `fraction` of its assigned angle ([`fold_mesh::Crease::angle_deg`]),
    /// together, over `duration` seconds starting now: Origami Simulator's "fold percent".
    /// A fraction of 0 unfolds them. Returns how many crease edges were scheduled.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a fraction outside [0, 1], a bad duration, or a tan-form
    /// target at ±180°.
    pub fn fold_pattern(
        &mut self,
        fraction: f64,
        duration: f64,
        ramp: Ramp,
        param: AngleParam,
    ) -> Result<usize, SimError> {
        if !(0.0..=1.0).contains(&fraction) {
            return Err(SimError::Invalid(format!(
                "fold fraction {fraction} is outside [0, 1]"
            )));
        }
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(SimError::Invalid(format!(
                "fold duration {duration} s must be finite and ≥ 0"
            )));
        }
        let now = self.state.t;
        let mut targets = Vec::new();
        for (i, h) in self.model.hinges().iter().enumerate() {
            if let Some(c) = h.kind.crease() {
                let deg = c.angle_deg * fraction;
                if param == AngleParam::Tan && deg.abs() >= 180.0 {
                    return Err(SimError::Invalid(format!(
                        "edge {}: the 2 tan(θ/2) form cannot fold to ±180° (use a fold fraction below 1)",
                        h.edge
                    )));
                }
                targets.push((i, h.edge, deg.to_radians()));
            }
        }
        self.ramp_hinges(&targets, now, duration, ramp, param)?;
        Ok(targets.len())
    }

    /// Folds the creases of the folds `folds` (a FOLD pattern's edge indices, or the ids
    /// [`Simulation::fold`] returned) to `angles`, together, over `duration` seconds starting
    /// now: one step of a folding sequence. A crease may fold, unfold (0) or change sign
    /// in a later call; creases not named keep their ramps. Returns how many crease edges
    /// were scheduled.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the fold: a fold with no crease edge in the sheet, a
    /// repeated fold, an angle outside [−180°, 180°] (or at ±180° in the tan form), a
    /// percentage outside [0, 100], as many angles as folds not given, or a bad duration.
    /// Nothing is scheduled then.
    pub fn fold_creases(
        &mut self,
        folds: &[FoldId],
        angles: &CreaseAngles,
        duration: f64,
        ramp: Ramp,
        param: AngleParam,
    ) -> Result<usize, SimError> {
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(SimError::Invalid(format!(
                "fold duration {duration} s must be finite and ≥ 0"
            )));
        }
        let target = |k: usize, assigned: f64| -> Result<f64, SimError> {
            let deg = match angles {
                CreaseAngles::Percent(p) => {
                    if !(p.is_finite() && (0.0..=100.0).contains(p)) {
                        return Err(SimError::Invalid(format!(
                            "fold percent {p} is outside [0, 100]"
                        )));
                    }
                    assigned * p / 100.0
                }
                CreaseAngles::Degrees(a) => {
                    if a.len() != folds.len() {
                        return Err(SimError::Invalid(format!(
                            "{} angles for {} folds: give one per fold",
                            a.len(),
                            folds.len()
                        )));
                    }
                    a[k]
                }
            };
            if !(deg.is_finite() && deg.abs() <= 180.0) {
                return Err(SimError::Invalid(format!(
                    "fold {}: angle {deg}° is outside [−180, 180]",
                    folds[k].0
                )));
            }
            if param == AngleParam::Tan && deg.abs() >= 180.0 {
                return Err(SimError::Invalid(format!(
                    "fold {}: the 2 tan(θ/2) form cannot fold to ±180°",
                    folds[k].0
                )));
            }
            Ok(deg)
        };
        let index: HashMap<FoldId, usize> =
            folds.iter().enumerate().map(|(k, &f)| (f, k)).collect();
        if index.len() < folds.len() {
            let mut seen = std::collections::HashSet::new();
            let twice = folds.iter().find(|f| !seen.insert(**f)).expect("a repeat");
            return Err(SimError::Invalid(format!(
                "fold {} is named twice",
                twice.0
            )));
        }
        let mut targets = Vec::new();
        let mut found = vec![false; folds.len()];
        for (i, h) in self.model.hinges().iter().enumerate() {
            let Some(c) = h.kind.crease() else { continue };
            let Some(&k) = index.get(&c.fold) else {
                continue;
            };
            found[k] = true;
            targets.push((i, h.edge, target(k, c.angle_deg)?.to_radians()));
        }
        if let Some(k) = found.iter().position(|f| !f) {
            return Err(SimError::Invalid(format!(
                "fold {} has no crease in the sheet",
                folds[k].0
            )));
        }
        let now = self.state.t;
        self.ramp_hinges(&targets, now, duration, ramp, param)?;
        Ok(targets.len())
    }

    /// Ramps each hinge `(i, edge, to)` of `targets` from its current rest angle to `to`
    /// (radians) over `duration` from `now`.
    fn ramp_hinges(
        &mut self,
        targets: &[(usize, EdgeId, f64)],
        now: f64,
        duration: f64,
        ramp: Ramp,
        param: AngleParam,
    ) -> Result<(), SimError> {
        for &(i, e, to) in targets {
            self.ramps.push(EdgeRamp {
                edge: e,
                from: self.model.rest_angles()[i],
                to,
                start: now,
                duration,
                ramp,
            });
            self.model.set_angle_param(i, param)?;
        }
        self.rebuild_schedule()?;
        Ok(())
    }

    /// Cuts one crease and carries everything across; returns the chain of edges.
    fn cut(&mut self, c: &CreaseLine, id: FoldId) -> Result<Vec<EdgeId>, SurgeryError> {
        let opts = InsertOptions {
            delaunay: false,
            ..self.insert
        };
        let (from, to) = (c.from, c.to);
        let crease = Crease::new(id, c.angle_deg);
        // With moves off the filter is never asked: skip the scan.
        let movable = if opts.move_rel > 0.0 {
            self.movable_vertices()
        } else {
            Vec::new()
        };
        self.surgery(|m| {
            let mut flips = |_: &Mesh, _: EdgeId| true;
            let mut moves = |_: &Mesh, v: fold_mesh::VertexId, _: [f64; 2]| {
                movable.get(v.idx()).copied().unwrap_or(false)
            };
            let ins = m.insert_segment_with(from, to, crease, &opts, &mut flips, &mut moves)?;
            Ok((ins.chain, ins.transfer, ins.vertices))
        })
    }

    /// The vertices a fold line may move in material space without changing energy or
    /// forces: free ones whose faces all follow one affine map of the flat sheet (flat, and
    /// equally strained) and whose hinges are at rest flat. Moving such a vertex inside its
    /// star keeps that map, so every face keeps its strain and every hinge its angle.
    fn movable_vertices(&self) -> Vec<bool> {
        let m = &self.mesh;
        let x = &self.state.x;
        m.vertices()
            .map(|v| {
                if self.pins.is_pinned(v.idx()) || m.is_boundary_vertex(v) {
                    return false;
                }
                let mut first: Option<nalgebra::Matrix3x2<f64>> = None;
                for h in m.outgoing(v) {
                    if self.model_rest_of_edge(h.edge()).abs() > 1e-9 {
                        return false;
                    }
                    let (a, b) = (m.head(h), m.origin(m.next(m.next(h))));
                    let Some(f) = face_map(m, x, v, a, b) else {
                        return false;
                    };
                    match first {
                        None => first = Some(f),
                        Some(f0) if (f - f0).norm() <= 1e-9 * f0.norm().max(1.0) => {}
                        Some(_) => return false,
                    }
                }
                true
            })
            .collect()
    }

    /// Makes the material point `p` a vertex (reusing one within the snap tolerance) and
    /// returns it, carrying the state across.
    ///
    /// # Errors
    /// [`SimError::Vertex`] when `p` is off the sheet or not finite.
    pub fn add_vertex(&mut self, p: [f64; 2]) -> Result<fold_mesh::VertexId, SimError> {
        let snap = self.insert.snap_rel;
        self.surgery(|m| {
            let (v, tr) = match m.locate(p, snap)? {
                fold_mesh::Location::Vertex(v) => (v, Transfer::default()),
                fold_mesh::Location::Edge(e, t) => m.split_edge(e, t)?,
                fold_mesh::Location::Face(f, w) => m.split_face(f, w)?,
            };
            Ok((v, tr, vec![v]))
        })
        .map_err(|source| SimError::Vertex { at: p, source })
    }

    /// Runs a mesh operation (without flips), then carries state, pins, hinge data and ramps
    /// across it and flips plain edges around the vertices it reports where that is
    /// energy-neutral.
    fn surgery<T>(
        &mut self,
        op: impl FnOnce(&mut Mesh) -> Result<(T, Transfer, Vec<fold_mesh::VertexId>), MeshError>,
    ) -> Result<T, SurgeryError> {
        // Hinge data by edge before surgery.
        let angles = self.model.angles(&self.state.x);
        let mut by_edge: HashMap<EdgeId, HingeData> = HashMap::new();
        for (i, h) in self.model.hinges().iter().enumerate() {
            let p = self.model.hinge_params(i);
            by_edge.insert(
                h.edge,
                HingeData {
                    rest: self.model.rest_angles()[i],
                    param: p.param(),
                    branch: angles[i],
                    stiffness: p.stiffness(),
                    length: self.mesh.edge_length(h.edge),
                    crease: h.kind.is_crease(),
                },
            );
        }
        // Operate without flips, carry the state to the new vertices, then flip where neutral.
        let (out, mut transfer, vertices) = op(&mut self.mesh)?;
        self.transfer(&transfer);
        if self.insert.delaunay {
            let mut seeds: Vec<EdgeId> = transfer.new_edges.clone();
            for &v in &vertices {
                for h in self.mesh.outgoing(v) {
                    seeds.push(h.edge());
                    seeds.push(self.mesh.next(h).edge());
                }
            }
            let x = &self.state.x;
            let mut filter = |m: &Mesh, e: EdgeId| neutral_flip(m, x, e);
            let flipped = self.mesh.make_delaunay(seeds, &mut filter);
            transfer.flipped_edges.extend(flipped);
        }
        // Rebuild the rest data for the new mesh and carry hinge data over.
        let old_rest_bending = self.model.rest_bending();
        self.model = ShellModel::new(&self.mesh, &self.material, &self.options)?;
        self.model
            .carry_rest_bending(&old_rest_bending, &self.state.x)?;
        let split: HashMap<EdgeId, EdgeId> = transfer
            .split_edges
            .iter()
            .map(|&(old, new)| (new, old))
            .collect();
        // Flipped edges, and the edges at a moved vertex, are new hinges.
        let mut flipped: std::collections::HashSet<EdgeId> =
            transfer.flipped_edges.iter().copied().collect();
        for &v in &transfer.moved_vertices {
            flipped.extend(self.mesh.outgoing(v).map(|h| h.edge()));
        }
        let angles = self.model.angles(&self.state.x);
        for (i, &angle) in angles.iter().enumerate() {
            let e = self.model.hinges()[i].edge;
            // A split piece inherits from the edge it was cut from (chains of splits too).
            let mut src = e;
            while let Some(&o) = split.get(&src) {
                src = o;
            }
            let data = if flipped.contains(&e) {
                None
            } else {
                by_edge.get(&src).copied()
            };
            match data {
                Some(d) => {
                    // The old coefficient, shared by length among the pieces of a split
                    // edge: the discretisation of the bending energy stays what it was, so
                    // energy and forces do not change (the formula's coefficient would, as
                    // the faces beside an edge shrink).
                    let share = if d.length > 0.0 {
                        self.mesh.edge_length(e) / d.length
                    } else {
                        1.0
                    };
                    let mut rest = d.rest;
                    if d.crease == self.model.is_crease(i) {
                        self.model.set_hinge_stiffness(i, d.stiffness * share)?;
                    } else {
                        // An edge that just became a crease takes the crease model's
                        // stiffness k; its rest angle moves so that its energy stays
                        // k_old (θ − θ̄)² (the forces cannot stay too, with another k).
                        let k = self.model.hinge_params(i).stiffness();
                        if k > 0.0 {
                            let dev = d.branch - d.rest;
                            rest = d.branch - dev * (d.stiffness * share / k).sqrt();
                        }
                    }
                    self.model.set_angle_branch(i, d.branch)?;
                    self.model.set_angle_param(i, d.param)?;
                    self.model.set_rest_angle(i, rest)?;
                }
                None => {
                    // New or flipped hinge: at rest in the current shape.
                    self.model.set_angle_branch(i, angle)?;
                    self.model.set_rest_angle(i, angle)?;
                }
            }
        }
        // Ramps of split edges continue on both pieces.
        let mut extra = Vec::new();
        for r in &self.ramps {
            for &(old, new) in &transfer.split_edges {
                if r.edge == old {
                    extra.push(EdgeRamp { edge: new, ..*r });
                }
            }
        }
        self.ramps.extend(extra);
        self.rebuild_schedule()?;
        self.workspace.invalidate();
        self.topology += 1;
        Ok(out)
    }

    /// Carries positions, velocities, accelerations and pins to new vertices.
    fn transfer(&mut self, tr: &Transfer) {
        let lerp = |acc: &Vec3, x: &Vec3, w: f64| acc + x * w;
        tr.apply_to_vertices(&mut self.state.x, Vec3::zeros(), lerp);
        tr.apply_to_vertices(&mut self.state.v, Vec3::zeros(), lerp);
        tr.apply_to_vertices(&mut self.state.a, Vec3::zeros(), lerp);
        let n = self.mesh.n_vertices();
        self.pins.resize(n);
        // A vertex made between pinned vertices is held too (a pinned edge stays rigid).
        for nv in &tr.new_vertices {
            if nv.from.iter().all(|&(s, _)| self.pins.is_pinned(s.idx())) {
                let t = nv.from.iter().fold(Vec3::zeros(), |acc, &(s, w)| {
                    acc + self.pins.target(s.idx()).unwrap_or_default() * w
                });
                self.pins.pin(nv.vertex.idx(), t);
            }
        }
    }

    /// The hinge of edge `e`: hinges come in edge order (`Mesh::hinges`), so a binary search.
    fn hinge_of_edge(&self, e: EdgeId) -> Option<usize> {
        self.model
            .hinges()
            .binary_search_by_key(&e, |h| h.edge)
            .ok()
    }

    fn model_rest_of_edge(&self, e: EdgeId) -> f64 {
        self.hinge_of_edge(e)
            .map_or(0.0, |h| self.model.rest_angles()[h])
    }

    /// Regenerates the hinge-indexed schedule from the edge ramps.
    fn rebuild_schedule(&mut self) -> Result<(), CoreError> {
        let index: HashMap<EdgeId, usize> = self
            .model
            .hinges()
            .iter()
            .enumerate()
            .map(|(i, h)| (h.edge, i))
            .collect();
        let mut s = Schedule::new();
        for r in &self.ramps {
            if let Some(&h) = index.get(&r.edge) {
                s.push(AngleRamp {
                    hinge: h,
                    from: r.from,
                    to: r.to,
                    start: r.start,
                    duration: r.duration,
                    ramp: r.ramp,
                })?;
            }
        }
        self.schedule = s;
        Ok(())
    }

    /// Pins the vertices selected by `select(uv)` where they are now.
    pub fn pin_where(&mut self, select: impl Fn([f64; 2]) -> bool) -> usize {
        let mut k = 0;
        for v in self.mesh.vertices() {
            if select(self.mesh.uv(v)) {
                self.pins.pin(v.idx(), self.state.x[v.idx()]);
                k += 1;
            }
        }
        k
    }

    /// Pins vertex `v` at `at`, or moves its target there: the vertex travels to it over
    /// the next step (a prescribed motion; with contact, one that would take the sheet
    /// through itself fails the step).
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a vertex out of range or a non-finite target.
    pub fn pin_at(&mut self, v: usize, at: Vec3) -> Result<(), SimError> {
        let n = self.mesh.n_vertices();
        if v >= n {
            return Err(SimError::Invalid(format!(
                "vertex {v} out of range (the sheet has {n})"
            )));
        }
        if !at.iter().all(|c| c.is_finite()) {
            return Err(SimError::Invalid(format!(
                "pin target of vertex {v} must be finite, got {at:?}"
            )));
        }
        self.pins.pin(v, at);
        Ok(())
    }

    /// Releases the vertices selected by `select(uv)`.
    pub fn unpin_where(&mut self, select: impl Fn([f64; 2]) -> bool) -> usize {
        let mut k = 0;
        for v in self.mesh.vertices() {
            if select(self.mesh.uv(v)) && self.pins.is_pinned(v.idx()) {
                self.pins.unpin(v.idx());
                k += 1;
            }
        }
        k
    }

    /// Advances by `dt`.
    ///
    /// # Errors
    /// As [`integrate::step`].
    pub fn step(&mut self, dt: f64) -> Result<StepDiagnostics, SimError> {
        Ok(integrate::step(
            &self.params,
            &mut self.model,
            &mut self.state,
            &self.pins,
            &self.schedule,
            dt,
            &mut self.workspace,
        )?)
    }

    /// True when the last step (`last`) ended at equilibrium ([`integrate::is_settled`]).
    pub fn is_settled(&self, last: &StepDiagnostics) -> bool {
        integrate::is_settled(&self.params, &self.model, &self.state, &self.schedule, last)
    }

    /// Steps by `dt` until equilibrium or `max_time` (see [`integrate::settle`]).
    ///
    /// # Errors
    /// As [`integrate::settle`].
    pub fn settle(
        &mut self,
        dt: f64,
        max_time: f64,
        on_step: impl FnMut(&State, &StepDiagnostics),
    ) -> Result<SettleReport, SimError> {
        Ok(integrate::settle(
            &self.params,
            &mut self.model,
            &mut self.state,
            &self.pins,
            &self.schedule,
            dt,
            max_time,
            &mut self.workspace,
            on_step,
        )?)
    }
}

/// A flip is energy-neutral when the quadrilateral is flat in 3D and both triangles have the
/// same deformation gradient (then the new triangles inherit it too).
fn neutral_flip(m: &Mesh, x: &[Vec3], e: EdgeId) -> bool {
    let h = e.halfedge();
    let a = m.origin(h);
    let b = m.head(h);
    let c = m.origin(m.next(m.next(h)));
    let d = m.origin(m.next(m.next(h.twin())));
    match (face_map(m, x, a, b, c), face_map(m, x, b, a, d)) {
        (Some(f1), Some(f2)) => (f1 - f2).norm() <= 1e-9 * f1.norm().max(1.0),
        _ => false,
    }
}

/// The affine map (deformation gradient) from the flat triangle p, q, r to its current shape;
/// `None` when the flat triangle is degenerate.
fn face_map(
    m: &Mesh,
    x: &[Vec3],
    p: fold_mesh::VertexId,
    q: fold_mesh::VertexId,
    r: fold_mesh::VertexId,
) -> Option<nalgebra::Matrix3x2<f64>> {
    let (up, uq, ur) = (m.uv(p), m.uv(q), m.uv(r));
    let dm = nalgebra::Matrix2::new(uq[0] - up[0], ur[0] - up[0], uq[1] - up[1], ur[1] - up[1]);
    let dm_inv = dm.try_inverse()?;
    let ds = nalgebra::Matrix3x2::from_columns(&[x[q.idx()] - x[p.idx()], x[r.idx()] - x[p.idx()]]);
    Some(ds * dm_inv)
}
