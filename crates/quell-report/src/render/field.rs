//! Drawing of maps on a rectangle (field figures and, through the shared `MapSpec`, mode
//! shapes): layout with equal aspect and a colour bar, a raster of cells merged into runs,
//! outline overlays with labels, and the colour bar with its axis.

use super::DrawError;
use super::axes::{self, AxesLayout, AxesRequest, Chart, PixelRect};
use super::fonts::{self, LABEL_PX, TICK_PX};
use super::ticks::{self, Axis};
use crate::error::ReportError;
use crate::figure::{ColorMap, FieldFigure, FigureSize, Overlay, PlaneExtent};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Gap between the plot and the colour bar.
const CB_GAP: i32 = 26;
/// Width of the colour bar.
const CB_W: i32 = 22;
/// Colour-bar tick length (labels sit at twice this distance).
const CB_TICK: i32 = 5;
/// Number of strips of a continuous colour bar.
const CB_STRIPS: usize = 128;

/// Pixel geometry of a rendered field figure (for image maps and pixel tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldLayout {
    /// The map's plotting rectangle; `extent.x_min` is at `plot.x0`, `extent.y_max` at `plot.y0`.
    pub plot: PixelRect,
    /// The colour bar; the lowest value is at the bottom.
    pub colorbar: PixelRect,
}

/// The pixel layout `render_png` and `render_svg` use for `fig`.
pub fn field_layout(fig: &FieldFigure) -> Result<FieldLayout, ReportError> {
    crate::figure::Figure::Field(fig.clone()).validate()?;
    fonts::ensure_registered()?;
    let spec = MapSpec::from_field(fig);
    let m = map_layout(&spec).map_err(|DrawError(message)| ReportError::Render {
        figure: fig.title.clone(),
        message,
    })?;
    Ok(FieldLayout {
        plot: m.axes.plot,
        colorbar: m.colorbar,
    })
}

/// How the colour bar is painted.
#[derive(Debug, Clone, Copy)]
pub(super) enum Bands {
    /// A smooth gradient.
    Continuous,
    /// This many equal bands.
    Stepped(usize),
}

/// Everything a map needs besides its raster.
pub(super) struct MapSpec<'a> {
    pub title: String,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub colorbar_label: &'a str,
    pub extent: PlaneExtent,
    pub equal_aspect: bool,
    pub size: FigureSize,
    pub overlays: &'a [Overlay],
    pub color_map: ColorMap,
    pub value_range: (f64, f64),
    pub bands: Bands,
}

impl<'a> MapSpec<'a> {
    fn from_field(fig: &'a FieldFigure) -> Self {
        let (lo, hi) = fig.value_range.unwrap_or_else(|| {
            let lo = fig.values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = fig.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if hi > lo {
                (lo, hi)
            } else {
                ticks::padded(lo, hi, 0.0)
            }
        });
        Self {
            title: fig.title.clone(),
            x_label: &fig.x_label,
            y_label: &fig.y_label,
            colorbar_label: &fig.colorbar_label,
            extent: fig.extent,
            equal_aspect: fig.equal_aspect,
            size: fig.size,
            overlays: &fig.overlays,
            color_map: fig.color_map,
            value_range: (lo, hi),
            bands: Bands::Continuous,
        }
    }
}

pub(super) struct MapLayout {
    pub axes: AxesLayout,
    pub colorbar: PixelRect,
    cb_axis: Axis,
    cb_area: i32,
}

pub(super) fn map_layout(spec: &MapSpec) -> Result<MapLayout, DrawError> {
    let (vmin, vmax) = spec.value_range;
    let h = spec.size.height_px as i32;
    let cb_axis = ticks::linear(vmin, vmax, ((h - 140) / 60).max(3) as usize);
    let label_w = cb_axis
        .labels
        .iter()
        .map(|l| fonts::text_size(l, TICK_PX).0)
        .max()
        .unwrap_or(0);
    let desc = if spec.colorbar_label.is_empty() {
        0
    } else {
        fonts::text_size("Xg", LABEL_PX).1 + 10
    };
    let cb_area = 2 * CB_TICK + label_w + 8 + desc;
    let e = spec.extent;
    let x_axis = move |n: usize| ticks::linear(e.x_min, e.x_max, n);
    let y_axis = move |n: usize| ticks::linear(e.y_min, e.y_max, n);
    let mut axes = axes::layout(&AxesRequest {
        size: spec.size,
        title: &spec.title,
        x_label: spec.x_label,
        y_label: spec.y_label,
        x: &x_axis,
        y: &y_axis,
        reserve_right: CB_GAP + CB_W + cb_area,
    })?;
    if spec.equal_aspect {
        equalize(&mut axes, &e);
    }
    let p = axes.plot;
    let colorbar = PixelRect {
        x0: p.x1 + CB_GAP,
        y0: p.y0,
        x1: p.x1 + CB_GAP + CB_W,
        y1: p.y1,
    };
    Ok(MapLayout {
        axes,
        colorbar,
        cb_axis,
        cb_area,
    })
}

