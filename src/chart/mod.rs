//! Charts as SVG and PNG with plotters. Text is laid out with the embedded
//! DejaVu Sans font (`assets/fonts`, ab_glyph; no system fonts).
//!
//! A chart is plain data ([`Figure`]: panels of line series, reference
//! lines and shaded bands) rendered by one function, so every chart of the
//! engine looks the same and the data stays testable.

use crate::error::{Error, Result};
use crate::output::write_atomic;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

pub mod design;
pub mod figures;
pub mod motion_trace;
pub mod orders;
pub mod runout;
pub mod tolerance;
pub mod uncertainty;
pub mod winder_sweep;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The font is compiled in and known to parse (tested).
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, FONT);
    });
}

/// One line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; empty: the series is not in the legend.
    pub label: String,
    /// (x, y) in data coordinates, in drawing order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
    /// Drawn dashed instead of solid.
    pub dashed: bool,
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Position in data coordinates: the y of a horizontal line, the x of a vertical one.
    pub at: f64,
    /// Legend entry of a horizontal line, or the text at the top of a vertical one; empty: none
    /// (an unlabelled horizontal line shares the style of the labelled one before it).
    pub label: String,
}

/// A rectangle of a map (e.g. one grid cell of a contour chart), coloured
/// by its value on the panel's [`ColorScale`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Its x extent (from, to) in data coordinates.
    pub x: (f64, f64),
    /// Its y extent (from, to) in data coordinates.
    pub y: (f64, f64),
    /// Its value on the colour scale (NaN: no value, drawn grey).
    pub value: f64,
}

/// The colour scale of a map's cells, drawn as a colour bar right of the
/// plot: diverging at a pivot (e.g. a threshold), blue below it, white at
/// it, red above, with a step to 30 % colour just off the pivot and then
/// linear to full colour at the range's ends; values beyond the range take
/// its end colours.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorScale {
    /// The bar's axis name, e.g. "worst case [mm]".
    pub label: String,
    /// The values of full blue and full red (lo ≤ pivot ≤ hi).
    pub range: (f64, f64),
    /// The white value, marked by a black line across the bar.
    pub pivot: f64,
    /// Legend entry of the grey cells without a value (None: no entry).
    pub missing_label: Option<String>,
}

/// The share of full colour a value just beyond a colour scale's pivot
/// takes (the step at the pivot).
const STEP: f64 = 0.3;

impl ColorScale {
    /// The colour of `value`.
    pub fn color(&self, value: f64) -> RGBColor {
        if !value.is_finite() {
            return RGBColor(170, 170, 170);
        }
        let (lo, hi) = self.range;
        let (f, full) = if value >= self.pivot {
            (
                (value - self.pivot) / (hi - self.pivot).max(1e-300),
                (178.0, 24.0, 43.0),
            )
        } else {
            (
                (self.pivot - value) / (self.pivot - lo).max(1e-300),
                (33.0, 102.0, 172.0),
            )
        };
        // A step off white at the pivot: a cell just past the threshold is
        // already clearly blue or red, so the pass/fail boundary shows.
        let f = f.clamp(0.0, 1.0);
        let f = if f > 0.0 { STEP + (1.0 - STEP) * f } else { 0.0 };
        let mix = |c: f64| (255.0 - (255.0 - c) * f).round() as u8;
        RGBColor(mix(full.0), mix(full.1), mix(full.2))
    }
}

/// The shape of a point marker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkerShape {
    /// A hollow black circle.
    Circle,
    /// A filled black triangle.
    Triangle,
    /// A small grey dot.
    Dot,
}

/// A point marked on a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where, in data coordinates.
    pub at: (f64, f64),
    /// Its shape.
    pub shape: MarkerShape,
    /// Legend entry; empty: not in the legend.
    pub label: String,
}

/// A shaded area between two curves on the same x values (e.g. a 5–95 %
/// percentile band).
#[derive(Debug, Clone, PartialEq)]
pub struct Area {
    /// Legend entry; empty: the area is not in the legend.
    pub label: String,
    /// The lower curve, (x, y) in data coordinates.
    pub lower: Vec<(f64, f64)>,
    /// The upper curve, at the same x values.
    pub upper: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
}

