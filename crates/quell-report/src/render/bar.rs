//! Drawing of grouped bar charts: categories at integer x positions, one coloured bar per
//! series inside each group, optional value labels, a zero line and the legend.

use super::DrawError;
use super::axes::{self, AxesRequest, Chart};
use super::fonts::{self, TICK_PX};
use super::palette::series_color;
use super::ticks::{self, Axis};
use crate::figure::BarFigure;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Fraction of a category slot covered by its group of bars.
const GROUP_WIDTH: f64 = 0.8;

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &BarFigure,
) -> Result<(), DrawError> {
    let n = fig.categories.len();
    let categories = fig.categories.clone();
    let x_axis = move |_: usize| {
        let ticks = (0..n).map(|i| i as f64).collect();
        Axis::labelled(-0.5, n as f64 - 0.5, ticks, categories.clone())
    };
    let (y0, y1) = value_range(fig);
    let y_axis = move |target: usize| ticks::linear(y0, y1, target);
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
    let mut chart = axes::open_chart(root, &l, &fig.title, labels, (false, true))?;
    let bar_w = GROUP_WIDTH / fig.series.len() as f64;
    for (k, s) in fig.series.iter().enumerate() {
        let color = series_color(s.color, k);
        let left = |i: usize| i as f64 - GROUP_WIDTH / 2.0 + k as f64 * bar_w;
        let bars = s.values.iter().enumerate().map(|(i, &v)| {
            let top = v.clamp(y0, y1);
            let base = 0.0_f64.clamp(y0, y1);
            Rectangle::new([(left(i), top), (left(i) + bar_w, base)], color.filled())
        });
        let anno = chart.draw_series(bars)?;
        if !s.label.is_empty() {
            anno.label(s.label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.filled()));
        }
        if fig.show_values {
            draw_values(&mut chart, &s.values, left, bar_w, (y0, y1))?;
        }
    }
    if y0 < 0.0 && y1 > 0.0 {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(l.x.lo, 0.0), (l.x.hi, 0.0)],
            axes::AXIS.stroke_width(1),
        )))?;
    }
    axes::draw_border(&mut chart, &l)?;
    if fig.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(12)
            .legend_area_size(28)
            .label_font(fonts::style(TICK_PX))
            .background_style(WHITE.mix(0.9))
            .border_style(axes::GRID.stroke_width(1))
            .draw()?;
    }
    Ok(())
}

/// Zero and the data, with a 10 % margin beyond the data (or the fixed range); with a
/// legend, enough headroom that the tallest bar stays below it.
fn value_range(fig: &BarFigure) -> (f64, f64) {
    if let Some(r) = fig.y_range {
        return r;
    }
    let values = fig.series.iter().flat_map(|s| s.values.iter().copied());
    let (lo, hi) = values.fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
    let (plo, mut phi) = ticks::padded(lo, hi, 0.1);
    let labelled = fig.series.iter().filter(|s| !s.label.is_empty()).count();
    if labelled > 0 && hi > 0.0 {
        let line_h = f64::from(fonts::text_size("Xg", TICK_PX).1 + 8);
        let legend_h = labelled as f64 * line_h + 40.0;
        let plot_h = f64::from(fig.size.height_px) - 150.0;
        let frac = (legend_h / plot_h).clamp(0.0, 0.5);
        let span = hi - lo.min(0.0);
        phi = phi.max(lo.min(0.0) + span / (1.0 - frac));
    }
    (
        if lo < 0.0 { plo } else { 0.0 },
        if hi > 0.0 || lo >= 0.0 { phi } else { 0.0 },
    )
}

fn draw_values<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    values: &[f64],
    left: impl Fn(usize) -> f64,
    bar_w: f64,
    (y0, y1): (f64, f64),
) -> Result<(), DrawError> {
    let labels = values.iter().enumerate().map(|(i, &v)| {
        let text = crate::format::significant(v, 3);
        let (dy, vpos) = if v >= 0.0 {
            (-4, VPos::Bottom)
        } else {
            (4, VPos::Top)
        };
        let style = fonts::style(TICK_PX - 2.0).pos(Pos::new(HPos::Center, vpos));
        EmptyElement::at((left(i) + bar_w / 2.0, v.clamp(y0, y1))) + Text::new(text, (0, dy), style)
    });
    chart.draw_series(labels)?;
    Ok(())
}
