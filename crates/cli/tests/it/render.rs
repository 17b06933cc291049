//! The headless renderer on the software Vulkan driver (lavapipe: Debian's
//! mesa-vulkan-drivers) or whatever adapter the machine has.
//!
//! Reference images live in `tests/reference/`. After an intended change of the look,
//! regenerate them with
//!
//! ```sh
//! SHELLFOLD_BLESS=1 cargo test -p shellfold-cli --test it render::
//! ```
//!
//! and look at the new PNGs before committing them. Every rendered image of this suite is
//! also written to the test target's temporary folder (`target/tmp/render-*.png`).

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, OnceLock};

use image::RgbaImage;
use shellfold_cli::render::{
    encode_png, save_png, wgpu, write_animation, Backends, Camera, Diagram, DiagramLine,
    DiagramStyle, Line, LineKind, Projection, RenderError, Renderer, Scene, Style, ViewTarget,
};

/// One renderer for the whole suite: made once, like a real caller would.
fn renderer() -> MutexGuard<'static, Renderer> {
    static R: OnceLock<Mutex<Renderer>> = OnceLock::new();
    R.get_or_init(|| {
        let r = Renderer::new().unwrap_or_else(|e| panic!("{e}"));
        eprintln!("adapter: {}", r.adapter_info());
        Mutex::new(r)
    })
    .lock()
    .unwrap_or_else(|e| e.into_inner())
}

fn dump(name: &str, img: &RgbaImage) {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("render-{name}.png"));
    save_png(img, &path).unwrap_or_else(|e| panic!("{e}"));
}

/// A plain-data mesh with everything `Scene` borrows.
#[derive(Default)]
struct Mesh {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<Line>,
    sharp: Vec<[u32; 2]>,
    outline: Vec<[u32; 2]>,
}

impl Mesh {
    fn scene(&self) -> Scene<'_> {
        Scene {
            positions: &self.positions,
            triangles: &self.triangles,
            lines: &self.lines,
            sharp: &self.sharp,
            outline: &self.outline,
        }
    }

    /// Adds `other`'s triangles and outline (creases left out), as a separate piece.
    fn append(&mut self, other: &Mesh) {
        let first = self.positions.len() as u32;
        self.positions.extend(&other.positions);
        let shift = |i: u32| i + first;
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(shift)));
        self.outline
            .extend(other.outline.iter().map(|e| e.map(shift)));
    }
}

/// An `n`×`n`-cell grid over [-1, 1]², counter-clockwise in xy (front = +z), mapped
/// through `f`. With `crease`, the column x = 0 (n even) is a crease of that kind.
fn grid(n: u32, f: impl Fn(f64, f64) -> [f64; 3], crease: Option<LineKind>) -> Mesh {
    let mut m = Mesh::default();
    let id = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -1.0 + 2.0 * f64::from(i) / f64::from(n),
                -1.0 + 2.0 * f64::from(j) / f64::from(n),
            );
            m.positions.push(f(x, y));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    for k in 0..n {
        m.outline.push([id(k, 0), id(k + 1, 0)]);
        m.outline.push([id(n, k), id(n, k + 1)]);
        m.outline.push([id(k + 1, n), id(k, n)]);
        m.outline.push([id(0, k + 1), id(0, k)]);
    }
    if let Some(kind) = crease {
        let i = n / 2;
        for j in 0..n {
            let (a, b) = (id(i, j), id(i, j + 1));
            m.sharp.push([a, b]);
            m.lines.push(Line {
                a: m.positions[a as usize],
                b: m.positions[b as usize],
                kind,
            });
        }
    }
    m
}

/// The sheet folded in half along x = 0 (a valley, front inside), standing as a V that
/// opens upwards: each half tilted `fold/2` from the horizontal.
fn folded(fold_deg: f64) -> Mesh {
    let t = (0.5 * fold_deg).to_radians();
    grid(
        8,
        |x: f64, y| [x.signum() * x.abs() * t.cos(), y, x.abs() * t.sin()],
        Some(LineKind::Valley),
    )
}

fn flat_sheet() -> Mesh {
    grid(2, |x, y| [x, y, 0.0], None)
}

