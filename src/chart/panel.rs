//! One panel of a figure, drawn onto a plotters area: its axes, fills,
//! reference lines, data series and category names, then its legend.

use super::{DrawResult, MarkerShape, Panel, color, range_of};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
/// The look of a legend entry's sample.
#[derive(Clone, Copy)]
enum Sample {
    /// A line of this colour and width, dashed (dash, gap) [px] or solid.
    Line(RGBAColor, u32, Option<(u32, u32)>),
    /// A filled swatch.
    Fill(RGBAColor),
    /// A point marker.
    Marker(MarkerShape),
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

/// The colour of the black markers.
const INK: RGBColor = RGBColor(20, 20, 20);
/// The colour of the dot markers.
const DOT: RGBColor = RGBColor(90, 90, 90);
/// Width of a colour bar's strip right of the plot, its numbers included [px].
const COLOR_BAR: u32 = 130;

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
            Sample::Marker(shape) => {
                let at = (x + 12, y);
                match shape {
                    MarkerShape::Circle => area.draw(&Circle::new(at, 7, INK.stroke_width(2)))?,
                    MarkerShape::Triangle => area.draw(&TriangleMarker::new(at, 9, INK.filled()))?,
                    MarkerShape::Dot => area.draw(&Circle::new(at, 2, DOT.filled()))?,
                }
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
    if let Some(label) = p.color_scale.as_ref().and_then(|c| {
        c.missing_label
            .as_ref()
            .filter(|_| p.cells.iter().any(|x| !x.value.is_finite()))
    }) {
        entries.push((label.clone(), Sample::Fill(RGBColor(170, 170, 170).to_rgba())));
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
    for m in p.markers.iter().filter(|m| !m.label.is_empty()) {
        entries.push((m.label.clone(), Sample::Marker(m.shape)));
    }
    (entries, hline_style)
}

/// The chart of a panel's plot area (data coordinates on both axes).
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

pub(super) fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = x_range(p);
    let reach = YReach::of(p);
    let (y0, y1) = p
        .y_range
        .unwrap_or_else(|| range_of(data_y(p).chain(p.hlines.iter().map(|l| l.at).filter(|&a| reach.shows(a)))));
    let band_style = RGBColor(255, 200, 0).mix(0.18);
    let (entries, hline_style) = legend_entries(p, &reach, band_style);
    let entries = fit_legend(area, entries);
    let (legend_h, columns) = legend_height(area, &entries);
    let (h_total, _) = (area.dim_in_pixel().1, 0);
    let (plot_area, legend_area) = area.split_vertically(h_total.saturating_sub(legend_h));

    let (plot_area, bar_area) = match &p.color_scale {
        Some(scale) => {
            let w = plot_area.dim_in_pixel().0;
            let (a, b) = plot_area.split_horizontally(w.saturating_sub(COLOR_BAR));
            (a, Some((b, scale)))
        }
        None => (plot_area, None),
    };
    let category_font: TextStyle = ("sans-serif", 14).into();
    let y_area = y_label_width(&plot_area, p, &category_font);
    let title_size = title_font_size(&plot_area, &p.title);
    if let Some((area, scale)) = &bar_area {
        draw_color_bar(area, scale, title_size)?;
    }
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&p.title, ("sans-serif", title_size))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    draw_mesh(&mut chart, p, (x0, x1), (y0, y1))?;
    draw_fills(&mut chart, p, band_style, (y0, y1))?;
    draw_reference_lines(&mut chart, p, &reach, &hline_style, (x0, x1), (y0, y1))?;
    draw_lines(&mut chart, p)?;
    draw_markers(&mut chart, p)?;
    draw_categories(&chart, &plot_area, p, &category_font, x0)?;
    draw_legend(&legend_area, &entries, columns)?;
    Ok(())
}

/// The legend entries that fit in at most 40 % of the panel; what does not
/// fit is counted in a last entry.
fn fit_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    mut entries: Vec<(String, Sample)>,
) -> Vec<(String, Sample)> {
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
    entries
}

/// The width of the y label area [px]: room for the longest category name
/// in `font`, at least 70.
fn y_label_width<DB: DrawingBackend>(plot_area: &DrawingArea<DB, Shift>, p: &Panel, font: &TextStyle) -> u32 {
    p.y_categories
        .iter()
        .map(|(_, l)| plot_area.estimate_text_size(l, font).map(|s| s.0).unwrap_or(0) + 16)
        .max()
        .unwrap_or(70)
        .max(70)
}

/// The title's font size: 20, smaller (down to 12) for a long title rather
/// than running off the panel.
fn title_font_size<DB: DrawingBackend>(plot_area: &DrawingArea<DB, Shift>, title: &str) -> f64 {
    let width = plot_area.dim_in_pixel().0.saturating_sub(24);
    let mut title_size = 20.0;
    while title_size > 12.0
        && plot_area
            .estimate_text_size(title, &("sans-serif", title_size).into())
            .is_ok_and(|s| s.0 > width)
    {
        title_size -= 1.0;
    }
    title_size
}

