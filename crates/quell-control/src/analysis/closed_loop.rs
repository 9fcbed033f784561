//! The sampled closed loop of a plant and a discrete controller, mode by mode: the plant
//! sampled by a zero-order hold at the controller's rate, an input delay of whole samples, and
//! negative feedback u = C(z)·e with e = −y. Owns [`analyze_loop`]: the closed-loop eigenvalues,
//! the natural frequency and damping ratio of every plant mode before and after closing the
//! loop (mapped from z through s = ln(z)/T), the modes whose damping the controller lowers
//! (spillover) and the gain and phase margins of the loop transfer function
//! L(z) = C(z)·z^{−d}·G(z).
//!
//! Pairing: each open-loop plant mode is followed along the root locus of the loop gain
//! k ∈ [0, 1] (eigenvalues of the closed loop with the controller's output scaled by k), with
//! steps halved until every tracked pole's nearest successor is unambiguous (at most half as
//! far as the second nearest), so a closed-loop mode is the continuation of one open-loop mode
//! and not merely the nearest pole at k = 1.
//!
//! Frequency responses are evaluated on the Hessenberg form of each state matrix (O(n²) per
//! frequency, no polynomial coefficients), so loops with many lightly damped modes, whose
//! characteristic polynomials in z are ill-conditioned, keep accurate margins. The grid is that
//! of [`frequency_grid`](super::frequency_grid) around the loop's poles (its zeros are not
//! computed, so a crossover pair inside one grid step next to a sharp antiresonance is missed).

use nalgebra::{DMatrix, linalg::Hessenberg};

use super::grid::{grid_around, natural_frequency};
use super::margins::{Margins, margins_on_grid};
use crate::eig::eigenvalues;
use crate::error::{ControlError, Result};
use crate::lti::{Discretization, Domain, FeedbackSign, StateSpace, TransferFunction};
use crate::poly::C64;

/// A pole of a sampled system read as a continuous mode through s = ln(z)/T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleMode {
    /// The discrete pole z.
    pub pole: C64,
    /// Natural frequency |s|/(2π) \[Hz\].
    pub frequency_hz: f64,
    /// Damping ratio −Re(s)/|s| (negative for an unstable mode).
    pub damping_ratio: f64,
}

impl PoleMode {
    /// The mode of a discrete pole at sample time T \[s\]; `None` for z = 0 (a pure delay).
    pub fn of_pole(pole: C64, sample_time_s: f64) -> Option<Self> {
        natural_frequency(Domain::Discrete { sample_time_s }, pole).map(|(w, zeta)| Self {
            pole,
            frequency_hz: w / (2.0 * std::f64::consts::PI),
            damping_ratio: zeta,
        })
    }
}

/// One plant mode before and after closing the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeChange {
    /// The open-loop mode (a plant pole sampled by the ZOH).
    pub open_loop: PoleMode,
    /// Its continuation in the closed loop.
    pub closed_loop: PoleMode,
}

impl ModeChange {
    /// Closed- minus open-loop damping ratio (negative: the controller removes damping).
    pub fn damping_change(&self) -> f64 {
        self.closed_loop.damping_ratio - self.open_loop.damping_ratio
    }
}

/// The closed loop of [`analyze_loop`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopAnalysis {
    /// Sample time T \[s\].
    pub sample_time_s: f64,
    /// Every closed-loop eigenvalue z (plant, delay line and controller states).
    pub poles: Vec<C64>,
    /// Each oscillatory plant mode (open-loop pole with Im z > 0), by open-loop frequency.
    pub modes: Vec<ModeChange>,
    /// Gain and phase margins of L(z) = C(z)·z^{−d}·G(z).
    pub margins: Margins,
}

impl ClosedLoopAnalysis {
    /// Largest closed-loop pole modulus; < 1 for a stable loop.
    pub fn spectral_radius(&self) -> f64 {
        self.poles.iter().map(|p| p.norm()).fold(0.0, f64::max)
    }

    /// Whether every closed-loop pole lies strictly inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.spectral_radius() < 1.0
    }

    /// The modes whose damping ratio the loop lowers by more than `tolerance` (spillover).
    pub fn spillover(&self, tolerance: f64) -> Vec<ModeChange> {
        self.modes
            .iter()
            .copied()
            .filter(|m| m.damping_change() < -tolerance)
            .collect()
    }
}

