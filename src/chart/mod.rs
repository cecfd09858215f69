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
    /// The colour key of the cells: (shade, label) swatches in the legend.
    pub cell_legend: Vec<(f64, String)>,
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

/// The look of a legend entry's sample.
#[derive(Clone, Copy)]
enum Sample {
    /// A line of this colour and width, dashed (dash, gap) [px] or solid.
    Line(RGBAColor, u32, Option<(u32, u32)>),
    /// A filled swatch.
    Fill(RGBAColor),
}

/// The reference line styles, one per horizontal line of a panel: colour
/// and dash pattern both differ, so two limits never look alike.
const REF_STYLES: [(RGBColor, (u32, u32)); 5] = [
    (RGBColor(70, 70, 70), (10, 5)),
    (RGBColor(160, 30, 30), (4, 4)),
    (RGBColor(30, 60, 150), (14, 4)),
    (RGBColor(110, 110, 20), (2, 3)),
    (RGBColor(120, 40, 120), (8, 3)),
];

/// The colour of a map cell: white (0) to full red (1).
fn cell_color(shade: f64) -> RGBColor {
    let f = shade.clamp(0.0, 1.0);
    let mix = |full: u8| (255.0 - (255.0 - f64::from(full)) * f).round() as u8;
    RGBColor(mix(214), mix(39), mix(40))
}

/// Row height of the legend strip [px].
const LEGEND_ROW: u32 = 20;

/// A tick label without float noise: `5000`, not `5000.0`; `0`, not `-0.0`
/// or `1.2e-17` (values within 1e-9 of the axis span of zero).
pub fn tick_label(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    let text = format!("{rounded}");
    if text.len() > 9 && (rounded.abs() >= 1e6 || rounded.abs() < 1e-3) {
        format!("{rounded:.3e}")
    } else {
        text
    }
}

/// The legend strip under a panel: every labelled element in drawing
/// order, laid out in as many columns as fit; returns its height [px].
fn legend_height<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, entries: &[(String, Sample)]) -> (u32, u32) {
    if entries.is_empty() {
        return (0, 1);
    }
    let font: TextStyle = ("sans-serif", 14).into();
    let widest = entries
        .iter()
        .map(|(l, _)| {
            area.estimate_text_size(l, &font)
                .map(|s| s.0)
                .unwrap_or(7 * l.len() as u32)
        })
        .max()
        .unwrap_or(0);
    let column = widest + 24 + 8 + 24;
    let width = area.dim_in_pixel().0.saturating_sub(90).max(column);
    let columns = (width / column).clamp(1, entries.len() as u32);
    let rows = (entries.len() as u32).div_ceil(columns);
    (rows * LEGEND_ROW + 8, columns)
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Sample)],
    columns: u32,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let left = 80i32;
    let column = ((w as i32 - left - 12) / columns as i32).max(1);
    let font = ("sans-serif", 14).into_font().color(&RGBColor(30, 30, 30));
    for (i, (label, sample)) in entries.iter().enumerate() {
        let (r, c) = (i as i32 / columns as i32, i as i32 % columns as i32);
        let x = left + c * column;
        let y = 4 + r * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        match *sample {
            Sample::Line(color, width, None) => {
                area.draw(&PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(width)))?;
            }
            Sample::Line(color, width, Some((dash, gap))) => {
                let mut a = x;
                while a < x + 24 {
                    let b = (a + dash as i32).min(x + 24);
                    area.draw(&PathElement::new(vec![(a, y), (b, y)], color.stroke_width(width)))?;
                    a = b + gap as i32;
                }
            }
            Sample::Fill(color) => {
                area.draw(&Rectangle::new([(x, y - 6), (x + 24, y + 6)], color.filled()))?;
            }
        }
        area.draw(&Text::new(
            label.clone(),
            (x + 32, y),
            font.pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            )),
        ))?;
    }
    Ok(())
}

/// The x range of everything the panel draws.
fn x_range(p: &Panel) -> (f64, f64) {
    range_of(
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.0))
            .chain(p.vlines.iter().map(|l| l.at))
            .chain(p.cells.iter().flat_map(|c| [c.x.0, c.x.1]))
            .chain(p.areas.iter().flat_map(|a| a.lower.iter().chain(&a.upper).map(|q| q.0)))
            .chain(p.bars.iter().flat_map(|b| [b.x.0, b.x.1]))
            .chain(p.notes.iter().map(|n| n.0)),
    )
}