/// The axes with their names and tick numbers (none on a category axis or
/// hidden y ticks) and the grid, over `x` and `y` (the axis ranges).
fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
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
    Ok(())
}

/// What lies under the lines, in drawing order: the map cells, the shaded x
/// band (over the whole y range `y`), the areas, the bars and the notes.
fn draw_fills<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    band_style: RGBAColor,
    (y0, y1): (f64, f64),
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    if let Some(scale) = &p.color_scale {
        chart.draw_series(
            p.cells
                .iter()
                .map(|c| Rectangle::new([(c.x.0, c.y.0), (c.x.1, c.y.1)], scale.color(c.value).filled())),
        )?;
    }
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
    Ok(())
}

/// The reference lines across the axis ranges `x` and `y`: the horizontal
/// ones the y axis reaches, each in its style (`hline_style`), and the
/// vertical ones with their labels.
fn draw_reference_lines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    reach: &YReach,
    hline_style: &[usize],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    for (i, l) in p.hlines.iter().enumerate().filter(|(_, l)| reach.shows(l.at)) {
        let (c, (dash, gap)) = REF_STYLES[hline_style[i]];
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: 2,
        };
        chart.draw_series(DashedLineSeries::new(vec![(x0, l.at), (x1, l.at)], dash, gap, style))?;
    }
    // Labels left to right, each in the highest row where it does not run
    // into the label before it (their width estimated at 7.5 px a character).
    let px = chart.plotting_area().dim_in_pixel().0.max(1) as f64;
    let per_char = 7.5 * (x1 - x0) / px;
    let mut rows: Vec<f64> = Vec::new();
    let mut sorted: Vec<&super::RefLine> = p.vlines.iter().collect();
    sorted.sort_by(|a, b| a.at.total_cmp(&b.at));
    for l in sorted {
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
            let width = l.label.chars().count() as f64 * per_char;
            let (start, end) = if right {
                (l.at + dx - width, l.at)
            } else {
                (l.at, l.at + dx + width)
            };
            let row = rows.iter().position(|&edge| edge < start).unwrap_or(rows.len());
            if row == rows.len() {
                rows.push(end);
            } else {
                rows[row] = end;
            }
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (l.at + dx, y1 - (0.03 + 0.06 * row as f64) * (y1 - y0)),
                ("sans-serif", 14).into_font().color(&RGBColor(60, 60, 60)).pos(anchor),
            )))?;
        }
    }
    Ok(())
}

/// The data series, solid or dashed (their non-finite points left out).
fn draw_lines<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, p: &Panel) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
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
    Ok(())
}

/// The point markers, over the lines.
fn draw_markers<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, p: &Panel) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    // Dots first: the labelled markers stay on top of them.
    let mut order: Vec<&super::Marker> = p.markers.iter().collect();
    order.sort_by_key(|m| m.shape != MarkerShape::Dot);
    for m in order {
        match m.shape {
            MarkerShape::Circle => chart.draw_series(std::iter::once(Circle::new(m.at, 7, INK.stroke_width(2))))?,
            MarkerShape::Triangle => chart.draw_series(std::iter::once(TriangleMarker::new(m.at, 9, INK.filled())))?,
            MarkerShape::Dot => chart.draw_series(std::iter::once(Circle::new(m.at, 2, DOT.filled())))?,
        };
    }
    Ok(())
}

/// The colour bar of a map's `scale` in `area` (right of the plot), its
/// top aligned under a caption of `title_size`: the scale in 120 strips,
/// numbered, with the pivot's black line across it.
fn draw_color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &super::ColorScale,
    title_size: f64,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = scale.range;
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let mut bar = ChartBuilder::on(area)
        .margin_top(12 + (1.5 * title_size) as u32)
        .margin_bottom(12)
        .margin_left(6)
        .margin_right(4)
        .x_label_area_size(42)
        .set_label_area_size(LabelAreaPosition::Right, 90)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    let ticks = |v: &f64| tick_label(*v, hi - lo);
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .x_labels(0)
        .y_desc(&scale.label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .y_label_formatter(&ticks)
        .draw()?;
    const STRIPS: usize = 120;
    let step = (hi - lo) / STRIPS as f64;
    bar.draw_series((0..STRIPS).map(|k| {
        let a = lo + k as f64 * step;
        Rectangle::new([(0.0, a), (1.0, a + step)], scale.color(a + 0.5 * step).filled())
    }))?;
    bar.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, scale.pivot), (1.0, scale.pivot)],
        INK.stroke_width(3),
    )))?;
    Ok(())
}

/// The names of a category axis, in `font`, right-aligned left of the
/// plot's left edge (`x0`) at their rows.
fn draw_categories<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    plot_area: &DrawingArea<DB, Shift>,
    p: &Panel,
    font: &TextStyle,
    x0: f64,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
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
            font.color(&RGBColor(30, 30, 30))
                .pos(Pos::new(HPos::Right, VPos::Center)),
        ))?;
    }
    Ok(())
}
