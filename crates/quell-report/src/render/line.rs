//! Drawing of line figures: data mapped to plot coordinates (log10 on log axes), clipped,
//! decimated, thinned to pixel spacing, drawn with the series style, then the border and the legend.

use super::DrawError;
use super::axes::{self, AxesLayout, AxesRequest, Chart};
use super::fonts::{self, TICK_PX};
use super::palette::series_color;
use super::polyline::{Window, clip, decimate, split_runs, split_sharp_turns, thin_to_pixels};

/// Shortest segment drawn [px]: shorter ones may round to zero length in plotters.
const MIN_SEGMENT_PX: f64 = 1.5;
/// Largest turn drawn as one joint [rad] (120°): the inner corner of a joint stays within
/// twice the half-width of the line.
const MAX_TURN_RAD: f64 = 2.0 * std::f64::consts::FRAC_PI_3;
use super::ticks::{self, Axis};
use crate::figure::{LegendPosition, LineFigure, LineKind, Marker, Series};
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::DrawingErrorKind;

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &LineFigure,
) -> Result<(), DrawError> {
    let (xr, yr) = data_ranges(fig)?;
    let x_axis = axis_builder(xr, fig.log_x);
    let y_axis = axis_builder(yr, fig.log_y);
    let l = axes::layout(&AxesRequest {
        size: fig.size,
        title: &fig.title,
        x_label: &fig.x_label,
        y_label: &fig.y_label,
        x: &x_axis,
        y: &y_axis,
        reserve_right: 0,
    })?;
    let labels = (fig.x_label.as_str(), fig.y_label.as_str());
    let mut chart = axes::open_chart(root, &l, &fig.title, labels, (true, true))?;
    for (i, s) in fig.series.iter().enumerate() {
        draw_series(&mut chart, &l, fig, s, i)?;
    }
    axes::draw_border(&mut chart, &l)?;
    draw_legend(&mut chart, fig)?;
    Ok(())
}

/// Axis ranges in plot coordinates: the fixed ranges if given, else x spans the data and y
/// spans it with a 5 % margin (in decades on log axes).
/// An axis range `(lo, hi)` in plot coordinates.
type Span = (f64, f64);

fn data_ranges(fig: &LineFigure) -> Result<(Span, Span), DrawError> {
    let points = || {
        fig.series
            .iter()
            .flat_map(|s| s.x.iter().zip(&s.y).filter_map(|(&x, &y)| to_plot(fig, x, y)))
    };
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let fixed =
        |r: Option<(f64, f64)>, log: bool| r.map(|(a, b)| if log { (a.log10(), b.log10()) } else { (a, b) });
    let xr = fixed(fig.x_range, fig.log_x).unwrap_or_else(|| ticks::padded(x0, x1, 0.0));
    let yr = fixed(fig.y_range, fig.log_y).unwrap_or_else(|| ticks::padded(y0, y1, 0.05));
    for (lo, hi) in [xr, yr] {
        if !(hi - lo).is_finite() || hi - lo <= 1e-300 {
            return Err(DrawError(format!("axis span [{lo}, {hi}] cannot be drawn")));
        }
    }
    Ok((xr, yr))
}

fn axis_builder((lo, hi): (f64, f64), log: bool) -> impl Fn(usize) -> Axis {
    move |n| {
        if log {
            ticks::logarithmic(lo, hi, n)
        } else {
            ticks::linear(lo, hi, n)
        }
    }
}

/// The point in plot coordinates, or `None` if it cannot be shown on a log axis.
fn to_plot(fig: &LineFigure, x: f64, y: f64) -> Option<(f64, f64)> {
    let map = |v: f64, log: bool| match (log, v > 0.0) {
        (false, _) => Some(v),
        (true, true) => Some(v.log10()),
        (true, false) => None,
    };
    Some((map(x, fig.log_x)?, map(y, fig.log_y)?))
}

fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    l: &AxesLayout,
    fig: &LineFigure,
    s: &Series,
    position: usize,
) -> Result<(), DrawError> {
    let color = series_color(s.style.color, position);
    let window = Window {
        x0: l.x.lo,
        x1: l.x.hi,
        y0: l.y.lo,
        y1: l.y.hi,
    };
    let runs = split_runs(s.x.iter().zip(&s.y).map(|(&x, &y)| to_plot(fig, x, y)));
    let columns = l.plot.width().max(1) as usize;
    let px_per_unit = (
        f64::from(l.plot.width().max(1)) / (l.x.hi - l.x.lo),
        f64::from(l.plot.height().max(1)) / (l.y.hi - l.y.lo),
    );
    let pieces: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .flat_map(|run| clip(run, &window))
        .map(|p| decimate(p, l.x.lo, l.x.hi, columns))
        .map(|p| thin_to_pixels(p, px_per_unit, MIN_SEGMENT_PX))
        .flat_map(|p| split_sharp_turns(p, px_per_unit, MAX_TURN_RAD))
        .collect();
    let style = color.stroke_width(s.style.width_px);
    if s.style.width_px > 0 {
        for p in pieces.into_iter().filter(|p| p.len() > 1) {
            match s.style.line {
                LineKind::Solid => {
                    chart.draw_series(std::iter::once(PathElement::new(p, style)))?;
                }
                LineKind::Dashed => {
                    chart.draw_series(DashedLineSeries::new(p, 8, 5, style))?;
                }
                LineKind::Dotted => {
                    chart.draw_series(DashedLineSeries::new(p, 2, 4, style))?;
                }
                LineKind::None => {}
            }
        }
    }
    if s.style.marker != Marker::None {
        let inside: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .filter_map(|(&x, &y)| to_plot(fig, x, y))
                .filter(|&p| window.contains(p))
                .collect();
        draw_markers(chart, s.style.marker, &inside, 3 + s.style.width_px as i32, color)?;
    }
    if !s.label.is_empty() {
        let (line, mk, width) = (s.style.line, s.style.marker, s.style.width_px);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(s.label.as_str())
            .legend(move |at| legend_glyph(at, line, mk, width, color));
    }
    Ok(())
}

/// Markers of half-size `r` pixels at the points (plot coordinates).
fn draw_markers<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    kind: Marker,
    points: &[(f64, f64)],
    r: i32,
    color: RGBColor,
) -> Result<(), DrawError> {
    let fill = color.filled();
    let at = |p: &(f64, f64)| EmptyElement::at(*p);
    match kind {
        Marker::None => {}
        Marker::Square => {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Rectangle::new([(-r, -r), (r, r)], fill)),
            )?;
        }
        Marker::Triangle => {
            chart.draw_series(
                points
                    .iter()
                    .map(|p| at(p) + Polygon::new(vec![(0, -r - 1), (r, r), (-r, r)], fill)),
            )?;
        }
        Marker::Cross => {
            let stroke = color.stroke_width(2);
            chart.draw_series(points.iter().map(|p| {
                at(p)
                    + PathElement::new(vec![(-r, -r), (r, r)], stroke)
                    + PathElement::new(vec![(-r, r), (r, -r)], stroke)
            }))?;
        }
        Marker::Circle => {
            chart.draw_series(points.iter().map(|p| at(p) + Circle::new((0, 0), r, fill)))?;
        }
    }
    Ok(())
}

/// The legend sample: a 24 px stretch of the line with the marker in its middle.
fn legend_glyph(at: (i32, i32), line: LineKind, marker: Marker, width: u32, color: RGBColor) -> LegendGlyph {
    let segments: &[(i32, i32)] = match line {
        LineKind::Solid => &[(0, 24)],
        LineKind::Dashed => &[(0, 8), (13, 21)],
        LineKind::Dotted => &[(0, 2), (6, 8), (12, 14), (18, 20)],
        LineKind::None => &[],
    };
    LegendGlyph {
        at,
        segments: if width > 0 { segments.to_vec() } else { Vec::new() },
        marker,
        width,
        color,
    }
}

/// A legend sample drawn directly in backend pixels.
struct LegendGlyph {
    at: (i32, i32),
    segments: Vec<(i32, i32)>,
    marker: Marker,
    width: u32,
    color: RGBColor,
}

impl<'a> PointCollection<'a, (i32, i32)> for &'a LegendGlyph {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for LegendGlyph {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let style = self.color.stroke_width(self.width.max(1));
        for &(a, b) in &self.segments {
            backend.draw_line((x + a, y), (x + b, y), &style)?;
        }
        let r = 3 + self.width as i32;
        let fill = self.color.filled();
        match self.marker {
            Marker::None => Ok(()),
            Marker::Square | Marker::Cross => {
                backend.draw_rect((x + 12 - r, y - r), (x + 12 + r, y + r), &fill, true)
            }
            Marker::Circle | Marker::Triangle => backend.draw_circle((x + 12, y), r as u32, &fill, true),
        }
    }
}

fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    fig: &LineFigure,
) -> Result<(), DrawError> {
    let position = match fig.legend {
        LegendPosition::Hidden => return Ok(()),
        LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
        LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
        LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
    };
    if fig.series.iter().all(|s| s.label.is_empty()) {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(position)
        .margin(12)
        .legend_area_size(34)
        .label_font(fonts::style(TICK_PX))
        .background_style(WHITE.mix(0.9))
        .border_style(axes::GRID.stroke_width(1))
        .draw()?;
    Ok(())
}
