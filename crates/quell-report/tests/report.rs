//! The HTML report: escaping, table of contents, relative figure links, tables.

use quell_report::*;

fn sample_report() -> Report {
    Report {
        title: "<script>alert(1)</script> & co".into(),
        sections: vec![
            Section {
                heading: "Modes <1>".into(),
                paragraphs: vec!["ζ = 0.023 \"measured\"".into()],
                tables: vec![
                    Table::new("Frequencies", vec!["Mode".into(), "f".into()])
                        .with_row(vec![Cell::text("1"), Cell::number(2.3605, "Hz", 4)])
                        .with_row(vec![Cell::text("2"), Cell::number(7.6988, "Hz", 4)]),
                ],
                figures: vec![FigureRef::new("mode_1", "First mode")],
            },
            Section {
                heading: "Control".into(),
                figures: vec![FigureRef {
                    name: "tip_free".into(),
                    caption: "Tip displacement".into(),
                    alt: "Decay with and without control".into(),
                }],
                ..Section::default()
            },
        ],
    }
}

#[test]
fn all_text_is_escaped() {
    let html = sample_report().to_html().unwrap();
    assert!(!html.contains("<script>"));
    assert!(html.contains("<title>&lt;script&gt;alert(1)&lt;/script&gt; &amp; co</title>"));
    assert!(html.contains("Modes &lt;1&gt;"));
    assert!(html.contains("ζ = 0.023 &quot;measured&quot;"));
}

#[test]
fn table_of_contents_links_every_section() {
    let html = sample_report().to_html().unwrap();
    let toc_start = html.find("<nav class=\"toc\">").unwrap();
    let toc_end = html[toc_start..].find("</nav>").unwrap() + toc_start;
    let toc = &html[toc_start..toc_end];
    assert!(toc.contains("<a href=\"#sec-1\">Modes &lt;1&gt;</a>"));
    assert!(toc.contains("<a href=\"#sec-2\">Control</a>"));
    assert!(html.contains("<section id=\"sec-1\">") && html.contains("<section id=\"sec-2\">"));
    assert!(html.find("<section id=\"sec-1\">").unwrap() > toc_end);
}

#[test]
fn figures_are_relative_links_with_alt_text_and_running_numbers() {
    let html = sample_report().to_html().unwrap();
    assert!(html.contains("<img src=\"mode_1.png\" alt=\"First mode\""));
    assert!(html.contains("<a href=\"mode_1.svg\">SVG</a>"));
    assert!(html.contains("<img src=\"tip_free.png\" alt=\"Decay with and without control\""));
    assert!(html.contains("<strong>Figure 2.</strong> Tip displacement"));
    // Self-contained: no external stylesheet, script or remote URL.
    for bad in ["<link", "<script", "http://", "https://", "src=\"/", "href=\"/"] {
        assert!(!html.contains(bad), "{bad}");
    }
}

#[test]
fn numbers_carry_units_and_significant_digits() {
    let html = sample_report().to_html().unwrap();
    assert!(html.contains("<td class=\"num\">2.361\u{a0}Hz</td>"));
    assert!(html.contains("<caption>Table 1. Frequencies</caption>"));
}

#[test]
fn ragged_table_and_unsafe_figure_name_are_errors() {
    let mut r = sample_report();
    r.sections[0].tables[0].rows.push(vec![Cell::text("3")]);
    assert!(matches!(r.to_html(), Err(ReportError::TableShape { row: 2, .. })));
    let mut r = sample_report();
    r.sections[1].figures[0].name = "../etc/passwd".into();
    assert!(matches!(r.to_html(), Err(ReportError::InvalidFileName { .. })));
}

#[test]
fn link_cells_are_escaped_anchors() {
    let report = Report {
        title: "index".into(),
        sections: vec![Section {
            heading: "Runs".into(),
            tables: vec![
                Table::new("Reports", vec!["Run".into()])
                    .with_row(vec![Cell::link("a & b", "a/report.html?x=\"1\"")]),
            ],
            ..Section::default()
        }],
    };
    let html = report.to_html().unwrap();
    assert!(
        html.contains("<td><a href=\"a/report.html?x=&quot;1&quot;\">a &amp; b</a></td>"),
        "{html}"
    );
    assert_eq!(Cell::link("t", "h").display(), "t");
    assert!(!Cell::link("1", "h").is_number());
}
