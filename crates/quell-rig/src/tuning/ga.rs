//! The genetic algorithm of the paper's Fig. 16, real-coded on genes z ∈ [0, 1]³ (see
//! [`GainBounds`]): generation 0 is the initial PID plus uniform random individuals; each next
//! generation keeps the `elite` best (with their scores), then fills up with children of
//! binary-tournament parents by simulated binary crossover (SBX, distribution index η_c) and
//! polynomial mutation (index η_m), both after Deb. Ties rank by index, so the order is total.
//!
//! Determinism: all random draws (initialisation, selection, crossover, mutation) happen on
//! the calling thread from `ChaCha8Rng::seed_from_u64(seed)` with stream g for generation g;
//! only the evaluations run in parallel (rayon, results collected in population order), so
//! the outcome is bitwise identical for any thread count. Elites keep their score and the
//! best individual ever seen is returned, so the tuned PID is never worse than the initial one
//! when that lies inside the bounds (the initial individual carries the exact initial gains).

use quell_control::controller::{PidConfig, PidGains};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{
    Aggregate, GainBounds, Objective, ObjectiveConfig, ObjectiveValue, ObjectiveWeights, PidObjective,
    SearchScale, TuningPlant, TuningTests,
};
use crate::plant::{ConfigError, Plant};
use crate::rig::RigError;

/// GA settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaConfig {
    /// Individuals per generation (default 24; at least 2).
    pub population: usize,
    /// Generations evaluated, including the initial one (default 30; at least 1).
    pub generations: usize,
    /// Seed of the random streams (default 1).
    pub seed: u64,
    /// The search box (default: the paper's [0.001, 10] for each gain).
    pub bounds: GainBounds,
    /// Gene encoding (default logarithmic).
    pub scale: SearchScale,
    /// The free test's score (default ITAE).
    pub objective: Objective,
    /// The weights of the free, sine and noise terms (default 1 each).
    pub weights: ObjectiveWeights,
    /// Over several plants: mean (default) or worst case (`tuning.robust.aggregate`).
    pub aggregate: Aggregate,
    /// Added per sample clamped by the actuator window, in objective units (default 0.01: at
    /// 1 kS/s a second of clamping costs ten times the uncontrolled free decay's score).
    pub saturation_penalty: f64,
    /// Individuals copied unchanged into the next generation (default 2; < population).
    pub elite: usize,
    /// Probability that a parent pair is crossed (default 0.9).
    pub crossover_probability: f64,
    /// Probability that a gene is mutated (default 1/3).
    pub mutation_probability: f64,
    /// SBX distribution index η_c (default 15).
    pub crossover_eta: f64,
    /// Polynomial-mutation index η_m (default 20).
    pub mutation_eta: f64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 24,
            generations: 30,
            seed: 1,
            bounds: GainBounds::default(),
            scale: SearchScale::Log,
            objective: Objective::Itae,
            weights: ObjectiveWeights::default(),
            aggregate: Aggregate::Mean,
            saturation_penalty: 0.01,
            elite: 2,
            crossover_probability: 0.9,
            mutation_probability: 1.0 / 3.0,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
        }
    }
}

impl GaConfig {
    /// Checks every setting; keys `tuning.*`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.population < 2 {
            return Err(ConfigError::new(
                "tuning.population",
                self.population,
                "must be at least 2",
            ));
        }
        if self.generations < 1 {
            return Err(ConfigError::new(
                "tuning.generations",
                self.generations,
                "must be at least 1",
            ));
        }
        if self.elite >= self.population {
            return Err(ConfigError::new(
                "tuning.elite",
                self.elite,
                format!("must be below the population {}", self.population),
            ));
        }
        self.bounds.validate(self.scale)?;
        self.weights.validate()?;
        ConfigError::non_negative("tuning.saturation_penalty", self.saturation_penalty)?;
        for (key, p) in [
            ("tuning.crossover_probability", self.crossover_probability),
            ("tuning.mutation_probability", self.mutation_probability),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(ConfigError::new(key, p, "must be in [0, 1]"));
            }
        }
        ConfigError::non_negative("tuning.crossover_eta", self.crossover_eta)?;
        ConfigError::non_negative("tuning.mutation_eta", self.mutation_eta)?;
        Ok(())
    }

    /// The objective's part of the settings.
    pub fn objective_config(&self) -> ObjectiveConfig {
        ObjectiveConfig {
            objective: self.objective,
            weights: self.weights,
            saturation_penalty: self.saturation_penalty,
            aggregate: self.aggregate,
        }
    }
}