/// A filled bar (a rectangle in data coordinates), e.g. of a tornado chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// Its x extent (from, to) in data coordinates.
    pub x: (f64, f64),
    /// Its y extent (from, to) in data coordinates.
    pub y: (f64, f64),
    /// Index into the palette.
    pub color: usize,
}

/// One plot area.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Caption above the plot (a long one gets a smaller font).
    pub title: String,
    /// Description of the x axis.
    pub x_label: String,
    /// Description of the y axis.
    pub y_label: String,
    /// The lines, drawn over everything else in this order.
    pub series: Vec<Series>,
    /// Horizontal reference lines (e.g. a threshold), dashed, each labelled one in its own style;
    /// one far outside the data stays off the y axis and its legend entry says so.
    pub hlines: Vec<RefLine>,
    /// Vertical reference lines, grey and dashed, each with its label at the top.
    pub vlines: Vec<RefLine>,
    /// A shaded x interval with its label (e.g. the operating load range).
    pub x_band: Option<(f64, f64, String)>,
    /// Fixed y range; None: from the data.
    pub y_range: Option<(f64, f64)>,
    /// Map cells drawn under everything else, coloured by `color_scale`.
    pub cells: Vec<Cell>,
    /// The colour scale of the cells and its colour bar (None: no cells).
    pub color_scale: Option<ColorScale>,
    /// Point markers, drawn over the lines.
    pub markers: Vec<Marker>,
    /// Shaded areas between two curves, drawn under the lines.
    pub areas: Vec<Area>,
    /// Filled bars, drawn under the lines.
    pub bars: Vec<Bar>,
    /// Legend entries of the bars: (palette index, label).
    pub bar_legend: Vec<(usize, String)>,
    /// Text at data coordinates (its top-left corner).
    pub notes: Vec<(f64, f64, String)>,
    /// No numbers on the y axis (a category axis named by `notes`).
    pub hide_y_ticks: bool,
    /// A category axis: names written left of the y axis at these y values
    /// (no numeric y ticks then).
    pub y_categories: Vec<(f64, String)>,
}

/// Panels stacked vertically.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The panels, top to bottom, each an equal share of the height.
    pub panels: Vec<Panel>,
    /// Width of the image [px].
    pub width: u32,
    /// Height of the whole image [px].
    pub height: u32,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The series colour of near-black ink (e.g. a threshold contour), beside
/// the palette's indices.
pub const INK: usize = usize::MAX;

fn color(i: usize) -> RGBColor {
    if i == INK {
        RGBColor(25, 25, 25)
    } else {
        PALETTE[i % PALETTE.len()]
    }
}

fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + hi.abs()) {
        return (lo - 0.5 - 0.05 * lo.abs(), hi + 0.5 + 0.05 * hi.abs());
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

type DrawResult<T> = std::result::Result<T, Box<dyn std::error::Error>>;

mod panel;
pub use panel::tick_label;

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (area, p) in areas.iter().zip(&fig.panels) {
        panel::draw_panel(area, p)?;
    }
    root.present()?;
    Ok(())
}

/// The figure as SVG text.
pub fn svg(fig: &Figure) -> Result<String> {
    register_font();
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, (fig.width, fig.height)).into_drawing_area(),
        fig,
    )
    .map_err(|e| Error::Chart {
        name: "drawing".into(),
        reason: e.to_string(),
    })?;
    Ok(out)
}

/// The figure as PNG bytes.
pub fn png(fig: &Figure) -> Result<Vec<u8>> {
    register_font();
    let (w, h) = (fig.width, fig.height);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), fig).map_err(|e| Error::Chart {
        name: "drawing".into(),
        reason: e.to_string(),
    })?;
    encode_png(&rgb, w, h)
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| Error::Chart {
            name: "PNG encoding".into(),
            reason: e.to_string(),
        })?;
    Ok(out)
}

