//! The `[view]` section of a fold script: how images of a run look (colours, camera, image
//! size, creases). Shell-core keeps the section as written ([`ViewTable`]); this module
//! reads and checks it and turns it into the renderer's [`Style`] and [`Camera`].

use serde::Deserialize;
use shell_core::script::ViewTable;

use crate::render::{Camera, Projection, Style};

/// `[view]`: the look of rendered images. Every key is optional; unknown keys are errors.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewSpec {
    /// Colour of the paper's front (the side facing +z before folding), `"#rrggbb"`.
    pub front: Option<Rgb>,
    /// Colour of the paper's back, `"#rrggbb"`.
    pub back: Option<Rgb>,
    /// Direction from the model towards the camera. Default a three-quarter view.
    pub direction: Option<[f64; 3]>,
    /// The direction that points up in the image. Default +z (+y when looking along z).
    pub up: Option<[f64; 3]>,
    /// Orthographic instead of perspective projection. Default false.
    #[serde(default)]
    pub orthographic: bool,
    /// Image size in pixels, `[width, height]`, 16 to 8192 each way. Default `[1024, 1024]`.
    pub size: Option<[u32; 2]>,
    /// Draw creases as lines (mountain and valley in different colours). Default true.
    #[serde(default = "default_true")]
    pub creases: bool,
}

fn default_true() -> bool {
    true
}

impl Default for ViewSpec {
    fn default() -> Self {
        ViewSpec {
            front: None,
            back: None,
            direction: None,
            up: None,
            orthographic: false,
            size: None,
            creases: true,
        }
    }
}

/// An RGB colour written `"#rrggbb"`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Rgb(pub [u8; 3]);

impl std::str::FromStr for Rgb {
    type Err = String;
    fn from_str(s: &str) -> Result<Rgb, String> {
        let hex = s
            .strip_prefix('#')
            .filter(|h| h.len() == 6 && h.chars().all(|c| c.is_ascii_hexdigit()))
            .ok_or_else(|| format!("colour \"{s}\" is not of the form \"#rrggbb\""))?;
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|e| e.to_string());
        Ok(Rgb([byte(0)?, byte(2)?, byte(4)?]))
    }
}

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Rgb, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

impl ViewSpec {
    /// Reads and checks a `[view]` section: known keys of the right types, non-zero
    /// directions, sizes of 16 to 8192 pixels.
    ///
    /// # Errors
    /// What is wrong, without the place (see [`read_view`]).
    pub fn from_table(table: &ViewTable) -> Result<ViewSpec, String> {
        let view: ViewSpec = serde_json::from_value(serde_json::Value::Object(table.clone()))
            .map_err(|e| e.to_string())?;
        view.check()?;
        Ok(view)
    }

    fn check(&self) -> Result<(), String> {
        for (key, d) in [("direction", self.direction), ("up", self.up)] {
            if let Some(d) = d {
                let n2: f64 = d.iter().map(|c| c * c).sum();
                if !(n2.is_finite() && n2 > 0.0) {
                    return Err(format!("{key} {d:?} must be a non-zero vector"));
                }
            }
        }
        if let Some([w, h]) = self.size {
            if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
                return Err(format!(
                    "size [{w}, {h}] must be between 16 and 8192 pixels each way"
                ));
            }
        }
        Ok(())
    }

    /// The camera this view asks for (defaults where it is silent).
    pub fn camera(&self) -> Camera {
        let d = Camera::default();
        Camera {
            direction: self.direction.unwrap_or(d.direction),
            up: self.up.unwrap_or(d.up),
            projection: if self.orthographic {
                Projection::Orthographic
            } else {
                d.projection
            },
            width: self.size.map_or(d.width, |s| s[0]),
            height: self.size.map_or(d.height, |s| s[1]),
            ..d
        }
    }

    /// The style this view asks for.
    pub fn style(&self) -> Style {
        let d = Style::default();
        Style {
            front: self.front.map_or(d.front, |c| c.0),
            back: self.back.map_or(d.back, |c| c.0),
            creases: self.creases,
            ..d
        }
    }
}

/// Reads and checks the `[view]` of a script whose text is `text`, read from `file`
/// (TOML, or JSON when `json`).
///
/// # Errors
/// `file:line: view: …` with the line of `[view]` in TOML, `file: view: …` in JSON.
pub fn read_view(
    table: &ViewTable,
    text: &str,
    file: &str,
    json: bool,
) -> Result<ViewSpec, String> {
    ViewSpec::from_table(table).map_err(|m| match view_line(text).filter(|_| !json) {
        Some(line) => format!("{file}:{line}: view: {m}"),
        None => format!("{file}: view: {m}"),
    })
}

/// The 1-based line of a TOML script's `[view]` header, or of a `view = { … }` key.
fn view_line(text: &str) -> Option<usize> {
    text.lines().position(is_view_line).map(|i| i + 1)
}

fn is_view_line(line: &str) -> bool {
    let t = line.trim();
    let header = t
        .strip_prefix('[')
        .and_then(|r| r.split_once(']'))
        .is_some_and(|(key, _)| key.trim() == "view");
    let key = t
        .strip_prefix("view")
        .is_some_and(|r| r.trim_start().starts_with('='));
    header || key
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(json: &str) -> ViewTable {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn a_view_reads_its_colours_camera_and_size() {
        let v = ViewSpec::from_table(&table(
            r##"{"front": "#2060c0", "size": [200, 120], "orthographic": true, "creases": false}"##,
        ))
        .unwrap();
        assert_eq!(v.style().front, [0x20, 0x60, 0xc0]);
        assert_eq!(v.style().back, Style::default().back);
        assert!(!v.style().creases);
        let c = v.camera();
        assert_eq!((c.width, c.height), (200, 120));
        assert_eq!(c.projection, Projection::Orthographic);
        assert_eq!(
            ViewSpec::from_table(&ViewTable::new()).unwrap(),
            ViewSpec::default()
        );
    }

    #[test]
    fn bad_views_say_what_is_wrong_and_where() {
        let text = "[paper]\nwidth = 0.1\nheight = 0.1\n\n[ view ]\nfront = \"red\"\n";
        let cases = [
            (r#"{"front": "red"}"#, "\"#rrggbb\""),
            (r#"{"colour": "red"}"#, "unknown field `colour`"),
            (r#"{"size": [8, 8]}"#, "size [8, 8]"),
            (r#"{"size": [100]}"#, "array"),
            (r#"{"direction": [0, 0, 0]}"#, "non-zero vector"),
            (r#"{"up": [0.0, 0.0, 0.0]}"#, "up"),
            (r#"{"orthographic": "yes"}"#, "boolean"),
        ];
        for (json, needle) in cases {
            let e = read_view(&table(json), text, "s.toml", false).unwrap_err();
            assert!(
                e.starts_with("s.toml:5: view: ") && e.contains(needle),
                "{json}: {e}"
            );
            let e = read_view(&table(json), json, "s.json", true).unwrap_err();
            assert!(
                e.starts_with("s.json: view: ") && e.contains(needle),
                "{json}: {e}"
            );
        }
        let inline = "# look\nview = { size = [8, 8] }\n[paper]\nwidth = 0.1\nheight = 0.1\n";
        assert_eq!(view_line(inline), Some(2));
        assert_eq!(view_line("[paper]\n[[view]]\nviewer = 1\n"), None);
    }
}
