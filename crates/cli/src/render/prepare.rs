//! Turning a scene or a diagram into GPU-ready vertices and uniforms (all on the CPU, so
//! every check on the input happens before the device is touched).

use super::camera::{top_down, Camera, Frame};
use super::error::RenderError;
use super::geometry::{dash_pieces, push_segment, rgba, LineVertex, MeshVertex, Uniforms};
use super::light::{shadow_frame, shadow_map_size};
use super::math::{is_finite, m4_to_f32, norm, sub, to_f32, unrotate, V3};
use super::normals::corner_normals;
use super::occlusion::corner_occlusion;
use super::scene::{Diagram, LineKind, Scene};
use super::style::{DiagramStyle, Style};

/// Where the key light comes from in view space (x right, y up, z towards the viewer):
/// above and to the left of the eye, so whatever faces the camera is lit and panels at
/// different angles differ. It alone casts shadows.
const KEY: [f64; 3] = [-0.3, 0.4, 0.87];
/// A weaker fill light from the lower right, so a panel turned away from the key light is
/// not left in flat ambient.
const FILL: [f64; 3] = [0.45, -0.25, 0.86];
/// The fill light's share of the diffuse strength.
const FILL_SHARE: f32 = 0.3;

/// How far lines are moved towards the eye, in pixels at the framing centre.
const LINE_OFFSET_PX: f64 = 3.0;

/// Everything a frame needs, built on the CPU.
pub(crate) struct Prepared {
    pub width: u32,
    pub height: u32,
    /// Texels a side of the key light's shadow map when it is drawn (and `uniforms.shadow`
    /// set).
    pub shadow_map: Option<u32>,
    pub background: [u8; 3],
    pub mesh: Vec<MeshVertex>,
    pub lines: Vec<LineVertex>,
    pub uniforms: Uniforms,
}

fn check_indices<const N: usize>(
    what: &str,
    items: &[[u32; N]],
    n: usize,
) -> Result<(), RenderError> {
    match items
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= n))
    {
        Some(k) => Err(RenderError::InvalidScene(format!(
            "{what} {k} names a vertex beyond the {n} given"
        ))),
        None => Ok(()),
    }
}

fn check_finite(what: &str, mut points: impl Iterator<Item = V3>) -> Result<(), RenderError> {
    match points.position(|p| !is_finite(p)) {
        Some(k) => Err(RenderError::InvalidScene(format!(
            "{what} {k} has a non-finite coordinate"
        ))),
        None => Ok(()),
    }
}

/// Centre of the bounding box of `points` and the radius of the sphere around it holding
/// them all (1 for a single point, so framing still works).
pub(crate) fn bounds(points: impl Iterator<Item = V3> + Clone) -> (V3, f64) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points.clone() {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let c = [0, 1, 2].map(|d| 0.5 * (lo[d] + hi[d]));
    let r = points.map(|p| norm(sub(p, c))).fold(0.0, f64::max);
    (c, if r > 0.0 { r } else { 1.0 })
}

fn uniforms(frame: &Frame, radius: f64, width: u32, height: u32) -> Uniforms {
    let unit = |l: [f64; 3]| {
        let n = norm(l);
        [(l[0] / n) as f32, (l[1] / n) as f32, (l[2] / n) as f32, 0.0]
    };
    let offset = (LINE_OFFSET_PX * frame.pixel).min(0.02 * radius);
    Uniforms {
        view: m4_to_f32(&frame.view),
        proj: m4_to_f32(&frame.proj),
        light_view_proj: [[0.0; 4]; 4],
        front: [0.0; 4],
        back: [0.0; 4],
        light: unit(KEY),
        fill: unit(FILL),
        params: [
            0.0,
            offset as f32,
            if frame.perspective { 1.0 } else { 0.0 },
            0.0,
        ],
        viewport: [width as f32, height as f32, 0.0, 0.0],
        shadow: [0.0; 4],
    }
}