/// Very different colours, so classifying a pixel is easy after lighting.
fn test_style() -> Style {
    Style {
        front: [230, 30, 20],
        back: [30, 60, 230],
        background: [200, 200, 200],
        ..Style::default()
    }
}

fn camera(direction: [f64; 3], size: u32) -> Camera {
    Camera {
        direction,
        width: size,
        height: size,
        ..Camera::default()
    }
}

fn px(img: &RgbaImage, x: u32, y: u32) -> [u8; 4] {
    img.get_pixel(x, y).0
}

fn is_front(p: [u8; 4]) -> bool {
    u32::from(p[0]) > 2 * u32::from(p[2]) + 20 && u32::from(p[0]) > 2 * u32::from(p[1])
}

fn is_back(p: [u8; 4]) -> bool {
    u32::from(p[2]) > 2 * u32::from(p[0]) + 20 && u32::from(p[2]) > u32::from(p[1]) + 40
}

#[test]
fn flat_sheet_shows_front_from_above_back_from_below_and_background_around() {
    let m = flat_sheet();
    let style = test_style();
    let mut r = renderer();
    for (name, dir, want_front) in [
        ("top", [0.0, 0.0, 1.0], true),
        ("bottom", [0.0, 0.0, -1.0], false),
    ] {
        let img = r
            .render(&m.scene(), &style, &camera(dir, 96))
            .unwrap_or_else(|e| panic!("{e}"));
        dump(&format!("flat-{name}"), &img);
        assert_eq!(img.dimensions(), (96, 96));
        let c = px(&img, 48, 48);
        assert_eq!(is_front(c), want_front, "{name}: centre {c:?}");
        assert_eq!(is_back(c), !want_front, "{name}: centre {c:?}");
        for (x, y) in [(0, 0), (95, 0), (0, 95), (95, 95)] {
            assert_eq!(
                px(&img, x, y),
                [200, 200, 200, 255],
                "{name}: corner ({x}, {y})"
            );
        }
    }
}

