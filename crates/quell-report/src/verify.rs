//! Offline check of a written report folder: every local `src=`/`href=` in `report.html` (or
//! another page) must name an existing file inside the folder that decodes (PNG fully decoded, SVG
//! well-formed XML with an `<svg>` root, JSON parsed), and every `#anchor` must have an id.

use crate::error::ReportError;
use quick_xml::events::Event;
use std::collections::HashSet;
use std::fs;
use std::path::{Component, Path};

/// Checks `dir/report.html` and everything it references.
pub fn verify_report(dir: impl AsRef<Path>) -> Result<(), ReportError> {
    verify_page(dir.as_ref().join("report.html"))
}

/// Checks the HTML page at `page` and everything it references, relative to its folder (e.g.
/// an index page linking the reports in its subfolders).
pub fn verify_page(page: impl AsRef<Path>) -> Result<(), ReportError> {
    let report = page.as_ref().to_path_buf();
    let dir = report.parent().unwrap_or(Path::new("."));
    let html = fs::read_to_string(&report).map_err(|e| ReportError::io(&report, e))?;
    let ids: HashSet<String> = attribute_values(&html, "id").into_iter().collect();
    let mut references = attribute_values(&html, "src");
    references.extend(attribute_values(&html, "href"));
    for reference in references {
        if let Some(anchor) = reference.strip_prefix('#') {
            if !ids.contains(anchor) {
                return Err(ReportError::BrokenAnchor {
                    report: report.clone(),
                    anchor: anchor.to_owned(),
                });
            }
            continue;
        }
        if is_remote(&reference) {
            continue;
        }
        let local = reference.split(['?', '#']).next().unwrap_or_default();
        let rel = Path::new(local);
        let escapes = rel
            .components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
        if escapes || local.is_empty() {
            return Err(ReportError::UnsafeReference {
                report: report.clone(),
                reference,
            });
        }
        let path = dir.join(rel);
        if !path.is_file() {
            return Err(ReportError::MissingAsset {
                report: report.clone(),
                reference,
            });
        }
        check_decodes(&path)?;
    }
    Ok(())
}

/// A reference with a URL scheme (`https:`, `data:`, `mailto:` …) is not a local file.
fn is_remote(reference: &str) -> bool {
    match reference.find(':') {
        Some(i) => {
            let scheme = &reference[..i];
            !scheme.is_empty()
                && scheme
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
        }
        None => false,
    }
}

/// Values of every `name="…"` or `name='…'` attribute, entity-decoded.
fn attribute_values(html: &str, name: &str) -> Vec<String> {
    let lower = html.to_ascii_lowercase();
    let needle = format!("{name}=");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(pos) = lower[from..].find(&needle) {
        let start = from + pos;
        from = start + needle.len();
        let preceded_by_space = lower[..start]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_ascii_whitespace());
        let quote = html[from..].chars().next();
        let (true, Some(q @ ('"' | '\''))) = (preceded_by_space, quote) else {
            continue;
        };
        let value_start = from + 1;
        if let Some(len) = html[value_start..].find(q) {
            out.push(unescape(&html[value_start..value_start + len]));
            from = value_start + len + 1;
        }
    }
    out
}

fn unescape(value: &str) -> String {
    value
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

fn check_decodes(path: &Path) -> Result<(), ReportError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let bytes = fs::read(path).map_err(|e| ReportError::io(path, e))?;
    let corrupt = |reason: String| ReportError::CorruptAsset {
        path: path.to_owned(),
        reason,
    };
    match ext.as_str() {
        "png" => decode_png(&bytes).map(|_| ()).map_err(corrupt),
        "svg" => {
            let text = std::str::from_utf8(&bytes).map_err(|e| corrupt(e.to_string()))?;
            check_svg(text).map_err(corrupt)
        }
        "json" => serde_json::from_slice::<serde_json::Value>(&bytes)
            .map(|_| ())
            .map_err(|e| corrupt(e.to_string())),
        _ => Ok(()),
    }
}

/// Fully decodes a PNG image; returns its (width, height).
pub(crate) fn decode_png(bytes: &[u8]) -> Result<(u32, u32), String> {
    let mut reader = png::Decoder::new(bytes).read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    Ok((info.width, info.height))
}

/// Checks that `text` is well-formed XML whose root element is `<svg>`.
pub(crate) fn check_svg(text: &str) -> Result<(), String> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut depth = 0_usize;
    let mut root: Option<String> = None;
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(e) => {
                if depth == 0 {
                    if root.is_some() {
                        return Err("more than one root element".to_owned());
                    }
                    root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned());
                }
                depth += 1;
            }
            Event::Empty(e) if depth == 0 => {
                root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned());
            }
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Eof => break,
            _ => {}
        }
    }
    match (depth, root.as_deref()) {
        (0, Some("svg")) => Ok(()),
        (0, Some(other)) => Err(format!("root element is <{other}>, not <svg>")),
        (0, None) => Err("no root element".to_owned()),
        _ => Err("unclosed elements at end of file".to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attributes_are_found_with_either_quote() {
        let html = r##"<a href="#sec-1">x</a><img src='a&amp;b.png' alt="y"><p data-src="no">"##;
        assert_eq!(attribute_values(html, "href"), ["#sec-1"]);
        assert_eq!(attribute_values(html, "src"), ["a&b.png"]);
    }

    #[test]
    fn svg_check_rejects_truncated_and_foreign_documents() {
        assert!(check_svg("<svg xmlns=\"http://www.w3.org/2000/svg\"><g></g></svg>").is_ok());
        assert!(check_svg("<svg><g></svg>").is_err());
        assert!(check_svg("<svg><g>").is_err());
        assert!(check_svg("<html></html>").is_err());
        assert!(check_svg("").is_err());
    }

    #[test]
    fn schemes_are_remote_and_paths_are_not() {
        assert!(is_remote("https://example.org/a.png"));
        assert!(is_remote("data:image/png;base64,AAAA"));
        assert!(!is_remote("fig.png"));
        assert!(!is_remote("sub/fig.png"));
    }
}