/// The closed loop of `plant` (SISO; continuous, then sampled by a ZOH at the controller's
/// sample time, or discrete at that sample time) driven by the discrete SISO `controller`
/// through `delay_samples` samples of input delay, with negative feedback u = C(z)·(0 − y).
pub fn analyze_loop(
    plant: &StateSpace,
    controller: &StateSpace,
    delay_samples: usize,
) -> Result<ClosedLoopAnalysis> {
    let sampled = SampledLoop::new(plant, controller, delay_samples)?;
    let poles = eigenvalues(sampled.closed_loop(1.0)?.a())?;
    Ok(ClosedLoopAnalysis {
        sample_time_s: sampled.sample_time_s,
        poles,
        modes: sampled.mode_changes()?,
        margins: sampled.margins()?,
    })
}

/// A sampled plant with its delay line and its frequency response on a fixed grid, computed
/// once, for the stability and margins of many controllers on it (as a tuner needs for every
/// candidate) without following the modes along the root locus. The grid is
/// [`frequency_grid`](super::frequency_grid)'s around the plant's poles (500 points per decade
/// from three decades below the slowest pole to the Nyquist frequency, 201 more across each
/// lightly damped resonance), merged per controller with the grid around the controller's own
/// poles and zeros.
#[derive(Debug, Clone)]
pub struct SampledPlant {
    plant: StateSpace,
    sample_time_s: f64,
    grid: Vec<f64>,
    response: Vec<C64>,
    hessenberg: Response,
}

impl SampledPlant {
    /// `plant` (SISO; continuous, sampled by a ZOH at `sample_time_s`, or discrete at that
    /// sample time) behind `delay_samples` samples of input delay.
    pub fn new(plant: &StateSpace, sample_time_s: f64, delay_samples: usize) -> Result<Self> {
        let probe = StateSpace::discrete(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, 1),
            DMatrix::zeros(1, 0),
            DMatrix::from_element(1, 1, 1.0),
            sample_time_s,
        )?;
        let sampled = SampledLoop::new(plant, &probe, delay_samples)?;
        let domain = sampled.plant.domain();
        let grid = grid_around(domain, &eigenvalues(sampled.plant.a())?);
        let g = Response::new(&sampled.plant);
        let response = grid
            .iter()
            .map(|&w| g.at(C64::from_polar(1.0, w * sample_time_s)))
            .collect();
        Ok(Self {
            plant: sampled.plant,
            sample_time_s,
            grid,
            response,
            hessenberg: g,
        })
    }

    /// The closed-loop eigenvalues with the discrete `controller` (negative feedback,
    /// u = C(z)·(0 − y)) and the margins of L(z) = C(z)·z^{−d}·G(z) on the plant's grid merged
    /// with the points of the grid around the controller's poles and zeros that the plant's
    /// grid lacks: those below its start and those across a lightly damped controller root
    /// (the plant's response there from its Hessenberg form).
    pub fn poles_and_margins(&self, controller: &TransferFunction) -> Result<(Vec<C64>, Margins)> {
        let domain = self.plant.domain();
        controller.domain().same_as(&domain)?;
        let closed = self
            .plant
            .feedback(&controller.to_ss()?, FeedbackSign::Negative)?;
        let poles = eigenvalues(closed.a())?;
        let roots: Vec<C64> = controller
            .poles()?
            .into_iter()
            .chain(controller.zeros()?)
            .collect();
        let mut grid: Vec<(f64, Option<C64>)> = self
            .grid
            .iter()
            .zip(&self.response)
            .map(|(&w, &g)| (w, Some(g)))
            .chain(
                grid_around(domain, &roots)
                    .into_iter()
                    .filter(|&w| w < self.grid[0] || lightly_damped_near(domain, &roots, w))
                    .map(|w| (w, None)),
            )
            .collect();
        grid.sort_by(|a, b| a.0.total_cmp(&b.0));
        grid.dedup_by(|a, b| a.0 == b.0);
        let t = self.sample_time_s;
        // The added points' responses once each (the margins read every grid point twice).
        for point in grid.iter_mut().filter(|p| p.1.is_none()) {
            point.1 = Some(self.hessenberg.at(domain.frequency_point(point.0)));
        }
        // A grid point's response, if x is one (ω recovered from arg x may round to either
        // side of the grid value, so both neighbours are tried).
        let cached = |x: C64| -> Option<C64> {
            let w = x.arg() / t;
            let k = grid.partition_point(|g| g.0 < w);
            [k.saturating_sub(1), k.min(grid.len() - 1)]
                .into_iter()
                .find(|&i| (grid[i].0 - w).abs() <= 1e-12 * w.abs().max(1.0))
                .and_then(|i| grid[i].1)
        };
        let frequencies: Vec<f64> = grid.iter().map(|g| g.0).collect();
        let margins = margins_on_grid(domain, &frequencies, |x| {
            let g = cached(x).unwrap_or_else(|| self.hessenberg.at(x));
            (g * controller.eval(x), C64::new(1.0, 0.0))
        });
        Ok((poles, margins))
    }
}

