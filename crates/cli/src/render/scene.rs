//! The plain data a frame is made of: no simulation types, so the renderer stands alone.

/// What a crease line is, which decides its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LineKind {
    /// A mountain fold (seen from the front).
    Mountain,
    /// A valley fold (seen from the front).
    Valley,
    /// A flat or unassigned crease, or any other line.
    Flat,
}

/// A crease segment in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// One end.
    pub a: [f64; 3],
    /// The other end.
    pub b: [f64; 3],
    /// Its kind (colour).
    pub kind: LineKind,
}

/// A folded sheet to draw.
#[derive(Debug, Clone, Copy, Default)]
pub struct Scene<'a> {
    /// Vertex positions.
    pub positions: &'a [[f64; 3]],
    /// Triangles as vertex indices, counter-clockwise seen from the front of the paper: the
    /// normal `(b-a)×(c-a)` points to the front side.
    pub triangles: &'a [[u32; 3]],
    /// Creases drawn as lines.
    pub lines: &'a [Line],
    /// Edges (vertex pairs, either order) across which normals are not smoothed: creases.
    pub sharp: &'a [[u32; 2]],
    /// Boundary edges of the sheet (vertex pairs), drawn as a subtle outline.
    pub outline: &'a [[u32; 2]],
}

/// A crease segment of a flat crease-pattern diagram, in sheet coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiagramLine {
    /// One end.
    pub a: [f64; 2],
    /// The other end.
    pub b: [f64; 2],
    /// Its kind: valley lines are dashed, mountain lines dash-dotted, flat ones solid.
    pub kind: LineKind,
}

/// A flat crease pattern: the unfolded sheet seen from above.
#[derive(Debug, Clone, Copy, Default)]
pub struct Diagram<'a> {
    /// Flat (material) coordinates of the sheet's vertices.
    pub uv: &'a [[f64; 2]],
    /// The sheet's triangles (indices into `uv`), filling the paper; orientation is free.
    pub triangles: &'a [[u32; 3]],
    /// The creases.
    pub lines: &'a [DiagramLine],
    /// Boundary edges of the sheet (index pairs into `uv`), drawn as the outline.
    pub outline: &'a [[u32; 2]],
}