/// The finite y values of the panel's data (reference lines aside).
fn data_y(p: &Panel) -> impl Iterator<Item = f64> + '_ {
    p.series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .chain(p.cells.iter().flat_map(|c| [c.y.0, c.y.1]))
        .chain(p.areas.iter().flat_map(|a| a.lower.iter().chain(&a.upper).map(|q| q.1)))
        .chain(p.bars.iter().flat_map(|b| [b.y.0, b.y.1]))
        .chain(p.notes.iter().map(|n| n.1))
        .filter(|v| v.is_finite())
}

/// Which reference lines the y axis reaches. A reference line far above or
/// below the data (e.g. a 175 mm threshold over a 4 mm response) would
/// squash the data into one pixel row: it stays off the axis and its legend
/// entry says so.
struct YReach {
    /// The panel fixes its y range (every line is shown).
    fixed: bool,
    /// The data's lowest and highest y.
    lo: f64,
    hi: f64,
    /// How far beyond the data a shown line may lie: twice the data's own
    /// axis span (as padded for flat data).
    reach: f64,
}

impl YReach {
    fn of(p: &Panel) -> Self {
        let (lo, hi) = data_y(p).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let reach = if lo.is_finite() {
            let (plo, phi) = range_of([lo, hi].into_iter());
            2.0 * (phi - plo)
        } else {
            f64::INFINITY
        };
        YReach {
            fixed: p.y_range.is_some(),
            lo,
            hi,
            reach,
        }
    }

    /// Whether a reference line at `at` is on the axis.
    fn shows(&self, at: f64) -> bool {
        self.fixed || !self.lo.is_finite() || (at <= self.hi + self.reach && at >= self.lo - self.reach)
    }
}

