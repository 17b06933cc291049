//! The recorded messages as prost types (mirroring `proto/`); `schema.rs` builds the matching
//! descriptors.

/// foxglove.Vector3
#[derive(Clone, PartialEq, prost::Message)]
pub struct Vector3 {
    /// x component.
    #[prost(double, tag = "1")]
    pub x: f64,
    /// y component.
    #[prost(double, tag = "2")]
    pub y: f64,
    /// z component.
    #[prost(double, tag = "3")]
    pub z: f64,
}

/// foxglove.Point3
#[derive(Clone, PartialEq, prost::Message)]
pub struct Point3 {
    /// x (m).
    #[prost(double, tag = "1")]
    pub x: f64,
    /// y (m).
    #[prost(double, tag = "2")]
    pub y: f64,
    /// z (m).
    #[prost(double, tag = "3")]
    pub z: f64,
}

/// foxglove.Quaternion
#[derive(Clone, PartialEq, prost::Message)]
pub struct Quaternion {
    /// x of the vector part.
    #[prost(double, tag = "1")]
    pub x: f64,
    /// y of the vector part.
    #[prost(double, tag = "2")]
    pub y: f64,
    /// z of the vector part.
    #[prost(double, tag = "3")]
    pub z: f64,
    /// The scalar part.
    #[prost(double, tag = "4")]
    pub w: f64,
}

/// foxglove.Pose
#[derive(Clone, PartialEq, prost::Message)]
pub struct Pose {
    /// Translation.
    #[prost(message, optional, tag = "1")]
    pub position: Option<Vector3>,
    /// Rotation.
    #[prost(message, optional, tag = "2")]
    pub orientation: Option<Quaternion>,
}

/// foxglove.Color
#[derive(Clone, PartialEq, prost::Message)]
pub struct Color {
    /// Red, 0–1.
    #[prost(double, tag = "1")]
    pub r: f64,
    /// Green, 0–1.
    #[prost(double, tag = "2")]
    pub g: f64,
    /// Blue, 0–1.
    #[prost(double, tag = "3")]
    pub b: f64,
    /// Opacity, 0–1.
    #[prost(double, tag = "4")]
    pub a: f64,
}

/// foxglove.TriangleListPrimitive
#[derive(Clone, PartialEq, prost::Message)]
pub struct TriangleListPrimitive {
    /// Where the points are given (shellfold: the identity).
    #[prost(message, optional, tag = "1")]
    pub pose: Option<Pose>,
    /// Three corners per triangle (without `indices`).
    #[prost(message, repeated, tag = "2")]
    pub points: Vec<Point3>,
    /// The colour of every triangle when `colors` is empty.
    #[prost(message, optional, tag = "3")]
    pub color: Option<Color>,
    /// One colour per point (empty: `color`).
    #[prost(message, repeated, tag = "4")]
    pub colors: Vec<Color>,
    /// Indices into `points`, three per triangle (empty: the points in order).
    #[prost(fixed32, repeated, tag = "5")]
    pub indices: Vec<u32>,
}

/// foxglove.LinePrimitive
#[derive(Clone, PartialEq, prost::Message)]
pub struct LinePrimitive {
    /// 0 strip, 1 loop, 2 list.
    #[prost(int32, tag = "1")]
    pub r#type: i32,
    /// Where the points are given (shellfold: the identity).
    #[prost(message, optional, tag = "2")]
    pub pose: Option<Pose>,
    /// Line width (pixels when `scale_invariant`).
    #[prost(double, tag = "3")]
    pub thickness: f64,
    /// Whether `thickness` is in pixels rather than metres.
    #[prost(bool, tag = "4")]
    pub scale_invariant: bool,
    /// The points (pairs for a list).
    #[prost(message, repeated, tag = "5")]
    pub points: Vec<Point3>,
    /// The colour of every line when `colors` is empty.
    #[prost(message, optional, tag = "6")]
    pub color: Option<Color>,
    /// One colour per point (empty: `color`).
    #[prost(message, repeated, tag = "7")]
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: the points in order).
    #[prost(fixed32, repeated, tag = "8")]
    pub indices: Vec<u32>,
}

/// foxglove.SceneEntity (the fields shellfold writes)
#[derive(Clone, PartialEq, prost::Message)]
pub struct SceneEntity {
    /// The coordinate frame (shellfold: `world`).
    #[prost(string, tag = "2")]
    pub frame_id: String,
    /// The entity's name (`paper`, `creases`), the same in every frame.
    #[prost(string, tag = "3")]
    pub id: String,
    /// Whether it moves with its frame (shellfold: false).
    #[prost(bool, tag = "5")]
    pub frame_locked: bool,
    /// Line primitives.
    #[prost(message, repeated, tag = "11")]
    pub lines: Vec<LinePrimitive>,
    /// Triangle primitives.
    #[prost(message, repeated, tag = "12")]
    pub triangles: Vec<TriangleListPrimitive>,
}

