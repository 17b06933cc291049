//! Colours and line settings: how the paper looks.

/// Colours and line settings of a 3D frame. [`Style::default`] looks like origami paper: a
/// vermilion front, an off-white back, on a neutral light grey.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// Colour of the front of the paper (the side the triangles' normals point to).
    pub front: [u8; 3],
    /// Colour of the back of the paper.
    pub back: [u8; 3],
    /// Background colour.
    pub background: [u8; 3],
    /// Colour of mountain creases.
    pub mountain: [u8; 3],
    /// Colour of valley creases.
    pub valley: [u8; 3],
    /// Colour of flat or unassigned creases.
    pub flat: [u8; 3],
    /// Colour of the sheet's outline.
    pub outline_color: [u8; 3],
    /// Opacity of the outline (0 to 1): below 1 it is blended over the paper, subtly.
    pub outline_opacity: f32,
    /// Whether creases are drawn as lines.
    pub creases: bool,
    /// Whether the sheet's outline is drawn.
    pub outline: bool,
    /// Width of crease lines in pixels.
    pub crease_width: f32,
    /// Width of the outline in pixels.
    pub outline_width: f32,
    /// Light that reaches every surface (0 to 1).
    pub ambient: f32,
    /// Strength of the diffuse light (0 to 1); `ambient + diffuse` is the brightest shade.
    pub diffuse: f32,
    /// Whether the key light casts shadows (the paper on itself).
    pub shadows: bool,
    /// Whether paper lying close over other paper is darkened, so stacked layers read.
    pub occlusion: bool,
}

impl Default for Style {
    fn default() -> Style {
        Style {
            front: [222, 88, 52],
            back: [246, 242, 232],
            background: [216, 218, 222],
            mountain: [150, 20, 28],
            valley: [34, 78, 178],
            flat: [110, 110, 110],
            outline_color: [60, 60, 60],
            outline_opacity: 0.6,
            creases: true,
            outline: true,
            crease_width: 2.0,
            outline_width: 1.5,
            ambient: 0.45,
            diffuse: 0.55,
            shadows: true,
            occlusion: true,
        }
    }
}

/// Colours and line settings of a crease-pattern diagram. [`DiagramStyle::default`] follows
/// classic folding diagrams: a white sheet with a dark grey outline, valleys as blue dashes,
/// mountains as red dash-dots.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagramStyle {
    /// Colour of the sheet.
    pub paper: [u8; 3],
    /// Background colour around the sheet.
    pub background: [u8; 3],
    /// Colour of the sheet's outline.
    pub outline: [u8; 3],
    /// Colour of mountain lines (dash-dot).
    pub mountain: [u8; 3],
    /// Colour of valley lines (dashed).
    pub valley: [u8; 3],
    /// Colour of flat or unassigned lines (solid).
    pub flat: [u8; 3],
    /// Width of crease lines in pixels.
    pub line_width: f32,
    /// Width of the outline in pixels.
    pub outline_width: f32,
    /// Length of a dash in pixels.
    pub dash: f32,
    /// Length of the gap between dashes (and between a dash and a dot) in pixels.
    pub gap: f32,
    /// Free space around the sheet, as a fraction of the image size on each side.
    pub margin: f32,
}

impl Default for DiagramStyle {
    fn default() -> DiagramStyle {
        DiagramStyle {
            paper: [255, 255, 255],
            background: [216, 218, 222],
            outline: [64, 64, 64],
            mountain: [204, 30, 36],
            valley: [30, 80, 200],
            flat: [120, 120, 120],
            line_width: 2.0,
            outline_width: 2.0,
            dash: 10.0,
            gap: 5.0,
            margin: 0.05,
        }
    }
}