impl SampledPlant {
    /// The closed loop with the discrete `controller` as [`analyze_loop`] gives it (poles,
    /// every plant mode followed from open to closed loop), with the margins from
    /// [`Self::poles_and_margins`] on the plant's cached grid instead of a fresh one (the same
    /// crossovers to the grids' resolution, at a fraction of the cost: what a tuner needs per
    /// candidate).
    pub fn analyze(&self, controller: &TransferFunction) -> Result<ClosedLoopAnalysis> {
        let (poles, margins) = self.poles_and_margins(controller)?;
        let looped = SampledLoop {
            plant: self.plant.clone(),
            controller: controller.to_ss()?,
            sample_time_s: self.sample_time_s,
        };
        Ok(ClosedLoopAnalysis {
            sample_time_s: self.sample_time_s,
            poles,
            modes: looped.mode_changes()?,
            margins,
        })
    }
}

/// Whether `w` [rad/s] lies within ω(1 ± 10ζ) of a root with ζ < 0.3 (where
/// [`grid_around`] adds its extra points).
fn lightly_damped_near(domain: Domain, roots: &[C64], w: f64) -> bool {
    roots
        .iter()
        .filter_map(|&r| natural_frequency(domain, r))
        .any(|(wk, zeta)| {
            zeta.abs() < 0.3 && (w - wk).abs() <= 10.0 * zeta.abs().max(1e-6) * wk * (1.0 + 1e-9)
        })
}

/// The plant with its delay line (u → y) and the controller (e → u), both discrete.
struct SampledLoop {
    plant: StateSpace,
    controller: StateSpace,
    sample_time_s: f64,
}

impl SampledLoop {
    fn new(plant: &StateSpace, controller: &StateSpace, delay_samples: usize) -> Result<Self> {
        plant.require_siso()?;
        controller.require_siso()?;
        let Domain::Discrete { sample_time_s: t } = controller.domain() else {
            return Err(ControlError::WrongDomain { expected: "discrete" });
        };
        let sampled = match plant.domain() {
            Domain::Continuous => plant.c2d(t, Discretization::Zoh)?,
            Domain::Discrete { .. } => {
                plant.domain().same_as(&controller.domain())?;
                plant.clone()
            }
        };
        Ok(Self {
            plant: delay_line(delay_samples, t)?.series(&sampled)?,
            controller: controller.clone(),
            sample_time_s: t,
        })
    }

    /// Every oscillatory plant mode followed from open to closed loop.
    fn mode_changes(&self) -> Result<Vec<ModeChange>> {
        let t = self.sample_time_s;
        Ok(self
            .track_plant_modes()?
            .into_iter()
            .filter_map(|(open, closed)| {
                Some(ModeChange {
                    open_loop: PoleMode::of_pole(open, t)?,
                    closed_loop: PoleMode::of_pole(closed, t)?,
                })
            })
            .collect())
    }

    /// The closed loop with the controller's output scaled by `gain`, state [plant; controller].
    fn closed_loop(&self, gain: f64) -> Result<StateSpace> {
        let k = &self.controller;
        let scaled = StateSpace::new(
            k.a().clone(),
            k.b().clone(),
            k.c() * gain,
            k.d() * gain,
            k.domain(),
        )?;
        self.plant.feedback(&scaled, FeedbackSign::Negative)
    }

    /// (open-loop pole, closed-loop pole) for every plant pole with Im z > 0, by frequency.
    fn track_plant_modes(&self) -> Result<Vec<(C64, C64)>> {
        let t = self.sample_time_s;
        let mut open: Vec<C64> = eigenvalues(self.plant.a())?
            .into_iter()
            .filter(|p| p.im > 0.0)
            .collect();
        let w = |p: &C64| natural_frequency(Domain::Discrete { sample_time_s: t }, *p).map_or(0.0, |f| f.0);
        open.sort_by(|a, b| w(a).total_cmp(&w(b)));
        let mut current = open.clone();
        let (mut k, mut step) = (0.0_f64, 0.125_f64);
        while k < 1.0 {
            let next = (k + step).min(1.0);
            let poles = eigenvalues(self.closed_loop(next)?.a())?;
            match successors(&current, &poles) {
                Some(found) => {
                    current = found;
                    k = next;
                    step = (2.0 * step).min(0.25);
                }
                None if step > MIN_STEP => step *= 0.5,
                None => {
                    current = nearest(&current, &poles);
                    k = next;
                }
            }
        }
        Ok(open.into_iter().zip(current).collect())
    }

