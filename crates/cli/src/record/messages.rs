//! The recorded messages as prost types (mirroring `proto/`); `schema.rs` builds the matching
//! descriptors.

#![allow(missing_docs)]

/// foxglove.Vector3
#[derive(Clone, PartialEq, prost::Message)]
pub struct Vector3 {
    #[prost(double, tag = "1")]
    pub x: f64,
    #[prost(double, tag = "2")]
    pub y: f64,
    #[prost(double, tag = "3")]
    pub z: f64,
}

/// foxglove.Point3
#[derive(Clone, PartialEq, prost::Message)]
pub struct Point3 {
    #[prost(double, tag = "1")]
    pub x: f64,
    #[prost(double, tag = "2")]
    pub y: f64,
    #[prost(double, tag = "3")]
    pub z: f64,
}

/// foxglove.Quaternion
#[derive(Clone, PartialEq, prost::Message)]
pub struct Quaternion {
    #[prost(double, tag = "1")]
    pub x: f64,
    #[prost(double, tag = "2")]
    pub y: f64,
    #[prost(double, tag = "3")]
    pub z: f64,
    #[prost(double, tag = "4")]
    pub w: f64,
}

/// foxglove.Pose
#[derive(Clone, PartialEq, prost::Message)]
pub struct Pose {
    #[prost(message, optional, tag = "1")]
    pub position: Option<Vector3>,
    #[prost(message, optional, tag = "2")]
    pub orientation: Option<Quaternion>,
}

/// foxglove.Color
#[derive(Clone, PartialEq, prost::Message)]
pub struct Color {
    #[prost(double, tag = "1")]
    pub r: f64,
    #[prost(double, tag = "2")]
    pub g: f64,
    #[prost(double, tag = "3")]
    pub b: f64,
    #[prost(double, tag = "4")]
    pub a: f64,
}

/// foxglove.TriangleListPrimitive
#[derive(Clone, PartialEq, prost::Message)]
pub struct TriangleListPrimitive {
    #[prost(message, optional, tag = "1")]
    pub pose: Option<Pose>,
    #[prost(message, repeated, tag = "2")]
    pub points: Vec<Point3>,
    #[prost(message, optional, tag = "3")]
    pub color: Option<Color>,
    #[prost(message, repeated, tag = "4")]
    pub colors: Vec<Color>,
    #[prost(fixed32, repeated, tag = "5")]
    pub indices: Vec<u32>,
}

/// foxglove.LinePrimitive
#[derive(Clone, PartialEq, prost::Message)]
pub struct LinePrimitive {
    /// 0 strip, 1 loop, 2 list.
    #[prost(int32, tag = "1")]
    pub r#type: i32,
    #[prost(message, optional, tag = "2")]
    pub pose: Option<Pose>,
    #[prost(double, tag = "3")]
    pub thickness: f64,
    #[prost(bool, tag = "4")]
    pub scale_invariant: bool,
    #[prost(message, repeated, tag = "5")]
    pub points: Vec<Point3>,
    #[prost(message, optional, tag = "6")]
    pub color: Option<Color>,
    #[prost(message, repeated, tag = "7")]
    pub colors: Vec<Color>,
    #[prost(fixed32, repeated, tag = "8")]
    pub indices: Vec<u32>,
}

/// foxglove.SceneEntity (the fields shellfold writes)
#[derive(Clone, PartialEq, prost::Message)]
pub struct SceneEntity {
    #[prost(string, tag = "2")]
    pub frame_id: String,
    #[prost(string, tag = "3")]
    pub id: String,
    #[prost(bool, tag = "5")]
    pub frame_locked: bool,
    #[prost(message, repeated, tag = "11")]
    pub lines: Vec<LinePrimitive>,
    #[prost(message, repeated, tag = "12")]
    pub triangles: Vec<TriangleListPrimitive>,
}

/// foxglove.SceneUpdate
#[derive(Clone, PartialEq, prost::Message)]
pub struct SceneUpdate {
    #[prost(message, repeated, tag = "2")]
    pub entities: Vec<SceneEntity>,
}

/// shellfold.State
#[derive(Clone, PartialEq, prost::Message)]
pub struct State {
    #[prost(uint64, tag = "1")]
    pub frame: u64,
    #[prost(double, tag = "2")]
    pub time: f64,
    #[prost(uint64, tag = "3")]
    pub topology_version: u64,
    #[prost(double, repeated, tag = "4")]
    pub positions: Vec<f64>,
}

/// shellfold.Topology
#[derive(Clone, PartialEq, prost::Message)]
pub struct Topology {
    #[prost(uint64, tag = "1")]
    pub topology_version: u64,
    #[prost(uint32, repeated, tag = "2")]
    pub triangles: Vec<u32>,
    #[prost(uint32, repeated, tag = "3")]
    pub edges: Vec<u32>,
    #[prost(string, tag = "4")]
    pub edge_kinds: String,
    #[prost(double, repeated, tag = "5")]
    pub material_coords: Vec<f64>,
    #[prost(uint32, tag = "6")]
    pub first_new_vertex: u32,
}

/// shellfold.Edges
#[derive(Clone, PartialEq, prost::Message)]
pub struct Edges {
    #[prost(double, tag = "1")]
    pub time: f64,
    #[prost(uint32, repeated, tag = "2")]
    pub edge: Vec<u32>,
    #[prost(double, repeated, tag = "3")]
    pub rest_angle: Vec<f64>,
    #[prost(double, repeated, tag = "4")]
    pub angle: Vec<f64>,
}

/// shellfold.Diagnostics
#[derive(Clone, PartialEq, prost::Message)]
pub struct Diagnostics {
    #[prost(double, tag = "1")]
    pub time: f64,
    #[prost(double, tag = "2")]
    pub dt: f64,
    #[prost(double, tag = "3")]
    pub min_substep: f64,
    #[prost(uint32, tag = "4")]
    pub substeps: u32,
    #[prost(uint32, tag = "5")]
    pub rejected: u32,
    #[prost(uint32, tag = "6")]
    pub newton_iterations: u32,
    #[prost(uint32, tag = "7")]
    pub line_search_steps: u32,
    #[prost(uint32, tag = "8")]
    pub cg_iterations: u32,
    #[prost(uint32, tag = "9")]
    pub factorizations: u32,
    #[prost(double, tag = "10")]
    pub residual: f64,
    #[prost(double, tag = "11")]
    pub stretch: f64,
    #[prost(double, tag = "12")]
    pub bend: f64,
    #[prost(double, tag = "13")]
    pub crease: f64,
    #[prost(double, tag = "14")]
    pub gravity: f64,
    #[prost(double, tag = "15")]
    pub kinetic: f64,
    #[prost(double, tag = "16")]
    pub total: f64,
}
