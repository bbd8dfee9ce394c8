//! One framed plot of lines over a pair of axes, and panels stacked on a shared x axis.
//!
//! Only grid and data are drawn inside a plot. What used to be drawn over the data (a y
//! description too long for a short panel, the note of points left out) goes into a strip
//! above the plot with the legend ([`crate::legend`]), so nothing can hide a curve.

use plotters::element::{Circle, PathElement};
use plotters::prelude::{Cartesian2d, ChartBuilder, ChartContext, DrawingBackend};
use plotters::style::{Color, RGBColor};

use crate::axis::Axis;
use crate::canvas::Area;
use crate::error::DrawFailure;
use crate::frame::{self, Frame, Side};
use crate::legend::{self, Item};
use crate::style;
use crate::text::{Across, Along, Setting, Typeface};
use crate::trace::trace;

/// One line: samples, a colour, and its name in the legend (empty for none).
pub(crate) struct Line<'a> {
    pub(crate) x: &'a [f64],
    pub(crate) y: &'a [f64],
    pub(crate) colour: RGBColor,
    pub(crate) name: &'a str,
}

impl Line<'_> {
    /// Points with a non-finite coordinate, which are not drawn.
    fn non_finite(&self) -> usize {
        self.x
            .iter()
            .zip(self.y)
            .filter(|(a, b)| !(a.is_finite() && b.is_finite()))
            .count()
    }
}

/// How one panel is laid out.
pub(crate) struct Panel<'a> {
    pub(crate) x: &'a Axis,
    pub(crate) y: &'a Axis,
    /// The y description, drawn rotated beside the axis; `None` when it is in the strip.
    pub(crate) y_desc: Option<&'a str>,
    /// Tick labels and this description under the plot; `None` for panels above the lowest.
    pub(crate) x_desc: Option<&'a str>,
    /// Width of the y label area, the same for panels stacked on one x axis so that their
    /// plots line up.
    pub(crate) left: u32,
    /// Height of the strip above the plot (0 for none) and what it holds.
    pub(crate) strip: u32,
    pub(crate) items: &'a [Item],
    pub(crate) decimate_above: usize,
}

/// What was drawn of a panel's lines.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Drawn {
    /// Finite points given.
    pub(crate) finite: usize,
    /// Non-finite points left out (gaps in the line).
    pub(crate) skipped: usize,
}

/// One panel of a stack: its y axis, its description and its lines.
pub(crate) struct Stacked<'a> {
    pub(crate) y: &'a Axis,
    pub(crate) y_desc: &'a str,
    pub(crate) lines: Vec<Line<'a>>,
}

/// What the panels of a stack share.
pub(crate) struct Shared<'a> {
    pub(crate) x: &'a Axis,
    pub(crate) x_desc: &'a str,
    pub(crate) decimate_above: usize,
    /// What the note of left-out points calls one and several of them, and why they were
    /// left out (empty, or a parenthesis with a leading space).
    pub(crate) skipped_what: (&'a str, &'a str, &'a str),
}

/// Splits `area` into `n` panels whose plots are equally high; the lowest also holds the x
/// labels.
pub(crate) fn stack<'a>(area: &Area<'a>, n: usize) -> Vec<Area<'a>> {
    let (_, height) = area.dim_in_pixel();
    let n32 = n.max(1) as u32;
    let plot = height.saturating_sub(style::X_LABEL_AREA) / n32;
    let mut panels = Vec::with_capacity(n);
    let mut rest = area.clone();
    for _ in 1..n {
        let (top, bottom) = rest.split_vertically(plot);
        panels.push(top);
        rest = bottom;
    }
    panels.push(rest);
    panels
}

/// The note of `count` points left out, or `None` for none.
pub(crate) fn skipped_note(
    count: usize,
    (one, several, why): (&str, &str, &str),
) -> Option<String> {
    match count {
        0 => None,
        1 => Some(format!("1 {one} not drawn{why}")),
        n => Some(format!("{n} {several} not drawn{why}")),
    }
}

/// Whether a rotated y description of `width` pixels fits beside a plot `plot_height` high.
pub(crate) fn fits_beside(width: u32, plot_height: i64) -> bool {
    i64::from(width) + 16 <= plot_height
}