/// Scores of one generation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GenerationStats {
    /// Generation index (0 = initial population).
    pub generation: usize,
    /// Best score in this generation.
    pub best_objective: f64,
    /// Mean of this generation's finite scores (+∞ if none is finite).
    pub mean_objective: f64,
    /// Best score so far.
    pub best_so_far: f64,
}

/// The GA's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaResult {
    /// Tuned gains (serialized as [K_p, K_i, K_d]).
    #[serde(serialize_with = "PidGains::serialize_array")]
    pub gains: PidGains,
    /// Their score.
    pub objective: f64,
    /// The initial gains as given (serialized as [K_p, K_i, K_d]).
    #[serde(serialize_with = "PidGains::serialize_array")]
    pub initial_gains: PidGains,
    /// Their score (with the exact initial gains).
    pub initial_objective: f64,
    /// Whether the initial gains lie in the bounds (else the clamped gains seeded the GA and
    /// `objective ≤ initial_objective` is not guaranteed).
    pub initial_within_bounds: bool,
    /// Per generation.
    pub history: Vec<GenerationStats>,
    /// Objective evaluations run (elites are not re-evaluated).
    pub evaluations: usize,
    /// The free-test score used.
    pub objective_kind: Objective,
    /// The tuned gains' terms on each plant (the first is the nominal plant).
    pub tuned_terms: Vec<ObjectiveValue>,
    /// The initial gains' terms on each plant.
    pub initial_terms: Vec<ObjectiveValue>,
}

impl GaResult {
    /// The tuned controller on `template`.
    pub fn pid_config(&self, template: &PidConfig) -> PidConfig {
        template.with_gains(self.gains)
    }
}

#[derive(Debug, Clone, Copy)]
struct Individual {
    genes: [f64; 3],
    gains: PidGains,
    score: Option<f64>,
}

/// Tunes the gains of `template` on `tests` over `plants` (each with its guard, if any; the
/// first is the nominal plant), seeded with `initial`. `progress(generation done,
/// generations, best so far)` is called on the calling thread after each generation.
pub fn tune_pid_ga<P: Plant + Clone + Sync>(
    plants: &[TuningPlant<P>],
    tests: &TuningTests,
    template: &PidConfig,
    initial: PidGains,
    config: &GaConfig,
    progress: &(dyn Fn(usize, usize, f64) + Sync),
) -> Result<GaResult, RigError> {
    config.validate()?;
    let objective = PidObjective::new(plants, tests, template, &config.objective_config())?;
    let initial_objective = objective.value(&initial);
    let within = config.bounds.contains(&initial);
    let seed_gains = if within {
        initial
    } else {
        config.bounds.clamp(&initial)
    };
    let seed = Individual {
        genes: config.bounds.encode(config.scale, &seed_gains),
        gains: seed_gains,
        score: within.then_some(initial_objective),
    };
    let mut evaluations = 1;
    let mut population = initial_population(config, seed);
    let mut best = seed;
    let mut history = Vec::with_capacity(config.generations);
    for g in 0..config.generations {
        evaluations += evaluate(&mut population, &objective);
        history.push(statistics(g, &population, &mut best));
        progress(g + 1, config.generations, score(&best));
        if g + 1 < config.generations {
            population = next_generation(config, &population, g as u64 + 1);
        }
    }
    Ok(GaResult {
        gains: best.gains,
        objective: score(&best),
        initial_gains: initial,
        initial_objective,
        initial_within_bounds: within,
        history,
        evaluations,
        objective_kind: config.objective,
        tuned_terms: objective.evaluate(&best.gains)?,
        initial_terms: objective.evaluate(&initial)?,
    })
}

fn stream(seed: u64, generation: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(generation);
    rng
}

fn initial_population(config: &GaConfig, seed: Individual) -> Vec<Individual> {
    let mut rng = stream(config.seed, 0);
    let mut population = vec![seed];
    while population.len() < config.population {
        let genes: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>());
        population.push(individual(config, genes));
    }
    population
}

fn individual(config: &GaConfig, genes: [f64; 3]) -> Individual {
    Individual {
        genes,
        gains: config.bounds.decode(config.scale, &genes),
        score: None,
    }
}

