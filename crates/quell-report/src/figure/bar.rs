//! Grouped bar charts: one group of bars per category, one bar per series (e.g. the 3 %
//! settling time of each controller in each test).

use super::{FigureSize, SeriesColor, check_finite, check_len, empty};
use crate::error::ReportError;
use serde::{Deserialize, Serialize};

/// A grouped bar chart. Categories run along the x axis; each series contributes one bar to
/// every category, coloured from the palette and named in the legend.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BarFigure {
    /// Title drawn above the plot.
    pub title: String,
    /// Label under the category axis (may be empty).
    pub x_label: String,
    /// Value-axis label with its unit, e.g. "Settling time (s)".
    pub y_label: String,
    /// Category names along the x axis.
    pub categories: Vec<String>,
    /// One entry per bar colour.
    pub series: Vec<BarSeries>,
    /// Fixed value-axis range; `None` spans zero and the data with a 10 % margin.
    pub y_range: Option<(f64, f64)>,
    /// Write each bar's value above it (3 significant digits).
    pub show_values: bool,
    /// Output size.
    pub size: FigureSize,
}

/// The bars of one colour, one value per category.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BarSeries {
    /// Legend entry.
    pub label: String,
    /// One value per category.
    pub values: Vec<f64>,
    /// Bar colour (default: the palette entry of the series' position).
    #[serde(default)]
    pub color: SeriesColor,
}

impl BarSeries {
    /// A labelled set of values.
    pub fn new(label: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            values,
            color: SeriesColor::Auto,
        }
    }

    /// Replaces the colour (builder style).
    pub fn with_color(mut self, color: SeriesColor) -> Self {
        self.color = color;
        self
    }
}

impl BarFigure {
    pub(crate) fn validate(&self) -> Result<(), ReportError> {
        let fig = self.title.as_str();
        if self.categories.is_empty() {
            return Err(empty(fig, "categories"));
        }
        if self.series.is_empty() {
            return Err(empty(fig, "series"));
        }
        for s in &self.series {
            check_len(fig, &s.label, &s.values, self.categories.len())?;
            check_finite(fig, &s.label, &s.values)?;
        }
        if let Some(r) = self.y_range {
            super::check_range(fig, "y", r, false)?;
        }
        Ok(())
    }
}