/// Draws `panels` stacked in `body` on the shared x axis, each line named in a legend above
/// its plot where a panel has two or more named lines. Returns the points drawn.
pub(crate) fn draw_stack(
    body: &Area<'_>,
    face: &Typeface,
    shared: &Shared<'_>,
    panels: &[Stacked<'_>],
) -> Result<Drawn, DrawFailure> {
    let n = panels.len();
    let axes: Vec<&Axis> = panels.iter().map(|p| p.y).collect();
    let left = frame::y_label_width(face, &axes);
    let (body_width, body_height) = body.dim_in_pixel();
    let plot_width = body_width.saturating_sub(4 + left + style::RIGHT_MARGIN);
    let slot = body_height.saturating_sub(style::X_LABEL_AREA) / n.max(1) as u32;

    // The strip's items of each panel, with and without the y description.
    let rest: Vec<Vec<Item>> = panels
        .iter()
        .map(|p| {
            let skipped = p.lines.iter().map(Line::non_finite).sum();
            let note = skipped_note(skipped, shared.skipped_what).map(Item::Note);
            let named = p.lines.iter().filter(|l| !l.name.is_empty()).count();
            let entries = p
                .lines
                .iter()
                .filter(|l| named >= 2 && !l.name.is_empty())
                .map(|l| Item::Entry(l.name.to_string(), l.colour));
            note.into_iter().chain(entries).collect()
        })
        .collect();
    let with_desc = |i: usize| -> Vec<Item> {
        std::iter::once(Item::Desc(panels[i].y_desc.to_string()))
            .chain(rest[i].iter().cloned())
            .collect()
    };
    // Decided against the tallest strip there could be, so that the decision holds.
    let worst = (0..n)
        .map(|i| legend::rows(face, &with_desc(i), plot_width))
        .max()
        .unwrap_or(0);
    let plot_height = i64::from(slot) - i64::from(style::PANEL_GAP + legend::height(worst));
    let beside: Vec<bool> = panels
        .iter()
        .map(|p| fits_beside(face.width(p.y_desc, style::DESC), plot_height))
        .collect();
    let items: Vec<Vec<Item>> = (0..n)
        .map(|i| {
            if beside[i] || panels[i].y_desc.is_empty() {
                rest[i].clone()
            } else {
                with_desc(i)
            }
        })
        .collect();
    let strip = legend::height(
        items
            .iter()
            .map(|i| legend::rows(face, i, plot_width))
            .max()
            .unwrap_or(0),
    );

    let areas = stack(body, n);
    let mut total = Drawn::default();
    for (i, (area, p)) in areas.iter().zip(panels).enumerate() {
        let drawn = draw(
            area,
            face,
            &Panel {
                x: shared.x,
                y: p.y,
                y_desc: beside[i].then_some(p.y_desc),
                x_desc: (i + 1 == n).then_some(shared.x_desc),
                left,
                strip,
                items: &items[i],
                decimate_above: shared.decimate_above,
            },
            &p.lines,
        )?;
        total.finite += drawn.finite;
        total.skipped += drawn.skipped;
    }
    Ok(total)
}

/// The plot rectangle of a chart in pixels of `area`, where plotters maps the axis ends.
pub(crate) fn frame_of<'a, DB: DrawingBackend>(
    area: &Area<'_>,
    chart: &ChartContext<'_, DB, Cartesian2d<Axis, Axis>>,
    x: &'a Axis,
    y: &'a Axis,
) -> Frame<'a> {
    let (bx, by) = area.get_base_pixel();
    let (left, top) = chart.backend_coord(&(x.lo(), y.hi()));
    let (right, bottom) = chart.backend_coord(&(x.hi(), y.lo()));
    Frame {
        left: left - bx,
        right: right - bx,
        top: top - by,
        bottom: bottom - by,
        x,
        y,
    }
}

/// Draws one panel: the strip above it, grid, lines (with gaps at non-finite points),
/// border, ticks and labels.
pub(crate) fn draw(
    area: &Area<'_>,
    face: &Typeface,
    panel: &Panel<'_>,
    lines: &[Line<'_>],
) -> Result<Drawn, DrawFailure> {
    let bottom = if panel.x_desc.is_some() {
        style::X_LABEL_AREA
    } else {
        0
    };
    let mut chart = ChartBuilder::on(area)
        .margin_top(style::PANEL_GAP + panel.strip)
        .margin_right(style::RIGHT_MARGIN)
        .margin_left(4)
        .y_label_area_size(panel.left)
        .x_label_area_size(bottom)
        .build_cartesian_2d(panel.x.clone(), panel.y.clone())?;
    let frame = frame_of(area, &chart, panel.x, panel.y);
    frame.grid(area)?;

    let (columns, _) = chart.plotting_area().dim_in_pixel();
    let mut drawn = Drawn::default();
    for line in lines {
        let t = trace(
            line.x,
            line.y,
            panel.x.lo(),
            panel.x.hi(),
            columns as usize,
            panel.decimate_above,
        );
        drawn.finite += t.finite;
        drawn.skipped += t.skipped;
        // Each step is its own two-pixel line: plotters joins a wider polyline with miters,
        // which shoot far out of the plot where a dense line doubles back on itself.
        let stroke = line.colour.stroke_width(2);
        for segment in &t.segments {
            if let [point] = segment.as_slice() {
                chart.draw_series(std::iter::once(Circle::new(
                    *point,
                    2,
                    line.colour.filled(),
                )))?;
            } else {
                chart.draw_series(
                    segment
                        .windows(2)
                        .map(|step| PathElement::new(vec![step[0], step[1]], stroke)),
                )?;
            }
        }
    }

    frame.border(area)?;
    frame.y_labels(area, face, Side::Left, panel.y_desc.map(|d| (d, 6)))?;
    if let Some(x_desc) = panel.x_desc {
        frame.x_labels(area, face, Some(x_desc))?;
    }
    if !panel.items.is_empty() {
        let width = (frame.right - frame.left).max(0) as u32;
        let top = frame.top - panel.strip as i32;
        legend::draw(area, face, panel.items, (frame.left, top), width)?;
    }
    Ok(drawn)
}

/// Draws `title` centred at the top and returns the area below it (all of `root` when the
/// title is empty).
pub(crate) fn draw_title<'a>(
    root: &Area<'a>,
    face: &Typeface,
    title: &str,
) -> Result<Area<'a>, DrawFailure> {
    if title.is_empty() {
        return Ok(root.clone());
    }
    let (top, body) = root.split_vertically(style::TITLE_STRIP);
    let (w, h) = top.dim_in_pixel();
    face.draw(
        &top,
        title,
        (w as i32 / 2, h as i32 / 2 + 4),
        Setting::new(style::TITLE, style::INK).anchor(Along::Middle, Across::Middle),
    )?;
    Ok(body)
}
