//! What the benches that draw charts share: the font and PNG output. Included by their bench
//! targets (`#[path = ".../bench/chart_files.rs"] mod chart_files;`).

/// Registers DejaVu Sans (or the TrueType file named by `SPEED_ACCURACY_FONT`) as plotters'
/// "sans-serif"; `None` when there is no such file, and the charts are skipped.
pub fn load_font() -> Option<()> {
    let path = std::env::var("SPEED_ACCURACY_FONT")
        .unwrap_or_else(|_| "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf".into());
    let bytes: &'static [u8] = Box::leak(std::fs::read(path).ok()?.into_boxed_slice());
    plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes).ok()
}

/// Writes an 8-bit RGB buffer of `w × h` pixels as a PNG, creating its folder.
pub fn write_png(path: &std::path::Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut out = enc.write_header().map_err(|e| e.to_string())?;
    out.write_image_data(rgb).map_err(|e| e.to_string())
}

/// The positive finite values' range widened by 1.5 each way for a log axis, or `empty`.
#[allow(dead_code)] // not every bench that includes this file draws a log axis
pub fn log_range(v: impl Iterator<Item = f64>, empty: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    if lo.is_finite() {
        (lo / 1.5, hi * 1.5)
    } else {
        empty
    }
}
