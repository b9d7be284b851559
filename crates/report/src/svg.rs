//! A small SVG writer for drawings in world coordinates (maps, footprints): rectangles,
//! circles, capsules, polylines and text placed in metres, drawn as a string (files are
//! written only through [`crate::write_files`]). Numbers are written to 0.01 px, so a
//! drawing is the same text on every run.
//!
//! ```
//! use shapeplan_report::svg::{Stroke, Svg};
//! let mut s = Svg::new([[0.0, 0.0], [4.0, 2.0]], 400.0, 20.0);
//! s.rect([1.0, 0.5], [2.0, 1.5], "#555555", None);
//! s.polyline(&[[0.0, 0.0], [4.0, 2.0]], &Stroke::solid("#1f77b4", 2.0));
//! let text = s.finish();
//! assert!(text.starts_with("<svg") && text.ends_with("</svg>\n"));
//! assert!(text.contains("<rect x=\"120.00\" y=\"70.00\" width=\"100.00\" height=\"100.00\""));
//! ```

use std::fmt::Write as _;

/// How a line is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// Colour (`#rrggbb`).
    pub colour: String,
    /// Width, px.
    pub width: f64,
    /// Dash and gap lengths, px (none: solid).
    pub dash: Option<[f64; 2]>,
    /// Opacity, 0–1.
    pub opacity: f64,
}

impl Stroke {
    /// A solid, opaque line.
    pub fn solid(colour: &str, width: f64) -> Self {
        Self {
            colour: colour.into(),
            width,
            dash: None,
            opacity: 1.0,
        }
    }

    /// A dashed, opaque line.
    pub fn dashed(colour: &str, width: f64, dash: [f64; 2]) -> Self {
        Self {
            dash: Some(dash),
            ..Self::solid(colour, width)
        }
    }

    fn attributes(&self) -> String {
        let mut a = format!(
            "stroke=\"{}\" stroke-width=\"{:.2}\"",
            self.colour, self.width
        );
        if let Some([d, g]) = self.dash {
            let _ = write!(a, " stroke-dasharray=\"{d:.2} {g:.2}\"");
        }
        if self.opacity < 1.0 {
            let _ = write!(a, " stroke-opacity=\"{:.3}\"", self.opacity);
        }
        a
    }
}

/// A drawing of the world rectangle `bounds` (m), `scale` px per m, with a margin of `pad` px
/// on every side, and room below it for text lines ([`Svg::caption`]). World `y` points up.
#[derive(Clone, Debug)]
pub struct Svg {
    lo: [f64; 2],
    hi: [f64; 2],
    scale: f64,
    pad: f64,
    body: String,
    captions: Vec<(String, f64)>,
}

/// Escapes text for SVG.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Svg {
    /// A drawing of `bounds` (lower-left, upper-right corners, m) `width` px wide inside the
    /// margin `pad` px.
    pub fn new(bounds: [[f64; 2]; 2], width: f64, pad: f64) -> Self {
        let [lo, hi] = bounds;
        let span = (hi[0] - lo[0]).max(1e-9);
        Self {
            lo,
            hi,
            scale: width / span,
            pad,
            body: String::new(),
            captions: Vec::new(),
        }
    }

    /// Pixels per metre.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The pixel position of the world point `p`.
    pub fn px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.pad + (p[0] - self.lo[0]) * self.scale,
            self.pad + (self.hi[1] - p[1]) * self.scale,
        ]
    }

    /// A rectangle between the world corners `min` and `max`, filled with `fill`, outlined
    /// by `stroke` if given.
    pub fn rect(&mut self, min: [f64; 2], max: [f64; 2], fill: &str, stroke: Option<&Stroke>) {
        let [x0, y1] = self.px(min);
        let [x1, y0] = self.px(max);
        let _ = write!(
            self.body,
            "<rect x=\"{x0:.2}\" y=\"{y0:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\"",
            x1 - x0,
            y1 - y0
        );
        if let Some(s) = stroke {
            let _ = write!(self.body, " {}", s.attributes());
        }
        self.body.push_str("/>\n");
    }

    /// A disc of world radius `r` (m) about `c`, filled with `fill` at `opacity`, outlined by
    /// `stroke` if given.
    pub fn circle(
        &mut self,
        c: [f64; 2],
        r: f64,
        fill: &str,
        opacity: f64,
        stroke: Option<&Stroke>,
    ) {
        let [x, y] = self.px(c);
        let _ = write!(
            self.body,
            "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{:.2}\" fill=\"{fill}\" fill-opacity=\"{opacity:.3}\"",
            r * self.scale
        );
        if let Some(s) = stroke {
            let _ = write!(self.body, " {}", s.attributes());
        }
        self.body.push_str("/>\n");
    }

    /// The points within world distance `r` (m) of the segment `a b`: a line of width `2 r`
    /// with round caps, in `colour` at `opacity` (a disc when `a = b`).
    pub fn capsule(&mut self, a: [f64; 2], b: [f64; 2], r: f64, colour: &str, opacity: f64) {
        if (a[0] - b[0]).hypot(a[1] - b[1]) * self.scale < 0.005 {
            self.circle(a, r, colour, opacity, None);
            return;
        }
        let ([x0, y0], [x1, y1]) = (self.px(a), self.px(b));
        let _ = writeln!(
            self.body,
            "<line x1=\"{x0:.2}\" y1=\"{y0:.2}\" x2=\"{x1:.2}\" y2=\"{y1:.2}\" stroke=\"{colour}\" \
             stroke-width=\"{:.2}\" stroke-linecap=\"round\" stroke-opacity=\"{opacity:.3}\"/>",
            2.0 * r * self.scale
        );
    }

    /// A polyline through the world points `points`.
    pub fn polyline(&mut self, points: &[[f64; 2]], stroke: &Stroke) {
        let mut pts = String::new();
        for (k, p) in points.iter().enumerate() {
            let [x, y] = self.px(*p);
            if k > 0 {
                pts.push(' ');
            }
            let _ = write!(pts, "{x:.2},{y:.2}");
        }
        let _ = writeln!(
            self.body,
            "<polyline points=\"{pts}\" fill=\"none\" stroke-linejoin=\"round\" {}/>",
            stroke.attributes()
        );
    }

    /// Text at the world point `p`, `size` px, in `colour`.
    pub fn text(&mut self, p: [f64; 2], text: &str, size: f64, colour: &str) {
        let [x, y] = self.px(p);
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.2}\" y=\"{y:.2}\" font-size=\"{size:.1}\" fill=\"{colour}\">{}</text>",
            escape(text)
        );
    }

    /// A line of text below the drawing, `size` px.
    pub fn caption(&mut self, text: &str, size: f64) {
        self.captions.push((text.to_string(), size));
    }

    /// The SVG document.
    pub fn finish(self) -> String {
        let w = (self.hi[0] - self.lo[0]) * self.scale + 2.0 * self.pad;
        let h_map = (self.hi[1] - self.lo[1]) * self.scale + 2.0 * self.pad;
        let h = h_map + self.captions.iter().map(|(_, s)| s * 1.4).sum::<f64>();
        let mut out = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" \
             viewBox=\"0 0 {w:.2} {h:.2}\" font-family=\"sans-serif\">\n\
             <rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
        );
        out.push_str(&self.body);
        let mut y = h_map;
        for (text, size) in &self.captions {
            y += size * 1.4;
            let _ = writeln!(
                out,
                "<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"{size:.1}\" fill=\"#333333\">{}</text>",
                self.pad,
                y - size * 0.3,
                escape(text)
            );
        }
        out.push_str("</svg>\n");
        out
    }
}