/// Shrinks the plot to the extent's aspect ratio, centred in the space it had, and re-ticks.
fn equalize(l: &mut AxesLayout, e: &PlaneExtent) {
    let aspect = (e.x_max - e.x_min) / (e.y_max - e.y_min);
    let (w, h) = (l.plot.width(), l.plot.height());
    if f64::from(w) > f64::from(h) * aspect {
        let nw = ((f64::from(h) * aspect).round() as i32).max(20);
        let shift = (w - nw) / 2;
        l.plot.x0 += shift;
        l.plot.x1 = l.plot.x0 + nw;
        l.x = ticks::linear(e.x_min, e.x_max, (nw / 110).max(2) as usize);
    } else {
        let nh = ((f64::from(w) / aspect).round() as i32).max(20);
        let shift = (h - nh) / 2;
        l.plot.y0 += shift;
        l.plot.y1 = l.plot.y0 + nh;
        l.y = ticks::linear(e.y_min, e.y_max, (nh / 60).max(2) as usize);
    }
}

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &FieldFigure,
) -> Result<(), DrawError> {
    let spec = MapSpec::from_field(fig);
    let (vmin, vmax) = spec.value_range;
    let colors: Vec<RGBColor> = fig
        .values
        .iter()
        .map(|&v| fig.color_map.color((v - vmin) / (vmax - vmin)))
        .collect();
    draw_map(root, &spec, fig.nx, fig.ny, &colors, |_, _| Ok(()))
}

/// Draws a complete map: frame, raster (`cols × rows` colours, row-major from `y_min`),
/// `extra` drawing on the plot (nodal lines), overlays, border and colour bar.
pub(super) fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &MapSpec,
    cols: usize,
    rows: usize,
    colors: &[RGBColor],
    extra: impl FnOnce(&mut Chart<DB>, &AxesLayout) -> Result<(), DrawError>,
) -> Result<(), DrawError> {
    let m = map_layout(spec)?;
    let labels = (spec.x_label, spec.y_label);
    let mut chart = axes::open_chart(root, &m.axes, &spec.title, labels, (false, false))?;
    draw_raster(&mut chart, &spec.extent, cols, rows, colors)?;
    extra(&mut chart, &m.axes)?;
    draw_overlays(&mut chart, spec.overlays)?;
    axes::draw_border(&mut chart, &m.axes)?;
    draw_colorbar(root, spec, &m)
}

/// Cells as filled rectangles, with runs of equal colour along x merged into one.
fn draw_raster<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    e: &PlaneExtent,
    cols: usize,
    rows: usize,
    colors: &[RGBColor],
) -> Result<(), DrawError> {
    let dx = (e.x_max - e.x_min) / cols as f64;
    let dy = (e.y_max - e.y_min) / rows as f64;
    let mut rects = Vec::new();
    for j in 0..rows {
        let row = &colors[j * cols..(j + 1) * cols];
        let mut i = 0;
        while i < cols {
            let mut k = i + 1;
            while k < cols && row[k] == row[i] {
                k += 1;
            }
            let (x0, x1) = (e.x_min + i as f64 * dx, e.x_min + k as f64 * dx);
            let (y0, y1) = (e.y_min + j as f64 * dy, e.y_min + (j + 1) as f64 * dy);
            rects.push(Rectangle::new([(x0, y1), (x1, y0)], row[i].filled()));
            i = k;
        }
    }
    chart.draw_series(rects)?;
    Ok(())
}

/// Closed outlines (white halo under a black line) and their labels on a white box.
fn draw_overlays<DB: DrawingBackend>(chart: &mut Chart<DB>, overlays: &[Overlay]) -> Result<(), DrawError> {
    for o in overlays {
        let mut ring = o.shape.vertices();
        ring.push(ring[0]);
        chart.draw_series([
            PathElement::new(ring.clone(), WHITE.stroke_width(4)),
            PathElement::new(ring, BLACK.stroke_width(2)),
        ])?;
    }
    for o in overlays.iter().filter(|o| !o.label.is_empty()) {
        draw_overlay_label(chart, o)?;
    }
    Ok(())
}