/// The legend entries in drawing order, and the style of each reference
/// line (each labelled line gets the next style; an unlabelled one, e.g.
/// the −threshold mirror of +threshold, shares the style of the labelled
/// line before it).
fn legend_entries(p: &Panel, reach: &YReach, band_style: RGBAColor) -> (Vec<(String, Sample)>, Vec<usize>) {
    let mut entries: Vec<(String, Sample)> = Vec::new();
    if let Some((_, _, label)) = &p.x_band
        && !label.is_empty()
    {
        entries.push((label.clone(), Sample::Fill(band_style)));
    }
    for a in p.areas.iter().filter(|a| !a.label.is_empty()) {
        entries.push((a.label.clone(), Sample::Fill(color(a.color).mix(0.22))));
    }
    for (c, label) in &p.bar_legend {
        entries.push((label.clone(), Sample::Fill(color(*c).mix(0.8))));
    }
    for (shade, label) in &p.cell_legend {
        entries.push((label.clone(), Sample::Fill(cell_color(*shade).to_rgba())));
    }
    let hline_style: Vec<usize> = p
        .hlines
        .iter()
        .scan(None::<usize>, |last, l| {
            let k = match (*last, l.label.is_empty()) {
                (Some(k), true) => k,
                (Some(k), false) => k + 1,
                (None, _) => 0,
            };
            *last = Some(k);
            Some(k % REF_STYLES.len())
        })
        .collect();
    for (i, l) in p.hlines.iter().enumerate().filter(|(_, l)| !l.label.is_empty()) {
        let (c, dash) = REF_STYLES[hline_style[i]];
        let label = if reach.shows(l.at) {
            l.label.clone()
        } else if l.at > reach.hi {
            format!("{} (above the plotted range)", l.label)
        } else {
            format!("{} (below the plotted range)", l.label)
        };
        entries.push((label, Sample::Line(c.to_rgba(), 2, Some(dash))));
    }
    for s in p.series.iter().filter(|s| !s.label.is_empty()) {
        let c = color(s.color).to_rgba();
        entries.push((s.label.clone(), Sample::Line(c, 2, s.dashed.then_some((7, 4)))));
    }
    (entries, hline_style)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = x_range(p);
    let reach = YReach::of(p);
    let (y0, y1) = p
        .y_range
        .unwrap_or_else(|| range_of(data_y(p).chain(p.hlines.iter().map(|l| l.at).filter(|&a| reach.shows(a)))));
    let band_style = RGBColor(255, 200, 0).mix(0.18);
    let (mut entries, hline_style) = legend_entries(p, &reach, band_style);
    // The legend takes at most 40 % of the panel; what does not fit is
    // counted in a last entry.
    let max_rows = ((area.dim_in_pixel().1 as f64 * 0.4) as u32).saturating_sub(8) / LEGEND_ROW;
    let (_, columns) = legend_height(area, &entries);
    let capacity = (max_rows.max(1) * columns) as usize;
    if entries.len() > capacity {
        let hidden = entries.len() + 1 - capacity;
        entries.truncate(capacity - 1);
        entries.push((
            format!("… and {hidden} more series (see the CSV)"),
            Sample::Fill(RGBColor(255, 255, 255).to_rgba()),
        ));
    }
    let (legend_h, columns) = legend_height(area, &entries);
    let (h_total, _) = (area.dim_in_pixel().1, 0);
    let (plot_area, legend_area) = area.split_vertically(h_total.saturating_sub(legend_h));

    let category_font: TextStyle = ("sans-serif", 14).into();
    let y_area = p
        .y_categories
        .iter()
        .map(|(_, l)| {
            plot_area
                .estimate_text_size(l, &category_font)
                .map(|s| s.0)
                .unwrap_or(0)
                + 16
        })
        .max()
        .unwrap_or(70)
        .max(70);
    // A long title gets a smaller font rather than running off the panel.
    let width = plot_area.dim_in_pixel().0.saturating_sub(24);
    let mut title_size = 20.0;
    while title_size > 12.0
        && plot_area
            .estimate_text_size(&p.title, &("sans-serif", title_size).into())
            .is_ok_and(|s| s.0 > width)
    {
        title_size -= 1.0;
    }
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&p.title, ("sans-serif", title_size))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let no_ticks = |_: &f64| String::new();
    let x_ticks = |v: &f64| tick_label(*v, x1 - x0);
    let y_ticks = |v: &f64| tick_label(*v, y1 - y0);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .x_label_formatter(&x_ticks);
    if p.hide_y_ticks || !p.y_categories.is_empty() {
        mesh.y_label_formatter(&no_ticks);
    } else {
        mesh.y_label_formatter(&y_ticks);
    }
    mesh.draw()?;
    chart.draw_series(
        p.cells
            .iter()
            .map(|c| Rectangle::new([(c.x.0, c.y.0), (c.x.1, c.y.1)], cell_color(c.shade).filled())),
    )?;
    if let Some((a, b, _)) = &p.x_band {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(*a, y0), (*b, y1)],
            band_style.filled(),
        )))?;
    }
    for a in &p.areas {
        let style = color(a.color).mix(0.22).filled();
        let outline: Vec<(f64, f64)> = a.lower.iter().chain(a.upper.iter().rev()).copied().collect();
        chart.draw_series(std::iter::once(Polygon::new(outline, style)))?;
    }
    for b in &p.bars {
        let style = color(b.color).mix(0.8).filled();
        chart.draw_series(std::iter::once(Rectangle::new([(b.x.0, b.y.0), (b.x.1, b.y.1)], style)))?;
    }
    for (x, y, text) in &p.notes {
        chart.draw_series(std::iter::once(Text::new(
            text.clone(),
            (*x, *y),
            ("sans-serif", 14).into_font().color(&RGBColor(40, 40, 40)),
        )))?;
    }
    for (i, l) in p.hlines.iter().enumerate().filter(|(_, l)| reach.shows(l.at)) {
        let (c, (dash, gap)) = REF_STYLES[hline_style[i]];
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: 2,
        };
        chart.draw_series(DashedLineSeries::new(vec![(x0, l.at), (x1, l.at)], dash, gap, style))?;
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
            // Near the right edge the label goes to the left of its line.
            use plotters::style::text_anchor::{HPos, Pos, VPos};
            let right = l.at > x0 + 0.8 * (x1 - x0);
            let anchor = Pos::new(if right { HPos::Right } else { HPos::Left }, VPos::Top);
            let dx = 0.006 * (x1 - x0) * if right { -1.0 } else { 1.0 };
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (l.at + dx, y1 - 0.03 * (y1 - y0)),
                ("sans-serif", 14).into_font().color(&RGBColor(60, 60, 60)).pos(anchor),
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
        if s.dashed {
            chart.draw_series(DashedLineSeries::new(pts, 7, 4, c.stroke_width(width)))?;
        } else {
            chart.draw_series(LineSeries::new(pts, c.stroke_width(width)))?;
        }
    }
    {
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        // Pixel positions relative to the panel: the plot's left edge and
        // each category's row.
        let (axis_x, _) = chart.plotting_area().get_base_pixel();
        let (base_x, base_y) = plot_area.get_base_pixel();
        for (y, label) in &p.y_categories {
            let (_, py) = chart.backend_coord(&(x0, *y));
            plot_area.draw(&Text::new(
                label.clone(),
                (axis_x - base_x - 8, py - base_y),
                category_font
                    .color(&RGBColor(30, 30, 30))
                    .pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
    }
    draw_legend(&legend_area, &entries, columns)?;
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
