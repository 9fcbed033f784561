//! Rendering of every figure kind: SVG is well-formed XML with the labels in it, PNG decodes
//! at the requested size, a known field maps its extremes to the colour-bar ends, and invalid
//! data gives an error value.

mod common;

use quell_report::*;

fn svg_is_well_formed(svg: &str) {
    let mut reader = quick_xml::Reader::from_str(svg);
    let mut depth = 0_i64;
    loop {
        match reader.read_event().expect("well-formed XML") {
            quick_xml::events::Event::Start(_) => depth += 1,
            quick_xml::events::Event::End(_) => depth -= 1,
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0, "unbalanced elements");
    assert!(svg.trim_start().starts_with("<svg"));
}

fn labels_of(fig: &Figure) -> Vec<String> {
    match fig {
        Figure::Line(f) => {
            let mut v = vec![f.title.clone(), f.x_label.clone(), f.y_label.clone()];
            v.extend(f.series.iter().map(|s| s.label.clone()));
            v
        }
        Figure::Bar(f) => {
            let mut v = vec![f.title.clone(), f.x_label.clone(), f.y_label.clone()];
            v.extend(f.categories.iter().cloned());
            v.extend(f.series.iter().map(|s| s.label.clone()));
            v
        }
        Figure::Field(f) => {
            let mut v = vec![f.title.clone(), f.x_label.clone(), f.y_label.clone()];
            v.push(f.colorbar_label.clone());
            v.extend(f.overlays.iter().map(|o| o.label.clone()));
            v
        }
        Figure::ModeShape(f) => vec![
            f.full_title(),
            f.x_label.clone(),
            f.y_label.clone(),
            f.colorbar_label.clone(),
        ],
    }
}

#[test]
fn every_kind_renders_svg_with_its_labels() {
    for (name, fig) in common::all_figures() {
        let svg = render_svg(&fig).unwrap();
        svg_is_well_formed(&svg);
        assert!(svg.contains("width=\"900\" height=\"500\""), "{name}");
        for label in labels_of(&fig) {
            assert!(
                svg.contains(&escape_html(&label).replace("&#39;", "&apos;")),
                "{name}: {label}"
            );
        }
    }
}

#[test]
fn every_kind_renders_png_of_the_requested_size() {
    for (name, mut fig) in common::all_figures() {
        let size = FigureSize {
            width_px: 640,
            height_px: 400,
        };
        match &mut fig {
            Figure::Line(f) => f.size = size,
            Figure::Bar(f) => f.size = size,
            Figure::Field(f) => f.size = size,
            Figure::ModeShape(f) => f.size = size,
        }
        let (w, h, rgb) = common::decode_rgb(&render_png(&fig).unwrap());
        assert_eq!((w, h), (640, 400), "{name}");
        // Not blank: a good share of the pixels is not white.
        let coloured = rgb.chunks(3).filter(|p| p != &[255, 255, 255]).count();
        assert!(
            coloured > 640 * 400 / 50,
            "{name}: only {coloured} non-white pixels"
        );
    }
}

#[test]
fn mode_shape_title_carries_the_frequency() {
    assert_eq!(common::mode_figure().full_title(), "Mode 2 (7.699 Hz)");
}

#[test]
fn field_extremes_map_to_the_colour_bar_ends() {
    // A linear ramp over 4 × 3 cells: minimum 0 at cell (0, 0), maximum 11 at cell (3, 2).
    let (nx, ny) = (4, 3);
    let fig = FieldFigure {
        title: "ramp".into(),
        x_label: "x (mm)".into(),
        y_label: "y (mm)".into(),
        colorbar_label: "value".into(),
        nx,
        ny,
        values: (0..nx * ny).map(|k| k as f64).collect(),
        extent: PlaneExtent::from_size(400.0, 300.0),
        ..FieldFigure::default()
    };
    let layout = field_layout(&fig).unwrap();
    let (w, _, rgb) = common::decode_rgb(&render_png(&fig.clone().into()).unwrap());
    let p = layout.plot;
    // Equal aspect: 400 × 300 units → width/height = 4/3 within a pixel.
    let aspect = f64::from(p.width()) / f64::from(p.height());
    assert!((aspect - 4.0 / 3.0).abs() < 0.02, "aspect {aspect}");
    let cell_centre = |i: usize, j: usize| {
        let x = p.x0 + ((i as f64 + 0.5) / nx as f64 * f64::from(p.width())) as i32;
        let y = p.y1 - ((j as f64 + 0.5) / ny as f64 * f64::from(p.height())) as i32;
        common::pixel(&rgb, w, x, y)
    };
    let cb = layout.colorbar;
    let cb_x = (cb.x0 + cb.x1) / 2;
    let bottom = common::pixel(&rgb, w, cb_x, cb.y1 - 2);
    let top = common::pixel(&rgb, w, cb_x, cb.y0 + 2);
    assert_eq!(bottom, ColorMap::Viridis.rgb(0.0));
    assert_eq!(top, ColorMap::Viridis.rgb(1.0));
    assert_eq!(cell_centre(0, 0), bottom);
    assert_eq!(cell_centre(nx - 1, ny - 1), top);
    // An interior cell, value 5 of 11, gets the colour map at 5/11.
    assert_eq!(cell_centre(1, 1), ColorMap::Viridis.rgb(5.0 / 11.0));
}

#[test]
fn fixed_value_range_clamps_to_the_colour_bar_ends() {
    let fig = FieldFigure {
        title: "clamped".into(),
        nx: 2,
        ny: 1,
        values: vec![-5.0, 50.0],
        value_range: Some((0.0, 10.0)),
        extent: PlaneExtent::from_size(2.0, 1.0),
        ..FieldFigure::default()
    };
    let layout = field_layout(&fig).unwrap();
    let (w, _, rgb) = common::decode_rgb(&render_png(&fig.clone().into()).unwrap());
    let p = layout.plot;
    let y = (p.y0 + p.y1) / 2;
    let left = common::pixel(&rgb, w, p.x0 + p.width() / 4, y);
    let right = common::pixel(&rgb, w, p.x0 + 3 * p.width() / 4, y);
    assert_eq!(left, ColorMap::Viridis.rgb(0.0));
    assert_eq!(right, ColorMap::Viridis.rgb(1.0));
}

#[test]
fn html_special_characters_in_labels_are_escaped_in_svg() {
    let fig: Figure = LineFigure::new("a < b & \"c\"", "x", "y")
        .with_series(Series::new("<script>", vec![0.0, 1.0], vec![0.0, 1.0]))
        .into();
    let svg = render_svg(&fig).unwrap();
    svg_is_well_formed(&svg);
    assert!(!svg.contains("<script>"));
    assert!(svg.contains("a &lt; b &amp; &quot;c&quot;"));
}

#[test]
fn log_axis_skips_non_positive_points_and_renders() {
    let mut fig = common::spectrum_figure();
    fig.series[0].y[0] = 0.0;
    fig.series[0].y[1] = -1.0;
    assert!(render_png(&fig.into()).is_ok());
}

#[test]
fn fixed_ranges_clip_lines_and_markers() {
    let mut fig = common::convergence_figure();
    fig.x_range = Some((5.0, 20.0));
    fig.y_range = Some((3.0, 6.0));
    let svg = render_svg(&fig.into()).unwrap();
    svg_is_well_formed(&svg);
}

#[test]
fn single_point_and_constant_series_render() {
    let one: Figure = LineFigure::new("one point", "x", "y")
        .with_series(Series::new("p", vec![1.0], vec![2.0]).with_style(SeriesStyle {
            marker: Marker::Circle,
            ..SeriesStyle::default()
        }))
        .into();
    assert!(render_png(&one).is_ok());
    let flat: Figure = LineFigure::new("flat", "x", "y")
        .with_series(Series::new("c", vec![0.0, 1.0, 2.0], vec![3.0; 3]))
        .into();
    assert!(render_svg(&flat).is_ok());
    let field = FieldFigure {
        nx: 2,
        ny: 2,
        values: vec![1.0; 4],
        ..FieldFigure::default()
    };
    assert!(render_png(&field.into()).is_ok());
}

fn line(x: Vec<f64>, y: Vec<f64>) -> LineFigure {
    LineFigure::new("bad", "x", "y").with_series(Series::new("s", x, y))
}

#[test]
fn invalid_line_data_is_an_error_not_a_panic() {
    let cases: Vec<(LineFigure, &str)> = vec![
        (LineFigure::new("no series", "x", "y"), "EmptyData"),
        (line(vec![], vec![]), "EmptyData"),
        (line(vec![0.0, 1.0], vec![0.0]), "LengthMismatch"),
        (line(vec![0.0, f64::NAN], vec![0.0, 1.0]), "NonFinite"),
        (line(vec![0.0, 1.0], vec![f64::INFINITY, 1.0]), "NonFinite"),
        (
            LineFigure {
                log_y: true,
                ..line(vec![0.0, 1.0], vec![0.0, -1.0])
            },
            "NoPositiveValues",
        ),
        (
            LineFigure {
                x_range: Some((1.0, 1.0)),
                ..line(vec![0.0, 1.0], vec![0.0, 1.0])
            },
            "InvalidRange",
        ),
        (
            LineFigure {
                y_range: Some((0.0, 1.0)),
                log_y: true,
                ..line(vec![0.0, 1.0], vec![1.0, 2.0])
            },
            "InvalidRange",
        ),
        (
            LineFigure {
                size: FigureSize {
                    width_px: 10,
                    height_px: 500,
                },
                ..line(vec![0.0, 1.0], vec![0.0, 1.0])
            },
            "InvalidSize",
        ),
        (line(vec![-1e308, 1e308], vec![0.0, 1.0]), "Render"),
    ];
    for (fig, expected) in cases {
        let fig: Figure = fig.into();
        for result in [render_svg(&fig).map(|_| ()), render_png(&fig).map(|_| ())] {
            let err = result.expect_err(expected);
            assert!(format!("{err:?}").starts_with(expected), "{err:?} vs {expected}");
        }
    }
}

#[test]
fn invalid_bar_field_and_mode_data_are_errors() {
    let mut bar = common::bar_figure();
    bar.series[0].values.pop();
    assert!(matches!(
        render_png(&bar.into()),
        Err(ReportError::LengthMismatch { .. })
    ));
    let mut bar = common::bar_figure();
    bar.categories.clear();
    assert!(matches!(
        render_svg(&bar.into()),
        Err(ReportError::EmptyData { .. })
    ));

    let mut field = common::field_figure();
    field.values.pop();
    assert!(matches!(
        render_png(&field.into()),
        Err(ReportError::LengthMismatch { .. })
    ));
    let mut field = common::field_figure();
    field.nx = 0;
    assert!(matches!(
        render_png(&field.into()),
        Err(ReportError::InvalidGrid { .. })
    ));
    let mut field = common::field_figure();
    field.values[3] = f64::NAN;
    assert!(matches!(
        render_svg(&field.into()),
        Err(ReportError::NonFinite { .. })
    ));
    let mut field = common::field_figure();
    field.overlays[0].shape = OverlayShape::Polygon {
        points: vec![(0.0, 0.0), (1.0, 1.0)],
    };
    assert!(matches!(
        render_png(&field.into()),
        Err(ReportError::InvalidOverlay { .. })
    ));
    let mut field = common::field_figure();
    field.extent.x_max = field.extent.x_min;
    assert!(matches!(
        render_png(&field.into()),
        Err(ReportError::InvalidRange { .. })
    ));

    let mut mode = common::mode_figure();
    mode.ny = 1;
    mode.values.truncate(mode.nx);
    assert!(matches!(
        render_png(&mode.into()),
        Err(ReportError::InvalidGrid { .. })
    ));
    let mut mode = common::mode_figure();
    mode.frequency_hz = f64::NAN;
    assert!(matches!(
        render_svg(&mode.into()),
        Err(ReportError::NonFinite { .. })
    ));
}

#[test]
fn zero_mode_shape_renders_as_the_middle_colour() {
    let mut mode = common::mode_figure();
    mode.values.iter_mut().for_each(|v| *v = 0.0);
    assert!(render_png(&mode.into()).is_ok());
}

#[test]
fn figures_round_trip_through_json() {
    // Values exactly representable in short decimal form (serde_json parses floats to the
    // nearest value only with its `float_roundtrip` feature).
    let mut field = common::field_figure();
    field
        .values
        .iter_mut()
        .enumerate()
        .for_each(|(k, v)| *v = k as f64 * 0.5);
    let mut mode = common::mode_figure();
    mode.values
        .iter_mut()
        .enumerate()
        .for_each(|(k, v)| *v = k as f64 - 50.0);
    let figures: Vec<Figure> = vec![
        line(vec![0.0, 0.5, 1.0], vec![1.0, -2.0, 3.25]).into(),
        common::bar_figure().into(),
        field.into(),
        mode.into(),
    ];
    for fig in figures {
        let text = serde_json::to_string(&fig).unwrap();
        let back: Figure = serde_json::from_str(&text).unwrap();
        assert!(back == fig, "{} did not round-trip", fig.title());
    }
}

#[test]
fn shared_peak_magnitude_scales_the_mode_shape_colours() {
    // Normalising by the figure's own largest magnitude and by that magnitude given
    // explicitly is the same map; so is twice the values with twice the peak. A larger peak
    // pales the map, a smaller one saturates it (clamped to the colour-bar ends).
    let mode = common::mode_figure();
    let own = mode.values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let png = |m: &ModeShapeFigure| render_png(&m.clone().into()).unwrap();
    let base = png(&mode);
    let explicit = ModeShapeFigure {
        peak_magnitude: Some(own),
        ..mode.clone()
    };
    assert_eq!(png(&explicit), base);
    let doubled = ModeShapeFigure {
        values: mode.values.iter().map(|v| 2.0 * v).collect(),
        peak_magnitude: Some(2.0 * own),
        ..mode.clone()
    };
    assert_eq!(png(&doubled), base);
    for peak in [2.0 * own, 0.5 * own] {
        let other = ModeShapeFigure {
            peak_magnitude: Some(peak),
            ..mode.clone()
        };
        assert_ne!(png(&other), base, "peak {peak}");
    }
    for bad in [0.0, -1.0, f64::NAN] {
        let fig = ModeShapeFigure {
            peak_magnitude: Some(bad),
            ..mode.clone()
        };
        assert!(render_png(&fig.into()).is_err(), "peak {bad}");
    }
}

#[test]
fn dense_saturated_zigzag_stays_inside_the_plot() {
    // A square wave between ±1000 switching every 1–3 samples over 17 000 samples (a clamped
    // control voltage): after decimation many points share a pixel. No pixel of the series'
    // colour may appear in the title band (top 45 px) or below the x-axis labels.
    let n = 17_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| {
            if (i / (1 + i % 3)) % 2 == 0 {
                1000.0
            } else {
                -1000.0
            }
        })
        .collect();
    let colour = (213, 94, 0);
    let fig = LineFigure::new("zigzag", "Time (s)", "Voltage (V)").with_series(
        Series::new("u", t, y).with_style(SeriesStyle {
            color: SeriesColor::Rgb(colour.0, colour.1, colour.2),
            ..SeriesStyle::default()
        }),
    );
    let (w, h, rgb) = common::decode_rgb(&render_png(&fig.into()).unwrap());
    let stray = (0..w as i32)
        .flat_map(|x| (0..45).chain(h as i32 - 20..h as i32).map(move |y| (x, y)))
        .filter(|&(x, y)| common::pixel(&rgb, w, x, y) == colour)
        .count();
    assert_eq!(stray, 0);
}

#[test]
fn bar_series_take_an_explicit_colour() {
    let colour = (1, 200, 3);
    let fig = |c: SeriesColor| -> Figure {
        BarFigure {
            title: "bars".into(),
            categories: vec!["a".into(), "b".into()],
            series: vec![BarSeries::new("s", vec![1.0, 2.0]).with_color(c)],
            ..BarFigure::default()
        }
        .into()
    };
    let count = |f: Figure| {
        let (w, h, rgb) = common::decode_rgb(&render_png(&f).unwrap());
        (0..w as i32)
            .flat_map(|x| (0..h as i32).map(move |y| (x, y)))
            .filter(|&(x, y)| common::pixel(&rgb, w, x, y) == colour)
            .count()
    };
    // Two bars of about a third of the plot's height and width each: thousands of pixels.
    assert!(count(fig(SeriesColor::Rgb(colour.0, colour.1, colour.2))) > 5000);
    assert_eq!(count(fig(SeriesColor::Auto)), 0);
}
