//! The HTML report: one self-contained page (inline CSS, no scripts, no external assets)
//! with a table of contents, numbered sections, tables, and figures referenced by relative
//! path to the PNG/SVG files written beside it. All text is HTML-escaped.

use crate::error::ReportError;
use crate::names::check_file_name;
use crate::table::{Cell, Table};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// A report: a title and numbered sections.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Page title and main heading.
    pub title: String,
    /// Sections in order.
    pub sections: Vec<Section>,
}

/// One section: paragraphs, then tables, then figures.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Section heading (listed in the table of contents).
    pub heading: String,
    /// Plain-text paragraphs.
    pub paragraphs: Vec<String>,
    /// Tables.
    pub tables: Vec<Table>,
    /// Figures written beside the report.
    pub figures: Vec<FigureRef>,
}

/// A figure written by `OutputFolder::write_figure(name, …)`: the page shows `name.png` and
/// links to `name.svg` and `name.png`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FigureRef {
    /// File stem of the figure files.
    pub name: String,
    /// Caption below the figure.
    pub caption: String,
    /// Alternative text; the caption is used when empty.
    pub alt: String,
}

impl FigureRef {
    /// A figure reference with caption (also used as alt text).
    pub fn new(name: impl Into<String>, caption: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            caption: caption.into(),
            alt: String::new(),
        }
    }
}

/// Escapes `&`, `<`, `>`, `"` and `'` for HTML text and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const CSS: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'Helvetica Neue',Arial,sans-serif;\
max-width:960px;margin:2rem auto;padding:0 1.2rem;color:#222;line-height:1.5;background:#fff}\
h1{font-size:1.8rem;border-bottom:2px solid #0072b2;padding-bottom:.3rem}\
h2{font-size:1.35rem;margin-top:2.2rem;border-bottom:1px solid #ddd;padding-bottom:.2rem}\
nav.toc{background:#f6f8fa;border:1px solid #e1e4e8;border-radius:6px;padding:.6rem 1.2rem;margin:1rem 0 2rem}\
nav.toc h2{font-size:1.05rem;margin:.3rem 0;border:none}\
nav.toc ol{margin:.2rem 0;padding-left:1.4rem}\
a{color:#0072b2}\
figure{margin:1.4rem 0;text-align:center}\
figure img{max-width:100%;height:auto;border:1px solid #e1e4e8}\
figcaption{font-size:.92rem;color:#444;margin-top:.4rem}\
figcaption .files{white-space:nowrap;margin-left:.4rem}\
table{border-collapse:collapse;margin:1rem 0;font-size:.94rem}\
caption{caption-side:top;text-align:left;font-weight:600;padding-bottom:.3rem}\
th,td{border:1px solid #d0d7de;padding:.3rem .7rem;text-align:left}\
th{background:#f6f8fa}\
tbody tr:nth-child(even){background:#fafbfc}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
";

impl Report {
    /// The complete `report.html` document.
    pub fn to_html(&self) -> Result<String, ReportError> {
        let title = escape_html(&self.title);
        let mut html = String::new();
        html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        html.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        html.push_str("<meta name=\"generator\" content=\"quell-report\">\n");
        let _ = writeln!(
            html,
            "<title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>"
        );
        let _ = writeln!(html, "<h1>{title}</h1>");
        html.push_str(&self.toc());
        let mut counters = Counters::default();
        for (i, section) in self.sections.iter().enumerate() {
            html.push_str(&section.to_html(i + 1, &mut counters)?);
        }
        html.push_str("</body>\n</html>\n");
        Ok(html)
    }

    fn toc(&self) -> String {
        let mut toc = String::from("<nav class=\"toc\">\n<h2>Contents</h2>\n<ol>\n");
        for (i, s) in self.sections.iter().enumerate() {
            let _ = writeln!(
                toc,
                "<li><a href=\"#{}\">{}</a></li>",
                section_id(i + 1),
                escape_html(&s.heading)
            );
        }
        toc.push_str("</ol>\n</nav>\n");
        toc
    }
}

/// The anchor of section `number` (1-based).
fn section_id(number: usize) -> String {
    format!("sec-{number}")
}

/// Running figure and table numbers across sections.
#[derive(Default)]
struct Counters {
    figures: usize,
    tables: usize,
}

impl Section {
    fn to_html(&self, number: usize, counters: &mut Counters) -> Result<String, ReportError> {
        let mut html = String::new();
        let _ = writeln!(
            html,
            "<section id=\"{}\">\n<h2>{number}. {}</h2>",
            section_id(number),
            escape_html(&self.heading)
        );
        for p in &self.paragraphs {
            let _ = writeln!(html, "<p>{}</p>", escape_html(p));
        }
        for t in &self.tables {
            counters.tables += 1;
            html.push_str(&table_html(t, counters.tables)?);
        }
        for f in &self.figures {
            counters.figures += 1;
            html.push_str(&figure_html(f, counters.figures)?);
        }
        html.push_str("</section>\n");
        Ok(html)
    }
}

fn table_html(t: &Table, number: usize) -> Result<String, ReportError> {
    t.validate()?;
    let mut html = format!("<table id=\"table-{number}\">\n");
    let _ = writeln!(
        html,
        "<caption>Table {number}. {}</caption>",
        escape_html(&t.title)
    );
    html.push_str("<thead><tr>");
    for c in &t.columns {
        let _ = write!(html, "<th scope=\"col\">{}</th>", escape_html(c));
    }
    html.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        html.push_str("<tr>");
        for cell in row {
            let class = if cell.is_number() { " class=\"num\"" } else { "" };
            match cell {
                Cell::Link { text, href } => {
                    let _ = write!(
                        html,
                        "<td><a href=\"{}\">{}</a></td>",
                        escape_html(href),
                        escape_html(text)
                    );
                }
                _ => {
                    let _ = write!(html, "<td{class}>{}</td>", escape_html(&cell.display()));
                }
            }
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody>\n</table>\n");
    Ok(html)
}

fn figure_html(f: &FigureRef, number: usize) -> Result<String, ReportError> {
    check_file_name(&f.name)?;
    let name = escape_html(&f.name);
    let alt = [&f.alt, &f.caption, &f.name]
        .into_iter()
        .find(|s| !s.is_empty())
        .map_or_else(String::new, |s| escape_html(s));
    Ok(format!(
        "<figure id=\"fig-{number}\">\n<img src=\"{name}.png\" alt=\"{alt}\" loading=\"lazy\">\n\
         <figcaption><strong>Figure {number}.</strong> {} \
         <span class=\"files\">[<a href=\"{name}.svg\">SVG</a> · <a href=\"{name}.png\">PNG</a>]</span>\
         </figcaption>\n</figure>\n",
        escape_html(&f.caption)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_quotes() {
        assert_eq!(
            escape_html("<script>alert('x&y')</script>\""),
            "&lt;script&gt;alert(&#39;x&amp;y&#39;)&lt;/script&gt;&quot;"
        );
    }
}