    fn margins(&self) -> Result<Margins> {
        let mut roots = eigenvalues(self.plant.a())?;
        roots.extend(eigenvalues(self.controller.a())?);
        let domain = self.plant.domain();
        let grid = grid_around(domain, &roots);
        let (g, c) = (Response::new(&self.plant), Response::new(&self.controller));
        Ok(margins_on_grid(domain, &grid, |x| {
            (g.at(x) * c.at(x), C64::new(1.0, 0.0))
        }))
    }
}

/// Smallest loop-gain step of the root-locus continuation before the nearest pole is taken.
const MIN_STEP: f64 = 1e-6;

/// The nearest pole of `poles` to each of `tracked`, if each is unambiguous (at most half as
/// far as the second nearest) and no two tracked poles claim the same one.
fn successors(tracked: &[C64], poles: &[C64]) -> Option<Vec<C64>> {
    let mut claimed = Vec::with_capacity(tracked.len());
    for &p in tracked {
        let mut d: Vec<(f64, usize)> = poles
            .iter()
            .enumerate()
            .map(|(j, q)| ((q - p).norm(), j))
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        if d.len() > 1 && d[0].0 > 0.5 * d[1].0 {
            return None;
        }
        if claimed.contains(&d[0].1) {
            return None;
        }
        claimed.push(d[0].1);
    }
    Some(claimed.into_iter().map(|j| poles[j]).collect())
}

fn nearest(tracked: &[C64], poles: &[C64]) -> Vec<C64> {
    tracked
        .iter()
        .map(|&p| {
            *poles
                .iter()
                .min_by(|a, b| (*a - p).norm().total_cmp(&(*b - p).norm()))
                .expect("a closed loop has poles")
        })
        .collect()
}

/// z^{−d} as a discrete state space: a shift register of d states (a unit gain for d = 0).
fn delay_line(samples: usize, sample_time_s: f64) -> Result<StateSpace> {
    let d = samples;
    let mut a = DMatrix::zeros(d, d);
    for i in 1..d {
        a[(i, i - 1)] = 1.0;
    }
    let mut b = DMatrix::zeros(d, 1);
    let mut c = DMatrix::zeros(1, d);
    let mut feedthrough = DMatrix::zeros(1, 1);
    if d == 0 {
        feedthrough[(0, 0)] = 1.0;
    } else {
        b[(0, 0)] = 1.0;
        c[(0, d - 1)] = 1.0;
    }
    StateSpace::discrete(a, b, c, feedthrough, sample_time_s)
}

/// C(xI − A)⁻¹B + D of a SISO model, evaluated on the Hessenberg form A = Q H Qᵀ.
#[derive(Debug, Clone)]
struct Response {
    h: DMatrix<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

impl Response {
    fn new(ss: &StateSpace) -> Self {
        let n = ss.n_states();
        if n == 0 {
            return Self {
                h: DMatrix::zeros(0, 0),
                b: Vec::new(),
                c: Vec::new(),
                d: ss.d()[(0, 0)],
            };
        }
        let (q, h) = Hessenberg::new(ss.a().clone()).unpack();
        Self {
            b: (q.transpose() * ss.b()).column(0).iter().copied().collect(),
            c: (ss.c() * &q).row(0).iter().copied().collect(),
            h,
            d: ss.d()[(0, 0)],
        }
    }

    /// The response at x (infinite if x is an eigenvalue).
    fn at(&self, x: C64) -> C64 {
        let n = self.b.len();
        // xI − H row-major in one buffer; pivots compared by |·|² (the same order as |·|,
        // without a square root per comparison).
        let mut m: Vec<C64> = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                m.push(if i == j { x } else { C64::new(0.0, 0.0) } - self.h[(i, j)]);
            }
        }
        let mut v: Vec<C64> = self.b.iter().map(|&b| C64::new(b, 0.0)).collect();
        // Gaussian elimination with partial pivoting; only row k + 1 has an entry below the
        // diagonal in column k (entries left of column k are not read again).
        for k in 0..n.saturating_sub(1) {
            let (r, s) = (k * n, (k + 1) * n);
            if m[s + k].norm_sqr() > m[r + k].norm_sqr() {
                for j in k..n {
                    m.swap(r + j, s + j);
                }
                v.swap(k, k + 1);
            }
            let pivot = m[r + k];
            if pivot.re == 0.0 && pivot.im == 0.0 {
                continue;
            }
            let l = m[s + k] / pivot;
            for j in k..n {
                let b = m[r + j];
                m[s + j] -= l * b;
            }
            let vk = v[k];
            v[k + 1] -= l * vk;
        }
        for k in (0..n).rev() {
            let mut s = v[k];
            for j in k + 1..n {
                s -= m[k * n + j] * v[j];
            }
            v[k] = s / m[k * n + k];
        }
        let y: C64 = self.c.iter().zip(&v).map(|(&c, &vi)| vi * c).sum();
        y + self.d
    }
}
