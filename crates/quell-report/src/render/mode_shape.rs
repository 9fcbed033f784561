//! Drawing of mode shapes: nodal values normalised by their largest magnitude (or a given one,
//! clamped to ±1), bilinearly
//! interpolated onto a fine raster and quantised into filled contour bands, with the nodal
//! lines (zero level, by marching squares on the node grid) drawn on top.

use super::DrawError;
use super::axes::Chart;
use super::field::{Bands, MapSpec, draw_map};
use crate::figure::ModeShapeFigure;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Normalised magnitudes below this count as zero when tracing nodal lines (suppresses
/// round-off lines along clamped edges).
const ZERO_TOL: f64 = 1e-6;
/// Nodal-line colour.
const NODAL: RGBColor = RGBColor(0x22, 0x22, 0x22);

/// A straight piece of a nodal line, from one point to another.
type Segment = ((f64, f64), (f64, f64));

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &ModeShapeFigure,
) -> Result<(), DrawError> {
    let levels = fig.levels.clamp(2, 64);
    let spec = MapSpec {
        title: fig.full_title(),
        x_label: &fig.x_label,
        y_label: &fig.y_label,
        colorbar_label: &fig.colorbar_label,
        extent: fig.extent,
        equal_aspect: true,
        size: fig.size,
        overlays: &fig.overlays,
        color_map: fig.color_map,
        value_range: (-1.0, 1.0),
        bands: Bands::Stepped(levels),
    };
    let (cols, rows) = raster_size(fig);
    let samples = normalised_raster(fig, cols, rows);
    let colors: Vec<RGBColor> = samples
        .iter()
        .map(|&w| {
            let band = ((w + 1.0) / 2.0 * levels as f64).floor();
            let band = (band.max(0.0) as usize).min(levels - 1);
            fig.color_map.color(band as f64 / (levels - 1) as f64)
        })
        .collect();
    let e = fig.extent;
    let to_plot = move |(i, j): (f64, f64)| {
        (
            e.x_min + (i + 0.5) / cols as f64 * (e.x_max - e.x_min),
            e.y_min + (j + 0.5) / rows as f64 * (e.y_max - e.y_min),
        )
    };
    let segments = zero_segments(&samples, cols, rows);
    draw_map(root, &spec, cols, rows, &colors, |chart, _| {
        draw_nodal_lines(chart, &segments, to_plot)
    })
}

/// About 3 px per raster sample, at least two samples per node interval, at most 400.
fn raster_size(fig: &ModeShapeFigure) -> (usize, usize) {
    let w = fig.size.width_px as usize / 3;
    let aspect = (fig.extent.y_max - fig.extent.y_min) / (fig.extent.x_max - fig.extent.x_min);
    let cols = w.clamp(2 * (fig.nx - 1), 400);
    let rows = ((cols as f64 * aspect).round() as usize).clamp(2 * (fig.ny - 1), 400);
    (cols, rows)
}

/// The shape divided by its largest (or the given peak) magnitude and clamped to ±1, sampled bilinearly at the centres of a
/// `cols × rows` raster (row-major from `y_min`); magnitudes below `ZERO_TOL` become 0.
fn normalised_raster(fig: &ModeShapeFigure, cols: usize, rows: usize) -> Vec<f64> {
    let peak = fig
        .peak_magnitude
        .unwrap_or_else(|| fig.values.iter().fold(0.0_f64, |a, v| a.max(v.abs())));
    let scale = if peak > 0.0 { 1.0 / peak } else { 0.0 };
    let grid = NodeGrid {
        nx: fig.nx,
        ny: fig.ny,
        values: &fig.values,
    };
    (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (c, r)))
        .map(|(c, r)| {
            let u = (c as f64 + 0.5) / cols as f64;
            let v = (r as f64 + 0.5) / rows as f64;
            let w = (grid.sample(u, v) * scale).clamp(-1.0, 1.0);
            if w.abs() < ZERO_TOL { 0.0 } else { w }
        })
        .collect()
}

fn draw_nodal_lines<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    segments: &[Segment],
    to_plot: impl Fn((f64, f64)) -> (f64, f64),
) -> Result<(), DrawError> {
    let style = NODAL.stroke_width(2);
    chart.draw_series(
        segments
            .iter()
            .map(|&(a, b)| PathElement::new(vec![to_plot(a), to_plot(b)], style)),
    )?;
    Ok(())
}

/// Nodal values on a regular grid, addressed in unit coordinates (u, v) ∈ [0, 1]².
struct NodeGrid<'a> {
    nx: usize,
    ny: usize,
    values: &'a [f64],
}