/// The label on a white box: centred in the shape if it fits comfortably, otherwise just
/// above it (below it if the shape touches the top of the plot).
fn draw_overlay_label<DB: DrawingBackend>(chart: &mut Chart<DB>, o: &Overlay) -> Result<(), DrawError> {
    let v = o.shape.vertices();
    let px: Vec<(i32, i32)> = v.iter().map(|p| chart.backend_coord(p)).collect();
    let (x0, x1) = (px.iter().map(|p| p.0).min(), px.iter().map(|p| p.0).max());
    let (y0, y1) = (px.iter().map(|p| p.1).min(), px.iter().map(|p| p.1).max());
    let (Some(x0), Some(x1), Some(y0), Some(y1)) = (x0, x1, y0, y1) else {
        return Ok(());
    };
    let size = TICK_PX - 1.0;
    let (w, h) = fonts::text_size(&o.label, size);
    let (bw, bh) = (w + 8, h + 6);
    let fits = f64::from(bw) < 0.8 * f64::from(x1 - x0) && f64::from(bh) < 0.8 * f64::from(y1 - y0);
    let plot_top = chart.plotting_area().get_pixel_range().1.start;
    let cx = (x0 + x1) / 2;
    let cy = if fits {
        (y0 + y1) / 2
    } else if y0 - 6 - bh >= plot_top {
        y0 - 6 - bh / 2
    } else {
        y1 + 6 + bh / 2
    };
    let n = v.len() as f64;
    let anchor = (
        v.iter().map(|p| p.0).sum::<f64>() / n,
        v.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let centre_px = chart.backend_coord(&anchor);
    let (dx, dy) = (cx - centre_px.0, cy - centre_px.1);
    let style = fonts::style(size).pos(Pos::new(HPos::Center, VPos::Center));
    let boxed = EmptyElement::at(anchor)
        + Rectangle::new(
            [(dx - bw / 2, dy - bh / 2), (dx + bw / 2, dy + bh / 2)],
            WHITE.mix(0.85).filled(),
        )
        + Text::new(o.label.clone(), (dx, dy), style);
    chart.draw_series(std::iter::once(boxed))?;
    Ok(())
}

/// The colour bar: strips (or bands) from the lowest value at the bottom, a frame, ticks and
/// the label on the right.
fn draw_colorbar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &MapSpec,
    m: &MapLayout,
) -> Result<(), DrawError> {
    let cb = m.colorbar;
    let area = root.clone().shrink(
        (cb.x0, cb.y0),
        ((cb.width() + m.cb_area) as u32, cb.height() as u32),
    );
    let (vmin, vmax) = spec.value_range;
    let y = axes::TickAxis::new(&m.cb_axis);
    let mut chart = ChartBuilder::on(&area)
        .right_y_label_area_size(m.cb_area)
        .build_cartesian_2d(axes::TickAxis::new(&ticks::linear(0.0, 1.0, 2)), y)?;
    let n = match spec.bands {
        Bands::Continuous => CB_STRIPS,
        Bands::Stepped(n) => n,
    };
    let step = (vmax - vmin) / n as f64;
    chart.draw_series((0..n).map(|k| {
        let t = if n > 1 { k as f64 / (n - 1) as f64 } else { 0.5 };
        let (lo, hi) = (vmin + k as f64 * step, vmin + (k + 1) as f64 * step);
        Rectangle::new([(0.0, hi), (1.0, lo)], spec.color_map.color(t).filled())
    }))?;
    let fmt = |v: &f64| m.cb_axis.label_at(*v);
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .disable_x_axis()
        .y_labels(m.cb_axis.ticks.len() + 1)
        .y_label_formatter(&fmt)
        .axis_style(axes::AXIS)
        .label_style(fonts::style(TICK_PX))
        .axis_desc_style(fonts::style(axes::fit_size(
            spec.colorbar_label,
            LABEL_PX,
            cb.height(),
        )))
        .set_all_tick_mark_size(CB_TICK);
    if !spec.colorbar_label.is_empty() {
        mesh.y_desc(spec.colorbar_label);
    }
    mesh.draw()?;
    chart.plotting_area().draw(&Rectangle::new(
        [(0.0, vmax), (1.0, vmin)],
        axes::AXIS.stroke_width(1),
    ))?;
    Ok(())
}