#[test]
fn folded_sheet_from_three_quarters_shows_both_sides() {
    let m = folded(160.0);
    let img = renderer()
        .render(
            &m.scene(),
            &test_style(),
            &camera(Camera::default().direction, 128),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    dump("folded-sides", &img);
    let front = img.pixels().filter(|p| is_front(p.0)).count();
    let back = img.pixels().filter(|p| is_back(p.0)).count();
    eprintln!("front pixels {front}, back pixels {back}");
    assert!(front > 200, "front pixels: {front}");
    assert!(back > 200, "back pixels: {back}");
}

#[test]
fn odd_sizes_keep_their_shape_and_corners() {
    let m = flat_sheet();
    let style = test_style();
    let mut r = renderer();
    for (w, h) in [(100, 60), (33, 70), (1, 1)] {
        let cam = Camera {
            width: w,
            height: h,
            ..camera([0.0, 0.0, 1.0], w)
        };
        let img = r
            .render(&m.scene(), &style, &cam)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(img.dimensions(), (w, h));
        if w > 1 {
            assert_eq!(px(&img, 0, 0), [200, 200, 200, 255], "{w}x{h}");
            assert_eq!(px(&img, w - 1, h - 1), [200, 200, 200, 255], "{w}x{h}");
            assert!(is_front(px(&img, w / 2, h / 2)), "{w}x{h}");
        }
    }
}

/// Brightness (sum of channels) of a pixel.
fn luma(p: [u8; 4]) -> i32 {
    i32::from(p[0]) + i32::from(p[1]) + i32::from(p[2])
}

#[test]
fn sharp_crease_breaks_shading_and_smooth_edge_does_not() {
    // A sheet bent down 40° along x = 0, seen straight from above: the crease is the
    // image's middle column, the right panel turns away from the key light.
    let v = |sharp: bool| {
        // Coarse: smoothing spreads over a whole cell on each side.
        let mut m = grid(
            4,
            |x, y| [x, y, -x.max(0.0) * 40f64.to_radians().tan()],
            None,
        );
        if sharp {
            m.sharp = (0..4).map(|j| [j * 5 + 2, (j + 1) * 5 + 2]).collect();
        }
        m
    };
    let style = Style {
        creases: false,
        outline: false,
        ..test_style()
    };
    let cam = Camera {
        up: [0.0, 1.0, 0.0],
        projection: Projection::Orthographic,
        ..camera([0.0, 0.0, 1.0], 128)
    };
    let mut r = renderer();
    let mut jump = Vec::new();
    for sharp in [true, false] {
        let img = r
            .render(&v(sharp).scene(), &style, &cam)
            .unwrap_or_else(|e| panic!("{e}"));
        dump(
            if sharp {
                "crease-sharp"
            } else {
                "crease-smooth"
            },
            &img,
        );
        // Either side of the crease, and well inside each panel.
        let (l, r) = (luma(px(&img, 61, 64)), luma(px(&img, 66, 64)));
        let (far_l, far_r) = (luma(px(&img, 35, 64)), luma(px(&img, 93, 64)));
        eprintln!("sharp {sharp}: near {l} | {r}, far {far_l} | {far_r}");
        // The panels themselves are lit differently either way.
        assert!((far_l - far_r).abs() > 25, "panels {far_l} vs {far_r}");
        jump.push((l - r).abs());
    }
    assert!(jump[0] > 25, "sharp crease jump {}", jump[0]);
    assert!(
        jump[1] * 3 < jump[0],
        "smooth jump {} vs sharp {}",
        jump[1],
        jump[0]
    );
}

fn no_adapter(backends: Backends) {
    match Renderer::with_backends(backends) {
        Err(e @ RenderError::NoAdapter { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("mesa-vulkan-drivers"), "{msg}");
            assert!(msg.contains("no graphics adapter"), "{msg}");
        }
        Err(e) => panic!("expected NoAdapter, got {e}"),
        Ok(r) => panic!("expected NoAdapter, got {}", r.adapter_info()),
    }
}

#[test]
fn no_adapter_is_an_error_naming_the_driver_package() {
    no_adapter(Backends::empty());
    // Neither exists on Linux.
    #[cfg(target_os = "linux")]
    no_adapter(Backends::METAL | Backends::DX12);
}

#[test]
fn bad_input_is_an_error_and_the_renderer_still_works() {
    let m = flat_sheet();
    let style = test_style();
    let mut r = renderer();
    let cam = camera([0.0, 0.0, 1.0], 32);
    let empty = Scene::default();
    assert!(matches!(
        r.render(&empty, &style, &cam),
        Err(RenderError::EmptyScene)
    ));
    let tri = [[0, 1, 99]];
    let bad = Scene {
        triangles: &tri,
        ..m.scene()
    };
    assert!(matches!(
        r.render(&bad, &style, &cam),
        Err(RenderError::InvalidScene(_))
    ));
    let nan = [[f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let tri = [[0, 1, 2]];
    let bad = Scene {
        positions: &nan,
        triangles: &tri,
        ..Scene::default()
    };
    assert!(matches!(
        r.render(&bad, &style, &cam),
        Err(RenderError::InvalidScene(_))
    ));
    for bad_cam in [
        camera([0.0, 0.0, 0.0], 32),
        camera([f64::INFINITY, 0.0, 1.0], 32),
        Camera {
            projection: Projection::Perspective { fov_y_deg: 0.0 },
            ..cam.clone()
        },
    ] {
        let res = r.render(&m.scene(), &style, &bad_cam);
        assert!(
            matches!(res, Err(RenderError::InvalidCamera(_))),
            "{bad_cam:?}"
        );
    }
    let res = r.render(
        &m.scene(),
        &style,
        &Camera {
            width: 0,
            ..cam.clone()
        },
    );
    assert!(matches!(res, Err(RenderError::InvalidSize { .. })));
    let res = r.render(
        &m.scene(),
        &style,
        &Camera {
            width: 1 << 20,
            ..cam.clone()
        },
    );
    assert!(matches!(res, Err(RenderError::InvalidSize { .. })));
    // A single point: nothing to frame, but nothing breaks either.
    let point = [[0.5, 0.5, 0.5]; 3];
    let degenerate = Scene {
        positions: &point,
        triangles: &tri,
        ..Scene::default()
    };
    assert!(r.render(&degenerate, &style, &cam).is_ok());
    assert!(r.render(&m.scene(), &style, &cam).is_ok());
}

/// A unit square with a valley along the middle, a mountain along a diagonal and a flat
/// line along the other.
struct Pattern {
    uv: Vec<[f64; 2]>,
    triangles: Vec<[u32; 3]>,
    lines: Vec<DiagramLine>,
    outline: Vec<[u32; 2]>,
}

fn pattern() -> Pattern {
    Pattern {
        uv: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        lines: vec![
            DiagramLine {
                a: [0.5, 0.0],
                b: [0.5, 1.0],
                kind: LineKind::Valley,
            },
            DiagramLine {
                a: [0.0, 0.0],
                b: [1.0, 1.0],
                kind: LineKind::Mountain,
            },
            DiagramLine {
                a: [0.0, 1.0],
                b: [0.25, 0.75],
                kind: LineKind::Flat,
            },
        ],
        outline: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
    }
}

impl Pattern {
    fn diagram(&self) -> Diagram<'_> {
        Diagram {
            uv: &self.uv,
            triangles: &self.triangles,
            lines: &self.lines,
            outline: &self.outline,
        }
    }
}

#[test]
fn diagram_has_paper_outline_dashed_valleys_and_dash_dot_mountains() {
    let p = pattern();
    let style = DiagramStyle::default();
    let img = renderer()
        .render_diagram(&p.diagram(), &style, 160, 160)
        .unwrap_or_else(|e| panic!("{e}"));
    dump("diagram", &img);
    let rgb = |c: [u8; 3]| [c[0], c[1], c[2], 255];
    assert_eq!(px(&img, 0, 0), rgb(style.background));
    // Inside a quarter, away from every line: plain paper.
    assert_eq!(px(&img, 110, 40), rgb(style.paper));
    let close = |a: [u8; 4], b: [u8; 3]| (0..3).all(|k| a[k].abs_diff(b[k]) <= 40);
    // Along the valley (the middle column, x from 0.5): dashes, i.e. several runs of
    // valley colour separated by paper.
    let column: Vec<bool> = (20..140)
        .map(|y| (78..=81).any(|x| close(px(&img, x, y), style.valley)))
        .collect();
    let runs = column.windows(2).filter(|w| !w[0] && w[1]).count();
    assert!(column.iter().filter(|&&b| b).count() > 40, "valley pixels");
    assert!(runs >= 4, "valley dashes: {runs}");
    // The diagonal is antialiased: count reddish pixels rather than exact colours.
    let reddish =
        |q: [u8; 4]| i32::from(q[0]) > i32::from(q[1]) + 60 && q[0] > q[2].saturating_add(60);
    let mountain = img.pixels().filter(|q| reddish(q.0)).count();
    let outline = img.pixels().filter(|q| close(q.0, style.outline)).count();
    assert!(mountain > 80, "mountain pixels {mountain}");
    assert!(outline > 300, "outline pixels {outline}");
    // The sheet fills the image but for the margin.
    assert_eq!(px(&img, 40, 6), rgb(style.background));
    assert_eq!(px(&img, 40, 12), rgb(style.paper));
}

#[test]
fn same_input_gives_the_same_bytes() {
    let m = folded(150.0);
    let p = pattern();
    let mut r = renderer();
    let cam = camera(Camera::default().direction, 96);
    let a = r
        .render(&m.scene(), &Style::default(), &cam)
        .unwrap_or_else(|e| panic!("{e}"));
    let d = r
        .render_diagram(&p.diagram(), &DiagramStyle::default(), 96, 96)
        .unwrap_or_else(|e| panic!("{e}"));
    let b = r
        .render(&m.scene(), &Style::default(), &cam)
        .unwrap_or_else(|e| panic!("{e}"));
    let e = r
        .render_diagram(&p.diagram(), &DiagramStyle::default(), 96, 96)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(a.as_raw() == b.as_raw(), "two renders of one scene differ");
    assert!(
        d.as_raw() == e.as_raw(),
        "two renders of one diagram differ"
    );
    let png = |i: &RgbaImage| encode_png(i).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(png(&a), png(&b));
}

/// Compares `img` with `tests/reference/<name>.png`: at most 0.5 % of the pixels may
/// differ by more than 8 in a channel. `SHELLFOLD_BLESS=1` rewrites the reference instead.
fn check_reference(name: &str, img: &RgbaImage) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.png"));
    if std::env::var_os("SHELLFOLD_BLESS").is_some_and(|v| v == "1") {
        save_png(img, &path).unwrap_or_else(|e| panic!("{e}"));
        eprintln!("blessed {}", path.display());
        return;
    }
    let want = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (regenerate with SHELLFOLD_BLESS=1 cargo test -p shellfold-cli --test it render::)",
                path.display()
            )
        })
        .to_rgba8();
    assert_eq!(img.dimensions(), want.dimensions(), "{name}: size");
    let differing = img
        .pixels()
        .zip(want.pixels())
        .filter(|(a, b)| (0..4).any(|k| a.0[k].abs_diff(b.0[k]) > 8))
        .count();
    let total = (img.width() * img.height()) as usize;
    eprintln!("{name}: {differing} of {total} pixels differ by more than 8");
    dump(&format!("{name}-actual"), img);
    assert!(
        differing * 200 <= total,
        "{name}: {differing} of {total} pixels differ from {} by more than 8 (see target/tmp/render-{name}-actual.png)",
        path.display()
    );
}