/// Shadows of the key light: its shadow frame for a map of `size` texels a side (the key's
/// direction taken back from view to model coordinates) in `u`. Returns the map's size.
fn set_shadow(u: &mut Uniforms, frame: &Frame, radius: f64, size: u32) -> Option<u32> {
    let s = shadow_frame(unrotate(&frame.view, KEY), radius, size)?;
    u.light_view_proj = m4_to_f32(&s.view_proj);
    u.shadow = [
        1.0,
        s.normal_offset as f32,
        s.depth_bias as f32,
        s.texel as f32,
    ];
    Some(s.size)
}

fn finite_width(w: f32) -> f32 {
    if w.is_finite() {
        w.clamp(0.0, 64.0)
    } else {
        0.0
    }
}

/// The corners of `scene`'s triangles moved by `-centre`, with their normals and, when
/// `style` asks for it, their contact darkening within the bounding `radius`.
fn paper(scene: &Scene, style: &Style, centre: V3, radius: f64) -> Vec<MeshVertex> {
    let p = scene.positions;
    let normals = corner_normals(p, scene.triangles, scene.sharp);
    let occlusion = if style.occlusion {
        corner_occlusion(p, scene.triangles, &normals, radius)
    } else {
        vec![1.0; normals.len()]
    };
    let corners = scene.triangles.iter().flatten().map(|&i| p[i as usize]);
    corners
        .zip(normals)
        .zip(occlusion)
        .map(|((q, normal), occlusion)| MeshVertex {
            pos: to_f32(sub(q, centre)),
            normal,
            occlusion,
        })
        .collect()
}

/// A 3D frame of `scene`.
pub(crate) fn prepare_scene(
    scene: &Scene,
    style: &Style,
    camera: &Camera,
) -> Result<Prepared, RenderError> {
    let p = scene.positions;
    if scene.triangles.is_empty() {
        return Err(RenderError::EmptyScene);
    }
    check_indices("triangle", scene.triangles, p.len())?;
    check_indices("sharp edge", scene.sharp, p.len())?;
    check_indices("outline edge", scene.outline, p.len())?;
    let corners = || scene.triangles.iter().flatten().map(|&i| p[i as usize]);
    check_finite("triangle corner", corners())?;
    let ends = || scene.lines.iter().flat_map(|l| [l.a, l.b]);
    check_finite("line end", ends())?;

    let (model_c, model_r) = bounds(corners().chain(ends()));
    let (c, radius, depth) = match camera.framing {
        Some(f) => (f.center, f.radius, norm(sub(model_c, f.center)) + model_r),
        None => (model_c, model_r, model_r),
    };
    if !is_finite(c) {
        return Err(RenderError::InvalidCamera(
            "framing centre is not finite".into(),
        ));
    }
    let frame = camera.frame(radius, depth)?;
    let at = |q: V3| to_f32(sub(q, c));

    // The darkening and the shadow belong to the model, not to the view: a zoomed window
    // (a framing smaller than the model) must not change them.
    let mesh = paper(scene, style, c, model_r);

    let mut lines: Vec<LineVertex> = Vec::new();
    if style.outline {
        let color = rgba(style.outline_color, style.outline_opacity.clamp(0.0, 1.0));
        let w = finite_width(style.outline_width);
        for e in scene.outline {
            // Butt ends: translucent segments must not overlap where they meet.
            push_segment(
                &mut lines,
                at(p[e[0] as usize]),
                at(p[e[1] as usize]),
                color,
                w,
                0.0,
            );
        }
    }
    if style.creases {
        let w = finite_width(style.crease_width);
        for l in scene.lines {
            let color = match l.kind {
                LineKind::Mountain => style.mountain,
                LineKind::Valley => style.valley,
                LineKind::Flat => style.flat,
            };
            push_segment(&mut lines, at(l.a), at(l.b), rgba(color, 1.0), w, 1.0);
        }
    }

    let mut u = uniforms(&frame, radius, camera.width, camera.height);
    u.front = rgba(style.front, 1.0);
    u.back = rgba(style.back, 1.0);
    let diffuse = style.diffuse.clamp(0.0, 1.0);
    u.light[3] = diffuse * (1.0 - FILL_SHARE);
    u.fill[3] = diffuse * FILL_SHARE;
    u.params[0] = style.ambient.clamp(0.0, 1.0);
    let shadow_map = if style.shadows {
        set_shadow(
            &mut u,
            &frame,
            depth,
            shadow_map_size(camera.width, camera.height),
        )
    } else {
        None
    };
    Ok(Prepared {
        width: camera.width,
        height: camera.height,
        shadow_map,
        background: style.background,
        mesh,
        lines,
        uniforms: u,
    })
}