impl NodeGrid<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }

    /// Bilinear interpolation at (u, v).
    fn sample(&self, u: f64, v: f64) -> f64 {
        let (fu, fv) = (u * (self.nx - 1) as f64, v * (self.ny - 1) as f64);
        let i = (fu.floor() as usize).min(self.nx - 2);
        let j = (fv.floor() as usize).min(self.ny - 2);
        let (s, t) = (fu - i as f64, fv - j as f64);
        let (a, b) = (self.at(i, j), self.at(i + 1, j));
        let (c, d) = (self.at(i, j + 1), self.at(i + 1, j + 1));
        (1.0 - t) * ((1.0 - s) * a + s * b) + t * ((1.0 - s) * c + s * d)
    }
}

/// The boundary between positive and non-positive values of a `cols × rows` grid of
/// samples (marching squares), as segments in sample-index coordinates. Tracing on the
/// fine raster rather than on the nodes keeps a nodal line that runs through nodes, or meets
/// a clamped (all-zero) edge, straight.
fn zero_segments(values: &[f64], cols: usize, rows: usize) -> Vec<Segment> {
    let at = |i: usize, j: usize| values[j * cols + i];
    let mut out = Vec::new();
    for j in 0..rows.saturating_sub(1) {
        for i in 0..cols.saturating_sub(1) {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let mut crossings = Vec::with_capacity(4);
            for k in 0..4 {
                let (p, q) = (corners[k], corners[(k + 1) % 4]);
                let (a, b) = (at(p.0, p.1), at(q.0, q.1));
                if (a > 0.0) != (b > 0.0) {
                    let t = a / (a - b);
                    crossings.push((
                        p.0 as f64 + t * (q.0 as f64 - p.0 as f64),
                        p.1 as f64 + t * (q.1 as f64 - p.1 as f64),
                    ));
                }
            }
            if crossings.len() >= 2 {
                out.push((crossings[0], crossings[1]));
            }
            if crossings.len() == 4 {
                out.push((crossings[2], crossings[3]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_sampling_reproduces_a_bilinear_field() {
        // f(u, v) = 1 + 2u − 3v + 4uv is reproduced exactly by bilinear interpolation.
        let (nx, ny) = (4, 3);
        let f = |u: f64, v: f64| 1.0 + 2.0 * u - 3.0 * v + 4.0 * u * v;
        let values: Vec<f64> = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| f(i as f64 / 3.0, j as f64 / 2.0))
            .collect();
        let g = NodeGrid {
            nx,
            ny,
            values: &values,
        };
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.99, 0.7), (1.0, 1.0)] {
            assert!((g.sample(u, v) - f(u, v)).abs() < 1e-12);
        }
    }

    #[test]
    fn zero_line_of_a_linear_field_is_where_it_vanishes() {
        // w = i − 2.2 vanishes at i = 2.2 (linear interpolation is exact for it).
        let (cols, rows) = (5, 4);
        let values: Vec<f64> = (0..rows)
            .flat_map(|_| (0..cols).map(|i| i as f64 - 2.2))
            .collect();
        let segs = zero_segments(&values, cols, rows);
        assert_eq!(segs.len(), rows - 1);
        for (a, b) in segs {
            assert!((a.0 - 2.2).abs() < 1e-12 && (b.0 - 2.2).abs() < 1e-12);
        }
    }

    #[test]
    fn nodal_line_through_nodes_meeting_a_clamped_edge_stays_straight() {
        // w = x² (2y − 1) on a 5 × 5 node grid: zero on the node row y = 1/2 and on the
        // clamped edge x = 0, which carries round-off noise of ±1e-17.
        let (nx, ny) = (5, 5);
        let mut values: Vec<f64> = (0..ny)
            .flat_map(|j| {
                (0..nx).map(move |i| {
                    let (x, y) = (i as f64 / 4.0, j as f64 / 4.0);
                    x * x * (2.0 * y - 1.0)
                })
            })
            .collect();
        for j in 0..ny {
            values[j * nx] = if j % 2 == 0 { 1e-17 } else { -1e-17 };
        }
        let fig = ModeShapeFigure {
            nx,
            ny,
            values,
            ..ModeShapeFigure::default()
        };
        let (cols, rows) = (40, 40);
        let samples = normalised_raster(&fig, cols, rows);
        let segs = zero_segments(&samples, cols, rows);
        // Every piece lies between the two sample rows around y = 1/2 (index 19.5) and the
        // line spans the whole width.
        assert!(!segs.is_empty());
        for (a, b) in &segs {
            assert!(
                (a.1 - 19.5).abs() <= 0.5 && (b.1 - 19.5).abs() <= 0.5,
                "{a:?} {b:?}"
            );
        }
        let x_min = segs.iter().map(|s| s.0.0.min(s.1.0)).fold(f64::MAX, f64::min);
        let x_max = segs.iter().map(|s| s.0.0.max(s.1.0)).fold(f64::MIN, f64::max);
        assert!(x_min <= 1.0 && x_max >= 38.0, "{x_min} {x_max}");
    }
}
