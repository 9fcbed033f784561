//! quell-report: figures (SVG and PNG), tables and a self-contained HTML report, built from
//! plain data. Generic: it knows nothing about plates or controllers; the binary composes it
//! with the study results.
//!
//! - [`figure`]: the figure model ([`LineFigure`], [`BarFigure`], [`FieldFigure`],
//!   [`ModeShapeFigure`]) and its checks;
//! - [`render_svg`] / [`render_png`]: drawing with plotters and an embedded font;
//! - [`Table`], [`Report`]: tables and the HTML page;
//! - [`OutputFolder`]: the only file-writing part (atomic commit of a result folder);
//! - [`write_file_atomically`]: one file beside result folders (an index page);
//! - [`verify_report`] / [`verify_page`]: an offline check of a written folder or page.

pub mod error;
pub mod figure;
pub mod format;
mod html;
mod names;
mod output;
mod render;
mod table;
mod verify;

pub use error::ReportError;
pub use figure::{
    BarFigure, BarSeries, ColorMap, FieldFigure, Figure, FigureSize, LegendPosition, LineFigure, LineKind,
    Marker, ModeShapeFigure, Overlay, OverlayShape, PlaneExtent, Series, SeriesColor, SeriesStyle,
};
pub use html::{FigureRef, Report, Section, escape_html};
pub use output::{FigureFiles, OutputFolder, write_file_atomically};
pub use render::{FieldLayout, PixelRect, field_layout, palette_rgb, render_png, render_svg};
pub use table::{Cell, Table};
pub use verify::{verify_page, verify_report};
