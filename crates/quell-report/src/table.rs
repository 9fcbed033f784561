//! Tables of results: text and numeric cells, numbers formatted to a number of significant
//! digits with their unit, rendered to HTML by the report.

use crate::error::ReportError;
use crate::format;
use serde::{Deserialize, Serialize};

/// A titled table; every row has one cell per column.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Caption shown above the table.
    pub title: String,
    /// Column headers (put units in numeric cells, or in the header, e.g. "f (Hz)").
    pub columns: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<Cell>>,
}

/// One table cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Cell {
    /// Free text.
    Text {
        /// The text.
        text: String,
    },
    /// A number shown with `digits` significant digits and an optional unit.
    Number {
        /// The value (NaN shows as "NaN", infinities as "inf").
        value: f64,
        /// Unit appended after a no-break space (empty for none).
        unit: String,
        /// Significant digits (1..=17).
        digits: u8,
    },
    /// A link to a file beside the page (a relative path of plain names, checked by
    /// `verify_report`) or an anchor.
    Link {
        /// The text shown.
        text: String,
        /// The target, e.g. `single-board/report.html`.
        href: String,
    },
    /// Nothing.
    Empty,
}

impl Cell {
    /// A text cell.
    pub fn text(text: impl Into<String>) -> Self {
        Self::Text { text: text.into() }
    }

    /// A numeric cell.
    pub fn number(value: f64, unit: impl Into<String>, digits: u8) -> Self {
        Self::Number {
            value,
            unit: unit.into(),
            digits,
        }
    }

    /// A link cell.
    pub fn link(text: impl Into<String>, href: impl Into<String>) -> Self {
        Self::Link {
            text: text.into(),
            href: href.into(),
        }
    }

    /// The text shown for this cell.
    pub fn display(&self) -> String {
        match self {
            Self::Text { text } | Self::Link { text, .. } => text.clone(),
            Self::Number { value, unit, digits } => format::with_unit(*value, *digits, unit),
            Self::Empty => String::new(),
        }
    }

    /// True for numeric cells (right-aligned in the report).
    pub fn is_number(&self) -> bool {
        matches!(self, Self::Number { .. })
    }
}

impl Table {
    /// An empty table with the given columns.
    pub fn new(title: impl Into<String>, columns: Vec<String>) -> Self {
        Self {
            title: title.into(),
            columns,
            rows: Vec::new(),
        }
    }

    /// Appends a row (builder style); the shape is checked when the report is rendered.
    pub fn with_row(mut self, row: Vec<Cell>) -> Self {
        self.rows.push(row);
        self
    }

    /// Fails if a row does not have one cell per column.
    pub fn validate(&self) -> Result<(), ReportError> {
        for (row, cells) in self.rows.iter().enumerate() {
            if cells.len() != self.columns.len() {
                return Err(ReportError::TableShape {
                    table: self.title.clone(),
                    row,
                    expected: self.columns.len(),
                    found: cells.len(),
                });
            }
        }
        Ok(())
    }
}