/// Scores the unscored individuals in parallel; returns how many were evaluated.
fn evaluate<P: Plant + Clone + Sync>(population: &mut [Individual], objective: &PidObjective<P>) -> usize {
    let scores: Vec<Option<f64>> = population
        .par_iter()
        .map(|ind| match ind.score {
            Some(_) => None,
            None => Some(objective.value(&ind.gains)),
        })
        .collect();
    let mut count = 0;
    for (ind, score) in population.iter_mut().zip(scores) {
        if let Some(s) = score {
            ind.score = Some(if s.is_nan() { f64::INFINITY } else { s });
            count += 1;
        }
    }
    count
}

fn score(ind: &Individual) -> f64 {
    ind.score.unwrap_or(f64::INFINITY)
}

/// Indices by (score, index).
fn ranking(population: &[Individual]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..population.len()).collect();
    order.sort_by(|&a, &b| {
        score(&population[a])
            .total_cmp(&score(&population[b]))
            .then(a.cmp(&b))
    });
    order
}

/// This generation's scores; updates the best individual so far.
fn statistics(generation: usize, population: &[Individual], best: &mut Individual) -> GenerationStats {
    let order = ranking(population);
    let top = &population[order[0]];
    if score(top) < score(best) {
        *best = *top;
    }
    let finite: Vec<f64> = population.iter().map(score).filter(|s| s.is_finite()).collect();
    let mean = if finite.is_empty() {
        f64::INFINITY
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    };
    GenerationStats {
        generation,
        best_objective: score(top),
        mean_objective: mean,
        best_so_far: score(best),
    }
}

fn next_generation(config: &GaConfig, population: &[Individual], generation: u64) -> Vec<Individual> {
    let mut rng = stream(config.seed, generation);
    let order = ranking(population);
    let mut next: Vec<Individual> = order[..config.elite].iter().map(|&i| population[i]).collect();
    while next.len() < config.population {
        let a = tournament(&mut rng, population);
        let b = tournament(&mut rng, population);
        let (mut c1, mut c2) = (population[a].genes, population[b].genes);
        if rng.random::<f64>() < config.crossover_probability {
            sbx(&mut rng, &mut c1, &mut c2, config.crossover_eta);
        }
        for child in [c1, c2] {
            if next.len() < config.population {
                let mut genes = child;
                mutate(&mut rng, &mut genes, config);
                next.push(individual(config, genes));
            }
        }
    }
    next
}

/// Binary tournament: the better of two uniformly drawn individuals (lower index on ties).
fn tournament(rng: &mut ChaCha8Rng, population: &[Individual]) -> usize {
    let n = population.len();
    let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
    let (sa, sb) = (score(&population[a]), score(&population[b]));
    match sa.total_cmp(&sb).then(a.cmp(&b)) {
        std::cmp::Ordering::Greater => b,
        _ => a,
    }
}

/// Simulated binary crossover per gene, children clamped into [0, 1].
fn sbx(rng: &mut ChaCha8Rng, x1: &mut [f64; 3], x2: &mut [f64; 3], eta: f64) {
    for i in 0..3 {
        let u: f64 = rng.random();
        let beta = if u <= 0.5 {
            (2.0 * u).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 * (1.0 - u))).powf(1.0 / (eta + 1.0))
        };
        let (a, b) = (x1[i], x2[i]);
        x1[i] = (0.5 * ((1.0 + beta) * a + (1.0 - beta) * b)).clamp(0.0, 1.0);
        x2[i] = (0.5 * ((1.0 - beta) * a + (1.0 + beta) * b)).clamp(0.0, 1.0);
    }
}

/// Polynomial mutation of each gene with the configured probability, clamped into [0, 1].
fn mutate(rng: &mut ChaCha8Rng, genes: &mut [f64; 3], config: &GaConfig) {
    let p = 1.0 / (config.mutation_eta + 1.0);
    for g in genes.iter_mut() {
        let draw: f64 = rng.random();
        let u: f64 = rng.random();
        if draw < config.mutation_probability {
            let delta = if u < 0.5 {
                (2.0 * u).powf(p) - 1.0
            } else {
                1.0 - (2.0 * (1.0 - u)).powf(p)
            };
            *g = (*g + delta).clamp(0.0, 1.0);
        }
    }
}