/// foxglove.SceneUpdate
#[derive(Clone, PartialEq, prost::Message)]
pub struct SceneUpdate {
    /// The entities, replaced whole.
    #[prost(message, repeated, tag = "2")]
    pub entities: Vec<SceneEntity>,
}

/// shellfold.State
#[derive(Clone, PartialEq, prost::Message)]
pub struct State {
    /// Frame number, from 0.
    #[prost(uint64, tag = "1")]
    pub frame: u64,
    /// Simulated time (s).
    #[prost(double, tag = "2")]
    pub time: f64,
    /// The `/sim/topology` the positions belong to.
    #[prost(uint64, tag = "3")]
    pub topology_version: u64,
    /// Vertex positions (m), packed x0 y0 z0 x1 ….
    #[prost(double, repeated, tag = "4")]
    pub positions: Vec<f64>,
}

/// shellfold.Topology
#[derive(Clone, PartialEq, prost::Message)]
pub struct Topology {
    /// The version `/sim/state` refers to.
    #[prost(uint64, tag = "1")]
    pub topology_version: u64,
    /// Three vertex indices per triangle, counter-clockwise seen from the front.
    #[prost(uint32, repeated, tag = "2")]
    pub triangles: Vec<u32>,
    /// Two vertex indices per edge.
    #[prost(uint32, repeated, tag = "3")]
    pub edges: Vec<u32>,
    /// One letter per edge: B boundary, P plain, M mountain, V valley, F flat, U unassigned.
    #[prost(string, tag = "4")]
    pub edge_kinds: String,
    /// Flat-sheet coordinates (m), packed u0 v0 u1 v1 ….
    #[prost(double, repeated, tag = "5")]
    pub material_coords: Vec<f64>,
    /// Vertices from this index on were made by the last surgery.
    #[prost(uint32, tag = "6")]
    pub first_new_vertex: u32,
}

/// shellfold.Edges
#[derive(Clone, PartialEq, prost::Message)]
pub struct Edges {
    /// Simulated time (s).
    #[prost(double, tag = "1")]
    pub time: f64,
    /// The edge index of each hinge.
    #[prost(uint32, repeated, tag = "2")]
    pub edge: Vec<u32>,
    /// Each hinge's rest angle (degrees).
    #[prost(double, repeated, tag = "3")]
    pub rest_angle: Vec<f64>,
    /// Each hinge's current angle (degrees).
    #[prost(double, repeated, tag = "4")]
    pub angle: Vec<f64>,
}

/// shellfold.Diagnostics
#[derive(Clone, PartialEq, prost::Message)]
pub struct Diagnostics {
    /// Simulated time at the end of the step (s).
    #[prost(double, tag = "1")]
    pub time: f64,
    /// The step's length (s).
    #[prost(double, tag = "2")]
    pub dt: f64,
    /// Smallest sub-step taken (s).
    #[prost(double, tag = "3")]
    pub min_substep: f64,
    /// Accepted sub-steps.
    #[prost(uint32, tag = "4")]
    pub substeps: u32,
    /// Rejected sub-step attempts.
    #[prost(uint32, tag = "5")]
    pub rejected: u32,
    /// Newton iterations over all sub-steps.
    #[prost(uint32, tag = "6")]
    pub newton_iterations: u32,
    /// Line-search backtracks over all sub-steps.
    #[prost(uint32, tag = "7")]
    pub line_search_steps: u32,
    /// Conjugate-gradient iterations.
    #[prost(uint32, tag = "8")]
    pub cg_iterations: u32,
    /// Numeric factorisations.
    #[prost(uint32, tag = "9")]
    pub factorizations: u32,
    /// Largest force on a free vertex divided by its weight (m/s²).
    #[prost(double, tag = "10")]
    pub residual: f64,
    /// Membrane energy (J).
    #[prost(double, tag = "11")]
    pub stretch: f64,
    /// Bending energy of plain hinges (J).
    #[prost(double, tag = "12")]
    pub bend: f64,
    /// Energy of crease hinges (J).
    #[prost(double, tag = "13")]
    pub crease: f64,
    /// Gravitational energy (J).
    #[prost(double, tag = "14")]
    pub gravity: f64,
    /// Kinetic energy (J).
    #[prost(double, tag = "15")]
    pub kinetic: f64,
    /// Total energy, kinetic included (J).
    #[prost(double, tag = "16")]
    pub total: f64,
    /// Contact pairs within the barrier's reach at the end of the step.
    #[prost(uint32, tag = "17")]
    pub contact_pairs: u32,
    /// Smallest gap between candidate contact pairs (m; +inf when none).
    #[prost(double, tag = "18")]
    pub contact_min_gap: f64,
    /// Contact barrier energy (J).
    #[prost(double, tag = "19")]
    pub contact_energy: f64,
    /// Newton steps shortened by continuous collision detection.
    #[prost(uint32, tag = "20")]
    pub contact_caps: u32,
}
