//! The common frame of every chart: title band, label areas sized from the measured tick
//! labels (so nothing is clipped), the plot rectangle in pixels, the grid, ticks, axis labels
//! and the plot border.

use super::DrawError;
use super::fonts::{self, LABEL_PX, TICK_PX, TITLE_PX};
use super::ticks::Axis;
use crate::figure::FigureSize;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Outer margin in pixels.
pub(crate) const MARGIN: i32 = 14;
/// Tick-mark length; plotters puts tick labels twice this far from the axis.
const TICK: i32 = 5;
/// Major grid lines.
pub(crate) const GRID: RGBColor = RGBColor(0xd9, 0xd9, 0xd9);
/// Minor grid lines (decade subdivisions).
const MINOR_GRID: RGBColor = RGBColor(0xef, 0xef, 0xef);
/// Axis lines, ticks and the plot border.
pub(crate) const AXIS: RGBColor = RGBColor(0x44, 0x44, 0x44);

/// A rectangle in image pixels; `x1` and `y1` are exclusive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge (exclusive).
    pub x1: i32,
    /// Bottom edge (exclusive).
    pub y1: i32,
}

impl PixelRect {
    /// Width in pixels.
    pub fn width(&self) -> i32 {
        self.x1 - self.x0
    }
    /// Height in pixels.
    pub fn height(&self) -> i32 {
        self.y1 - self.y0
    }
}

/// The pixel geometry and axes of one chart.
#[derive(Debug, Clone)]
pub(crate) struct AxesLayout {
    /// The plotting rectangle.
    pub plot: PixelRect,
    /// x axis in plot coordinates.
    pub x: Axis,
    /// y axis in plot coordinates.
    pub y: Axis,
    /// Width of the label area left of the plot.
    pub y_area: i32,
    /// Height of the label area below the plot.
    pub x_area: i32,
    /// Font size of the axis labels (reduced if a label would not fit).
    pub desc_px: f64,
}

/// What a chart needs laid out.
pub(crate) struct AxesRequest<'a> {
    pub size: FigureSize,
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Builds the x axis for a target number of labelled ticks.
    pub x: &'a dyn Fn(usize) -> Axis,
    /// Builds the y axis for a target number of labelled ticks.
    pub y: &'a dyn Fn(usize) -> Axis,
    /// Pixels kept free right of the plot (for a colour bar).
    pub reserve_right: i32,
}

/// Height of the title band, margin included.
pub(crate) fn title_band(title: &str, width: i32) -> i32 {
    if title.is_empty() {
        MARGIN
    } else {
        let size = fit_size(title, TITLE_PX, width - 2 * MARGIN);
        MARGIN + fonts::text_size(title, size).1 + 16
    }
}

/// The largest font size ≤ `size` (down to 60 %) at which `text` is at most `max_w` wide.
pub(crate) fn fit_size(text: &str, size: f64, max_w: i32) -> f64 {
    let mut s = size;
    while s > 0.6 * size && fonts::text_size(text, s).0 > max_w {
        s -= 1.0;
    }
    s
}

fn max_width(labels: &[String]) -> i32 {
    labels
        .iter()
        .map(|l| fonts::text_size(l, TICK_PX).0)
        .max()
        .unwrap_or(0)
}

/// Lays out the chart; fails if the labels leave no room for the plot.
pub(crate) fn layout(r: &AxesRequest) -> Result<AxesLayout, DrawError> {
    let (w, h) = (r.size.width_px as i32, r.size.height_px as i32);
    let top = title_band(r.title, w);
    let tick_h = fonts::text_size("0.9", TICK_PX).1;
    // Provisional plot size, only to choose the number of ticks.
    let (pw, ph) = (w - 2 * MARGIN - 90 - r.reserve_right, h - top - MARGIN - 70);
    let x = (r.x)(((pw / 110).max(3)) as usize);
    let y = (r.y)(((ph / 60).max(3)) as usize);
    let desc_px = fit_size(r.x_label, LABEL_PX, pw).min(fit_size(r.y_label, LABEL_PX, ph));
    let desc_h = |label: &str| {
        if label.is_empty() {
            0
        } else {
            fonts::text_size("Xg", desc_px).1 + 6
        }
    };
    let y_area = max_width(&y.labels) + 2 * TICK + 8 + desc_h(r.y_label);
    let x_area = tick_h + 2 * TICK + 10 + desc_h(r.x_label);
    let last_half = x
        .labels
        .last()
        .map_or(0, |l| fonts::text_size(l, TICK_PX).0 / 2 + 4);
    let right = MARGIN.max(last_half) + r.reserve_right;
    let plot = PixelRect {
        x0: MARGIN + y_area,
        y0: top,
        x1: w - right,
        y1: h - MARGIN - x_area,
    };
    if plot.width() < 40 || plot.height() < 40 {
        return Err(DrawError("the figure is too small for its labels".to_owned()));
    }
    Ok(AxesLayout {
        plot,
        x,
        y,
        y_area,
        x_area,
        desc_px,
    })
}