/// Write `<stem>.svg` and `<stem>.png` into `dir`, each whole (temp + rename).
pub fn write(fig: &Figure, dir: &Path, stem: &str) -> Result<()> {
    let named = |e: Error| match e {
        Error::Chart { name, reason } => Error::Chart {
            name: format!("{stem} ({name})"),
            reason,
        },
        other => other,
    };
    write_atomic(&dir.join(format!("{stem}.svg")), svg(fig).map_err(named)?.as_bytes())?;
    write_atomic(&dir.join(format!("{stem}.png")), &png(fig).map_err(named)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_parses() {
        assert!(plotters::style::register_font("hoist-test", FontStyle::Normal, FONT).is_ok());
    }

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick_label(5000.0, 30000.0), "5000");
        assert_eq!(tick_label(-0.0, 10.0), "0");
        assert_eq!(tick_label(1.2e-17, 10.0), "0");
        assert_eq!(tick_label(0.1 + 0.2, 1.0), "0.3");
        assert_eq!(tick_label(-2.5, 10.0), "-2.5");
    }

    /// The SVG parses, and every legend entry lies under the data of its
    /// own panel and above the next panel: a legend never covers data,
    /// however many series it names.
    #[test]
    fn legends_never_cover_the_data() {
        let panel = |n: usize, tag: &str| Panel {
            title: format!("panel {tag}"),
            series: (0..n)
                .map(|i| Series {
                    label: format!("{tag} series {i}"),
                    // Each series spans the whole x range and y range, so
                    // any legend inside the plot would overlap one of them.
                    points: (0..=50)
                        .map(|k| (k as f64, ((k + i) % 7) as f64 * 10.0 - 30.0))
                        .collect(),
                    color: i,
                    dashed: i % 2 == 1,
                })
                .collect(),
            hlines: vec![RefLine {
                at: 25.0,
                label: format!("{tag} threshold"),
            }],
            ..Panel::default()
        };
        let fig = Figure {
            panels: vec![panel(9, "upper"), panel(3, "lower")],
            width: 800,
            height: 900,
        };
        let text = svg(&fig).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let num = |n: &roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
        // Data lines: polylines of more than two points (legend samples and
        // reference lines have two).
        let data_y = |colour: RGBColor| -> (f64, f64) {
            let hex = format!("#{:02X}{:02X}{:02X}", colour.0, colour.1, colour.2);
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline"))
                .filter(|n| n.attribute("stroke").is_some_and(|s| s.eq_ignore_ascii_case(&hex)))
                .filter_map(|n| n.attribute("points"))
                .filter(|p| p.split_whitespace().count() > 2)
                .flat_map(|p| {
                    p.split_whitespace()
                        .filter_map(|xy| xy.split(',').nth(1)?.parse::<f64>().ok())
                        .collect::<Vec<_>>()
                })
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)))
        };
        let legend_y = |label: &str| -> f64 {
            doc.descendants()
                .filter(|n| n.has_tag_name("text"))
                .find(|n| n.text().is_some_and(|t| t.trim() == label))
                .and_then(|n| num(&n, "y"))
                .unwrap_or_else(|| panic!("no legend entry {label}"))
        };
        // Palette colours 0..9 are shared by the two panels' series 0..3:
        // take the upper panel's bottom from its own colours 3..8.
        let upper_bottom = (3..8).map(|i| data_y(color(i)).1).fold(f64::NEG_INFINITY, f64::max);
        let lower_top = 450.0;
        assert!(
            upper_bottom > 100.0 && upper_bottom < lower_top,
            "upper data end {upper_bottom}"
        );
        for i in 0..9 {
            let y = legend_y(&format!("upper series {i}"));
            assert!(
                y > upper_bottom && y < lower_top,
                "upper legend {i} at y = {y}, data down to {upper_bottom}"
            );
        }
        let y = legend_y("upper threshold");
        assert!(y > upper_bottom && y < lower_top, "threshold legend at {y}");
        // The lower panel's own data (colours 0..2 also drawn above) ends
        // above its legend.
        let (_, lower_bottom) = data_y(color(0));
        assert!(lower_bottom > lower_top, "lower data end {lower_bottom}");
        for label in ["lower series 0", "lower series 2", "lower threshold"] {
            let y = legend_y(label);
            assert!(
                y > lower_bottom && y <= 900.0,
                "{label} at y = {y}, data down to {lower_bottom}"
            );
        }
    }

    #[test]
    fn flat_data_gets_a_usable_range() {
        let (a, b) = range_of([2.0, 2.0].into_iter());
        assert!(a < 2.0 && b > 2.0);
        assert_eq!(range_of(std::iter::empty()), (0.0, 1.0));
    }
}