/// A crease-pattern diagram of `d`, `width`×`height` pixels.
pub(crate) fn prepare_diagram(
    d: &Diagram,
    style: &DiagramStyle,
    width: u32,
    height: u32,
) -> Result<Prepared, RenderError> {
    if d.triangles.is_empty() {
        return Err(RenderError::EmptyScene);
    }
    let flat = |q: [f64; 2]| [q[0], q[1], 0.0];
    check_indices("triangle", d.triangles, d.uv.len())?;
    check_indices("outline edge", d.outline, d.uv.len())?;
    let corners = || {
        d.triangles
            .iter()
            .flatten()
            .map(|&i| flat(d.uv[i as usize]))
    };
    check_finite("triangle corner", corners())?;
    let ends = || d.lines.iter().flat_map(|l| [flat(l.a), flat(l.b)]);
    check_finite("line end", ends())?;

    let (c, radius) = bounds(corners().chain(ends()));
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for q in corners().chain(ends()) {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let margin = if style.margin.is_finite() {
        f64::from(style.margin).clamp(0.0, 0.45)
    } else {
        0.0
    };
    let frame = top_down(hi[0] - lo[0], hi[1] - lo[1], width, height, margin);
    let at = |q: V3| to_f32(sub(q, c));

    // Flat paper facing the viewer whichever way its triangles turn: both sides one colour.
    let mesh = d
        .triangles
        .iter()
        .flatten()
        .map(|&i| MeshVertex {
            pos: at(flat(d.uv[i as usize])),
            normal: [0.0, 0.0, 1.0],
            occlusion: 1.0,
        })
        .collect();

    let mut lines: Vec<LineVertex> = Vec::new();
    let w = finite_width(style.line_width);
    let px = frame.pixel;
    let len = |v: f32| f64::from(finite_width(v).max(0.5)) * px;
    let (dash, gap) = (len(style.dash), len(style.gap));
    // A dot as long as the line is wide, so it shows as a square.
    let dot = f64::from(w.max(1.0)) * px;
    for l in d.lines {
        let (color, pattern): ([u8; 3], &[f64]) = match l.kind {
            LineKind::Valley => (style.valley, &[dash, gap]),
            LineKind::Mountain => (style.mountain, &[dash, gap, dot, gap]),
            LineKind::Flat => (style.flat, &[]),
        };
        let (a, b) = (flat(l.a), flat(l.b));
        let ab = sub(b, a);
        for (t0, t1) in dash_pieces(norm(ab), pattern) {
            let point = |t: f64| [a[0] + t * ab[0], a[1] + t * ab[1], 0.0];
            let cap = if pattern.is_empty() { 1.0 } else { 0.0 };
            push_segment(
                &mut lines,
                at(point(t0)),
                at(point(t1)),
                rgba(color, 1.0),
                w,
                cap,
            );
        }
    }
    let w = finite_width(style.outline_width);
    for e in d.outline {
        let (a, b) = (flat(d.uv[e[0] as usize]), flat(d.uv[e[1] as usize]));
        push_segment(&mut lines, at(a), at(b), rgba(style.outline, 1.0), w, 1.0);
    }

    let mut u = uniforms(&frame, radius, width, height);
    u.front = rgba(style.paper, 1.0);
    u.back = rgba(style.paper, 1.0);
    // Unshaded: ambient 1, no diffuse.
    u.params[0] = 1.0;
    Ok(Prepared {
        width,
        height,
        shadow_map: None,
        background: style.background,
        mesh,
        lines,
        uniforms: u,
    })
}
