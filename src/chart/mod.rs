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

pub mod figures;
pub mod uncertainty;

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
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
    pub dashed: bool,
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    pub at: f64,
    pub label: String,
}

/// A shaded rectangle of a map (e.g. one grid cell of a contour chart).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// 0 (white) … 1 (full colour).
    pub shade: f64,
}

/// A shaded area between two curves on the same x values (e.g. a 5–95 %
/// percentile band).
#[derive(Debug, Clone, PartialEq)]
pub struct Area {
    pub label: String,
    pub lower: Vec<(f64, f64)>,
    pub upper: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
}

/// A filled bar (a rectangle in data coordinates), e.g. of a tornado chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Index into the palette.
    pub color: usize,
}

/// One plot area.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub hlines: Vec<RefLine>,
    pub vlines: Vec<RefLine>,
    /// A shaded x interval with its label (e.g. the operating load range).
    pub x_band: Option<(f64, f64, String)>,
    /// Fixed y range; None: from the data.
    pub y_range: Option<(f64, f64)>,
    /// Shaded map cells drawn under everything else.
    pub cells: Vec<Cell>,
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
}

/// Panels stacked vertically.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub panels: Vec<Panel>,
    pub width: u32,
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

fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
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

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range_of(
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.0))
            .chain(p.vlines.iter().map(|l| l.at))
            .chain(p.cells.iter().flat_map(|c| [c.x.0, c.x.1]))
            .chain(p.areas.iter().flat_map(|a| a.lower.iter().chain(&a.upper).map(|q| q.0)))
            .chain(p.bars.iter().flat_map(|b| [b.x.0, b.x.1]))
            .chain(p.notes.iter().map(|n| n.0)),
    );
    let (y0, y1) = p.y_range.unwrap_or_else(|| {
        range_of(
            p.series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| q.1))
                .chain(p.hlines.iter().map(|l| l.at))
                .chain(p.cells.iter().flat_map(|c| [c.y.0, c.y.1]))
                .chain(p.areas.iter().flat_map(|a| a.lower.iter().chain(&a.upper).map(|q| q.1)))
                .chain(p.bars.iter().flat_map(|b| [b.y.0, b.y.1]))
                .chain(p.notes.iter().map(|n| n.1)),
        )
    });
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let no_ticks = |_: &f64| String::new();
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225));
    if p.hide_y_ticks {
        mesh.y_label_formatter(&no_ticks);
    }
    mesh.draw()?;
    chart.draw_series(p.cells.iter().map(|c| {
        let f = c.shade.clamp(0.0, 1.0);
        let mix = |full: u8| (255.0 - (255.0 - f64::from(full)) * f).round() as u8;
        let fill = RGBColor(mix(214), mix(39), mix(40)).filled();
        Rectangle::new([(c.x.0, c.y.0), (c.x.1, c.y.1)], fill)
    }))?;
    for a in &p.areas {
        let style = color(a.color).mix(0.22).filled();
        let outline: Vec<(f64, f64)> = a.lower.iter().chain(a.upper.iter().rev()).copied().collect();
        let drawn = chart.draw_series(std::iter::once(Polygon::new(outline, style)))?;
        if !a.label.is_empty() {
            drawn
                .label(a.label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], style));
        }
    }
    for b in &p.bars {
        let style = color(b.color).mix(0.8).filled();
        chart.draw_series(std::iter::once(Rectangle::new([(b.x.0, b.y.0), (b.x.1, b.y.1)], style)))?;
    }
    for (c, label) in &p.bar_legend {
        let style = color(*c).mix(0.8).filled();
        chart
            .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())?
            .label(label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], style));
    }
    for (x, y, text) in &p.notes {
        chart.draw_series(std::iter::once(Text::new(
            text.clone(),
            (*x, *y),
            ("sans-serif", 13).into_font().color(&RGBColor(40, 40, 40)),
        )))?;
    }
    if let Some((a, b, label)) = &p.x_band {
        let style = RGBColor(255, 200, 0).mix(0.18).filled();
        chart
            .draw_series(std::iter::once(Rectangle::new([(*a, y0), (*b, y1)], style)))?
            .label(label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], style));
    }
    for (i, l) in p.hlines.iter().enumerate() {
        let c = RGBColor(90, 90, 90);
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: 2,
        };
        let pts = vec![(x0, l.at), (x1, l.at)];
        let s = chart.draw_series(DashedLineSeries::new(pts, 8 + 2 * i as u32, 5, style))?;
        if !l.label.is_empty() {
            s.label(l.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
    }
    for l in &p.vlines {
        let c = RGBColor(120, 120, 120);
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: 1,
        };
        chart.draw_series(DashedLineSeries::new(vec![(l.at, y0), (l.at, y1)], 6, 4, style))?;
        if !l.label.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (l.at, y1 - 0.06 * (y1 - y0)),
                ("sans-serif", 13).into_font().color(&RGBColor(60, 60, 60)),
            )))?;
        }
    }
    for s in &p.series {
        let c = color(s.color);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .collect();
        // Dense series are drawn 1 px wide: plotters' bitmap backend draws
        // wide, nearly vertical segments with spurious spikes.
        let width = if pts.len() > 1500 { 1 } else { 2 };
        let drawn = if s.dashed {
            chart.draw_series(DashedLineSeries::new(pts, 7, 4, c.stroke_width(width)))?
        } else {
            chart.draw_series(LineSeries::new(pts, c.stroke_width(width)))?
        };
        if !s.label.is_empty() {
            drawn
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
    }
    let has_legend = p.series.iter().any(|s| !s.label.is_empty())
        || p.hlines.iter().any(|l| !l.label.is_empty())
        || p.areas.iter().any(|a| !a.label.is_empty())
        || !p.bar_legend.is_empty()
        || p.x_band.is_some();
    if has_legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (area, p) in areas.iter().zip(&fig.panels) {
        draw_panel(area, p)?;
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
    fn flat_data_gets_a_usable_range() {
        let (a, b) = range_of([2.0, 2.0].into_iter());
        assert!(a < 2.0 && b > 2.0);
        assert_eq!(range_of(std::iter::empty()), (0.0, 1.0));
    }
}