/// A linear f64 axis with our own tick positions. (plotters' `WithKeyPoints` over
/// `RangedCoordf64` cannot take a label formatter in 0.3.7.)
#[derive(Clone)]
pub(crate) struct TickAxis {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl TickAxis {
    pub fn new(axis: &Axis) -> Self {
        Self {
            inner: (axis.lo..axis.hi).into(),
            bold: axis.ticks.clone(),
            light: axis.minor.clone(),
        }
    }
}

impl Ranged for TickAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// The chart type every renderer draws on.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<TickAxis, TickAxis>>;

/// Builds a chart whose plotting area is exactly `l.plot`.
pub(crate) fn build_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    l: &AxesLayout,
) -> Result<Chart<'a, DB>, DrawError> {
    let area = root.clone().shrink(
        (l.plot.x0 - l.y_area, l.plot.y0),
        (
            (l.plot.width() + l.y_area) as u32,
            (l.plot.height() + l.x_area) as u32,
        ),
    );
    Ok(ChartBuilder::on(&area)
        .x_label_area_size(l.x_area)
        .y_label_area_size(l.y_area)
        .build_cartesian_2d(TickAxis::new(&l.x), TickAxis::new(&l.y))?)
}

/// What every renderer draws first: the white background and the title, then the chart of the
/// layout `l` with its mesh (grid lines if `grid`, x then y), ticks and axis labels.
pub(crate) fn open_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    l: &AxesLayout,
    title: &str,
    (x_label, y_label): (&str, &str),
    grid: (bool, bool),
) -> Result<Chart<'a, DB>, DrawError> {
    draw_background_and_title(root, title)?;
    let mut chart = build_chart(root, l)?;
    draw_mesh(&mut chart, l, x_label, y_label, grid)?;
    Ok(chart)
}

/// Grid (if `grid`), axes, ticks with their labels, and the axis labels.
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    l: &AxesLayout,
    x_label: &str,
    y_label: &str,
    grid: (bool, bool),
) -> Result<(), DrawError> {
    let xf = |v: &f64| l.x.label_at(*v);
    let yf = |v: &f64| l.y.label_at(*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(l.x.ticks.len() + 1)
        .y_labels(l.y.ticks.len() + 1)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .bold_line_style(GRID)
        .light_line_style(MINOR_GRID)
        .axis_style(AXIS)
        .label_style(fonts::style(TICK_PX))
        .axis_desc_style(fonts::style(l.desc_px))
        .set_all_tick_mark_size(TICK);
    if !x_label.is_empty() {
        mesh.x_desc(x_label);
    }
    if !y_label.is_empty() {
        mesh.y_desc(y_label);
    }
    if !grid.0 {
        mesh.disable_x_mesh();
    }
    if !grid.1 {
        mesh.disable_y_mesh();
    }
    mesh.draw()?;
    Ok(())
}

/// A 1 px frame around the plotting area.
pub(crate) fn draw_border<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    l: &AxesLayout,
) -> Result<(), DrawError> {
    chart.plotting_area().draw(&Rectangle::new(
        [(l.x.lo, l.y.hi), (l.x.hi, l.y.lo)],
        AXIS.stroke_width(1),
    ))?;
    Ok(())
}

/// White background and the centred title.
pub(crate) fn draw_background_and_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(), DrawError> {
    root.fill(&WHITE)?;
    if !title.is_empty() {
        let w = root.dim_in_pixel().0 as i32;
        let size = fit_size(title, TITLE_PX, w - 2 * MARGIN);
        let style = fonts::style(size).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(title, &style, (w / 2, MARGIN))?;
    }
    Ok(())
}
