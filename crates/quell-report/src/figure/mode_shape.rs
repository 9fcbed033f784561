//! Mode-shape figures: the out-of-plane displacement of a plate mode on its node grid,
//! drawn as a filled contour map with the nodal lines and the natural frequency in the title.

use super::field::{check_grid, validate_overlays};
use super::{ColorMap, FigureSize, Overlay, PlaneExtent, check_finite};
use crate::error::ReportError;
use serde::{Deserialize, Serialize};

/// A mode shape sampled at the nodes of a regular grid.
///
/// `values[j * nx + i]` is the displacement at node `i` (along x, from `extent.x_min`) in
/// node row `j` (along y, from `extent.y_min`). The scale is arbitrary: the map is normalised
/// by the largest magnitude (or by `peak_magnitude`, to share one scale between the figures of
/// several panels of one mode) and its colour bar runs from −1 to 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeShapeFigure {
    /// Title; the frequency is appended, e.g. "Mode 1 (2.361 Hz)".
    pub title: String,
    /// Natural frequency in Hz.
    pub frequency_hz: f64,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// Colour-bar label, e.g. "Normalised out-of-plane displacement".
    pub colorbar_label: String,
    /// Number of nodes along x (at least 2).
    pub nx: usize,
    /// Number of nodes along y (at least 2).
    pub ny: usize,
    /// Nodal displacements, row-major with x fastest, `nx * ny` of them.
    pub values: Vec<f64>,
    /// The rectangle spanned by the nodes.
    pub extent: PlaneExtent,
    /// Number of filled contour bands between −1 and 1 (clamped to 2..=64).
    pub levels: usize,
    /// Colour map (diverging by default).
    pub color_map: ColorMap,
    /// Outlines drawn on top.
    pub overlays: Vec<Overlay>,
    /// The magnitude mapped to ±1; `None` uses the largest |value| of this figure. Larger
    /// magnitudes are clamped to the colour-bar ends.
    #[serde(default)]
    pub peak_magnitude: Option<f64>,
    /// Output size.
    pub size: FigureSize,
}

impl Default for ModeShapeFigure {
    fn default() -> Self {
        Self {
            title: String::new(),
            frequency_hz: 0.0,
            x_label: String::new(),
            y_label: String::new(),
            colorbar_label: "Normalised displacement".to_owned(),
            nx: 0,
            ny: 0,
            values: Vec::new(),
            extent: PlaneExtent::default(),
            levels: 16,
            color_map: ColorMap::BlueWhiteRed,
            overlays: Vec::new(),
            peak_magnitude: None,
            size: FigureSize::default(),
        }
    }
}

impl ModeShapeFigure {
    /// The title with the frequency appended.
    pub fn full_title(&self) -> String {
        let f = crate::format::significant(self.frequency_hz, 4);
        if self.title.is_empty() {
            format!("{f} Hz")
        } else {
            format!("{} ({f} Hz)", self.title)
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ReportError> {
        let fig = self.title.as_str();
        check_grid(fig, self.nx, self.ny, 2, self.values.len())?;
        check_finite(fig, "values", &self.values)?;
        check_finite(fig, "frequency_hz", &[self.frequency_hz])?;
        self.extent.validate(fig)?;
        if let Some(peak) = self.peak_magnitude
            && !(peak.is_finite() && peak > 0.0)
        {
            return Err(ReportError::NonFinite {
                figure: fig.to_owned(),
                item: "peak_magnitude (must be finite and > 0)".to_owned(),
                index: 0,
                value: peak,
            });
        }
        validate_overlays(fig, &self.overlays)
    }
}