#[test]
fn folded_sheet_matches_its_reference_image() {
    let m = folded(160.0);
    let img = renderer()
        .render(
            &m.scene(),
            &Style::default(),
            &camera(Camera::default().direction, 128),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    check_reference("folded", &img);
}

/// The floating square of [`floating_square`] over a sheet that also has a flap lying on
/// it, a fifth of the contact darkening's reach above its corner.
fn layers() -> Mesh {
    let mut m = floating_square();
    m.append(&grid(
        4,
        |x, y| [0.35 * x + 0.6, 0.35 * y - 0.6, 0.003],
        None,
    ));
    m
}

#[test]
fn layers_match_their_reference_image() {
    let m = layers();
    let img = renderer()
        .render(
            &m.scene(),
            &Style::default(),
            &camera(Camera::default().direction, 256),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    check_reference("layers", &img);
}

#[test]
fn diagram_matches_its_reference_image() {
    let p = pattern();
    let img = renderer()
        .render_diagram(&p.diagram(), &DiagramStyle::default(), 128, 128)
        .unwrap_or_else(|e| panic!("{e}"));
    check_reference("diagram", &img);
}

#[test]
fn animations_are_written_as_gif_and_apng() {
    use image::AnimationDecoder;
    let m = folded(60.0);
    let mut r = renderer();
    let frames: Vec<RgbaImage> = [0.0, 1.0, 2.0]
        .iter()
        .map(|&a: &f64| {
            let cam = camera([a.cos(), a.sin(), 0.8], 48);
            r.render(&m.scene(), &Style::default(), &cam)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    drop(r);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let gif = dir.join("render-anim.gif");
    write_animation(&frames, 100, &gif).unwrap_or_else(|e| panic!("{e}"));
    let file = std::io::BufReader::new(std::fs::File::open(&gif).unwrap_or_else(|e| panic!("{e}")));
    let dec = image::codecs::gif::GifDecoder::new(file).unwrap_or_else(|e| panic!("{e}"));
    let n = dec.into_frames().count();
    assert_eq!(n, 3, "gif frames");

    let apng = dir.join("render-anim.png");
    write_animation(&frames, 100, &apng).unwrap_or_else(|e| panic!("{e}"));
    let file =
        std::io::BufReader::new(std::fs::File::open(&apng).unwrap_or_else(|e| panic!("{e}")));
    let dec = image::codecs::png::PngDecoder::new(file).unwrap_or_else(|e| panic!("{e}"));
    let decoded: Vec<_> = dec
        .apng()
        .unwrap_or_else(|e| panic!("{e}"))
        .into_frames()
        .collect::<Result<_, _>>()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(decoded.len(), 3, "apng frames");
    assert!(
        decoded[1].buffer().as_raw() == frames[1].as_raw(),
        "apng frame 1 is lossless"
    );

    assert!(write_animation(&[], 100, &gif).is_err());
    assert!(write_animation(&frames, 100, &dir.join("render-anim.bmp")).is_err());
}

/// A `width`×`height` texture of `format` made on the renderer's device, as a window's
/// surface texture would be.
fn texture(
    r: &Renderer,
    format: wgpu::TextureFormat,
    (width, height): (u32, u32),
) -> wgpu::Texture {
    r.device().create_texture(&wgpu::TextureDescriptor {
        label: Some("test target"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Copies `texture` (8-bit RGBA or BGRA) back from the device as an RGBA image.
fn read_texture(r: &Renderer, texture: &wgpu::Texture) -> RgbaImage {
    let (width, height) = (texture.width(), texture.height());
    let row = (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = r.device().create_buffer(&wgpu::BufferDescriptor {
        label: Some("test readback"),
        size: u64::from(row * height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = r.device().create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: Some(height),
            },
        },
        texture.size(),
    );
    let index = r.queue().submit([encoder.finish()]);
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, |m| m.unwrap());
    r.device()
        .poll(wgpu::PollType::Wait {
            submission_index: Some(index),
            timeout: None,
        })
        .unwrap();
    let data = buffer.slice(..).get_mapped_range().unwrap();
    let bgra = texture.format() == wgpu::TextureFormat::Bgra8Unorm;
    let mut pixels = Vec::new();
    for line in data.chunks(row as usize).take(height as usize) {
        for p in line[..4 * width as usize].chunks(4) {
            pixels.extend(if bgra {
                [p[2], p[1], p[0], p[3]]
            } else {
                [p[0], p[1], p[2], p[3]]
            });
        }
    }
    RgbaImage::from_raw(width, height, pixels).unwrap()
}

#[test]
fn drawing_into_a_texture_gives_the_pixels_of_the_image() {
    let m = folded(150.0);
    let p = pattern();
    let size = (100, 70);
    let cam = Camera {
        width: size.0,
        height: size.1,
        ..camera(Camera::default().direction, 1)
    };
    let mut r = renderer();
    let image = r
        .render(&m.scene(), &Style::default(), &cam)
        .unwrap_or_else(|e| panic!("{e}"));
    let diagram = r
        .render_diagram(&p.diagram(), &DiagramStyle::default(), size.0, size.1)
        .unwrap_or_else(|e| panic!("{e}"));
    for format in [
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureFormat::Bgra8Unorm,
    ] {
        let t = texture(&r, format, size);
        let view = t.create_view(&Default::default());
        let target = ViewTarget {
            view: &view,
            format,
            width: size.0,
            height: size.1,
        };
        // The target's size wins over the camera's.
        let small = Camera {
            width: 16,
            height: 16,
            ..cam.clone()
        };
        r.render_to(&m.scene(), &Style::default(), &small, &target)
            .unwrap_or_else(|e| panic!("{format:?}: {e}"));
        let got = read_texture(&r, &t);
        dump(&format!("texture-{format:?}"), &got);
        assert!(
            got.as_raw() == image.as_raw(),
            "{format:?}: the scene differs"
        );
        r.render_diagram_to(&p.diagram(), &DiagramStyle::default(), &target)
            .unwrap_or_else(|e| panic!("{format:?}: {e}"));
        let got = read_texture(&r, &t);
        assert!(
            got.as_raw() == diagram.as_raw(),
            "{format:?}: the diagram differs"
        );
    }
    // Images are unchanged by the textures drawn meanwhile.
    let again = r
        .render(&m.scene(), &Style::default(), &cam)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(again.as_raw() == image.as_raw());
    // An sRGB target would encode the colours twice: refused, naming the format to use.
    let srgb = wgpu::TextureFormat::Bgra8UnormSrgb;
    let t = texture(&r, srgb, size);
    let view = t.create_view(&Default::default());
    let target = ViewTarget {
        view: &view,
        format: srgb,
        width: size.0,
        height: size.1,
    };
    match r.render_to(&m.scene(), &Style::default(), &cam, &target) {
        Err(e @ RenderError::InvalidTarget(_)) => {
            assert!(e.to_string().contains("Bgra8Unorm"), "{e}");
        }
        other => panic!("expected InvalidTarget, got {other:?}"),
    }
}

#[test]
fn a_renderer_on_a_callers_device_draws_the_same_image() {
    let m = folded(150.0);
    let cam = camera(Camera::default().direction, 64);
    let (adapter, want) = {
        let mut r = renderer();
        let img = r
            .render(&m.scene(), &Style::default(), &cam)
            .unwrap_or_else(|e| panic!("{e}"));
        (r.adapter().clone(), img)
    };
    // As a window would: the caller opens the device (here on the same adapter).
    let (device, queue) =
        pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))
            .unwrap_or_else(|e| panic!("{e}"));
    let mut own = Renderer::from_device(adapter, device, queue).unwrap_or_else(|e| panic!("{e}"));
    let got = own
        .render(&m.scene(), &Style::default(), &cam)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        got.as_raw() == want.as_raw(),
        "the caller's device draws otherwise"
    );
}

/// A 2×2 sheet over [-1, 1]² at z = 0 and, floating half a unit above its middle, a small
/// square over [-0.3, 0.3]², both front up.
fn floating_square() -> Mesh {
    let mut m = grid(8, |x, y| [x, y, 0.0], None);
    m.append(&grid(2, |x, y| [0.3 * x, 0.3 * y, 0.5], None));
    m
}

#[test]
fn a_square_floating_above_a_sheet_shadows_it() {
    let m = floating_square();
    // Straight down, orthographic: view space is model space, and the key light comes
    // from (-0.3, 0.4, 0.87), so the shadow falls 0.5 · (0.34, -0.46) from the square:
    // over [-0.13, 0.47] × [-0.53, 0.07], partly beside the square, seen from above.
    let cam = Camera {
        up: [0.0, 1.0, 0.0],
        projection: Projection::Orthographic,
        ..camera([0.0, 0.0, 1.0], 128)
    };
    // The bounding sphere (radius 1.44 around z = 0.25) fills 95 % of the half image.
    let to_px = |x: f64, y: f64| {
        let scale = 64.0 * 0.95 / (1.0f64 + 1.0 + 0.0625).sqrt();
        ((64.0 + x * scale) as u32, (64.0 - y * scale) as u32)
    };
    let mut r = renderer();
    let mut draw = |shadows: bool| {
        let style = Style {
            shadows,
            ..test_style()
        };
        let img = r
            .render(&m.scene(), &style, &cam)
            .unwrap_or_else(|e| panic!("{e}"));
        dump(if shadows { "shadow-on" } else { "shadow-off" }, &img);
        img
    };
    let (on, off) = (draw(true), draw(false));
    let at = |img: &RgbaImage, (x, y): (f64, f64)| {
        let (i, j) = to_px(x, y);
        px(img, i, j)
    };
    for shaded in [(0.39, -0.2), (0.1, -0.45), (0.0, -0.4)] {
        let (a, b) = (luma(at(&on, shaded)), luma(at(&off, shaded)));
        eprintln!("shadow at {shaded:?}: {a} with shadows, {b} without");
        assert!(a + 60 < b, "{shaded:?}: {a} with shadows vs {b}");
        // Darker paper, still the front's colour.
        assert!(is_front(at(&on, shaded)), "{shaded:?}");
    }
    // Lit paper, on the sheet and on the square, is as bright either way.
    for lit in [
        (-0.6, 0.6),
        (0.7, -0.2),
        (0.2, -0.8),
        (0.0, 0.0),
        (-0.5, -0.5),
    ] {
        let (a, b) = (luma(at(&on, lit)), luma(at(&off, lit)));
        assert!((a - b).abs() <= 3, "{lit:?}: {a} with shadows vs {b}");
    }
}
