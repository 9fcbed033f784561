//! Polyline preparation in plot coordinates: breaking lines at masked points, clipping to
//! the axis rectangle (Liang–Barsky), min/max decimation of dense monotonic series so that
//! long time histories stay small in SVG without losing their envelope, thinning of points
//! closer than a pixel, and splitting at sharp turns: plotters' wide-line polygoniser turns a
//! zero-length segment, or the inner corner of a near-reversal (a clamped signal switching
//! between its limits), into stray spikes across the image.

/// An axis-aligned rectangle in plot coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Window {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Window {
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// Splits a sequence of optional points into runs of consecutive present points.
pub(crate) fn split_runs(points: impl IntoIterator<Item = Option<(f64, f64)>>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut current = Vec::new();
    for p in points {
        match p {
            Some(p) => current.push(p),
            None if !current.is_empty() => runs.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// Liang–Barsky clipping of the segment p → q; returns the visible part.
fn clip_segment(w: &Window, p: (f64, f64), q: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    let checks = [
        (-dx, p.0 - w.x0),
        (dx, w.x1 - p.0),
        (-dy, p.1 - w.y0),
        (dy, w.y1 - p.1),
    ];
    for (pk, qk) in checks {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| {
        let at = |t: f64| (p.0 + t * dx, p.1 + t * dy);
        (at(t0), at(t1))
    })
}

/// Clips a polyline to `w`, returning the visible pieces (a single point stays if inside).
pub(crate) fn clip(run: &[(f64, f64)], w: &Window) -> Vec<Vec<(f64, f64)>> {
    if run.len() == 1 {
        return if w.contains(run[0]) {
            vec![run.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for seg in run.windows(2) {
        match clip_segment(w, seg[0], seg[1]) {
            Some((a, b)) => {
                if current.last() != Some(&a) {
                    if current.len() > 1 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(a);
                }
                current.push(b);
                if b != seg[1] {
                    pieces.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() > 1 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// Keeps the first, minimum, maximum and last point of each of `columns` x-buckets, in x
/// order, when the run is longer than four points per column and x never decreases.
pub(crate) fn decimate(run: Vec<(f64, f64)>, x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    let monotonic = run.windows(2).all(|p| p[1].0 >= p[0].0);
    if run.len() <= 4 * columns || !monotonic || x1 <= x0 {
        return run;
    }
    let bucket = |x: f64| (((x - x0) / (x1 - x0)) * columns as f64).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < run.len() {
        let b = bucket(run[start].0);
        let mut end = start + 1;
        while end < run.len() && bucket(run[end].0) == b {
            end += 1;
        }
        let slice = &run[start..end];
        let (mut imin, mut imax) = (0, 0);
        for (i, p) in slice.iter().enumerate() {
            if p.1 < slice[imin].1 {
                imin = i;
            }
            if p.1 > slice[imax].1 {
                imax = i;
            }
        }
        let mut keep = vec![0, imin, imax, slice.len() - 1];
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|i| slice[i]));
        start = end;
    }
    out
}

/// Drops every point closer than `min_px` pixels (in both directions) to the last point
/// kept, `px_per_unit` being the pixel scale of x and y; the last point replaces the last kept
/// one if they are too close, so the line still ends where it ends.
pub(crate) fn thin_to_pixels(run: Vec<(f64, f64)>, px_per_unit: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
    let near = |a: (f64, f64), b: (f64, f64)| {
        ((a.0 - b.0) * px_per_unit.0).abs() < min_px && ((a.1 - b.1) * px_per_unit.1).abs() < min_px
    };
    let Some((&last, body)) = run.split_last() else {
        return run;
    };
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(run.len());
    for &p in body {
        if out.last().is_none_or(|&q| !near(p, q)) {
            out.push(p);
        }
    }
    match out.last() {
        Some(&q) if near(last, q) && out.len() > 1 => {
            out.pop();
            out.push(last);
        }
        Some(&q) if near(last, q) => {}
        _ => out.push(last),
    }
    out
}

/// Splits a polyline at every vertex where it turns by more than `max_turn_rad` (in pixel
/// space, `px_per_unit` being the pixel scale of x and y): each piece then has only joints
/// whose inner corner lies within `d / cos(max_turn_rad / 2)` of the line.
pub(crate) fn split_sharp_turns(
    run: Vec<(f64, f64)>,
    px_per_unit: (f64, f64),
    max_turn_rad: f64,
) -> Vec<Vec<(f64, f64)>> {
    let px = |p: (f64, f64)| (p.0 * px_per_unit.0, p.1 * px_per_unit.1);
    let cos_max = max_turn_rad.cos();
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (k, &p) in run.iter().enumerate() {
        current.push(p);
        if k == 0 || k + 1 == run.len() {
            continue;
        }
        let (a, b, c) = (px(run[k - 1]), px(p), px(run[k + 1]));
        let (u, v) = ((b.0 - a.0, b.1 - a.1), (c.0 - b.0, c.1 - b.1));
        let norms = (u.0.hypot(u.1)) * (v.0.hypot(v.1));
        let cos_turn = if norms > 0.0 {
            (u.0 * v.0 + u.1 * v.1) / norms
        } else {
            1.0
        };
        if cos_turn < cos_max {
            pieces.push(std::mem::take(&mut current));
            current.push(p);
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Window = Window {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    #[test]
    fn clipping_cuts_segments_at_the_window_edges() {
        let pieces = clip(&[(-1.0, 0.5), (0.5, 0.5), (0.5, 2.0), (1.0, 0.0)], &W);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], vec![(0.0, 0.5), (0.5, 0.5), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(0.75, 1.0), (1.0, 0.0)]);
    }

    #[test]
    fn segment_outside_is_dropped() {
        assert!(clip(&[(2.0, 2.0), (3.0, 3.0)], &W).is_empty());
    }

    #[test]
    fn runs_break_at_masked_points() {
        let runs = split_runs([Some((0.0, 0.0)), None, Some((1.0, 1.0)), Some((2.0, 2.0))]);
        assert_eq!(runs, vec![vec![(0.0, 0.0)], vec![(1.0, 1.0), (2.0, 2.0)]]);
    }

    #[test]
    fn thinning_keeps_points_a_pixel_apart_and_the_ends() {
        let run = vec![
            (0.0, 0.0),
            (0.1, 0.0),
            (0.2, 5.0),
            (0.25, 5.2),
            (3.0, 5.0),
            (3.2, 5.0),
        ];
        let out = thin_to_pixels(run, (1.0, 1.0), 1.5);
        assert_eq!(out, vec![(0.0, 0.0), (0.2, 5.0), (3.2, 5.0)]);
        assert_eq!(
            thin_to_pixels(vec![(0.0, 0.0), (0.1, 0.1)], (1.0, 1.0), 1.5),
            vec![(0.0, 0.0)]
        );
        assert!(thin_to_pixels(Vec::new(), (1.0, 1.0), 1.5).is_empty());
    }

    #[test]
    fn reversals_split_the_line_and_gentle_bends_do_not() {
        let zigzag = vec![(0.0, 0.0), (0.1, 10.0), (0.2, 0.0), (1.2, 0.5), (2.2, 0.0)];
        let pieces = split_sharp_turns(zigzag, (1.0, 1.0), 2.0);
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.0), (0.1, 10.0)],
                vec![(0.1, 10.0), (0.2, 0.0)],
                vec![(0.2, 0.0), (1.2, 0.5), (2.2, 0.0)],
            ]
        );
        let straight = vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)];
        assert_eq!(
            split_sharp_turns(straight.clone(), (1.0, 1.0), 2.0),
            vec![straight]
        );
    }

    #[test]
    fn decimation_keeps_the_envelope() {
        let n = 10_000;
        let run: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64;
                (t, (200.0 * t).sin())
            })
            .collect();
        let out = decimate(run.clone(), 0.0, 1.0, 100);
        assert!(out.len() <= 400);
        let max = |v: &[(f64, f64)]| v.iter().fold(f64::MIN, |a, p| a.max(p.1));
        let min = |v: &[(f64, f64)]| v.iter().fold(f64::MAX, |a, p| a.min(p.1));
        assert_eq!(max(&out), max(&run));
        assert_eq!(min(&out), min(&run));
        assert_eq!(out.first(), run.first());
        assert_eq!(out.last(), run.last());
    }
}
