//! The `tpe` sampler: the `tpe` crate's univariate Tree-structured Parzen Estimator, one
//! optimizer per parameter (Parzen estimator for ranges, histogram for choices).
//!
//! Determinism: trials are decided in batches whose size does not depend on the thread
//! count. The first [`STARTUP_TRIALS`] are random draws; each later batch is drawn from
//! freshly built optimizers told every earlier trial in id order, with a generator seeded
//! by the stream seed and the batch number. So a trial's parameters depend only on the seed
//! and the results of earlier batches, and a resumed search continues the same stream.

use crate::error::{Result, TuneError};
use crate::space::{ParamKind, Space};
use rand::SeedableRng;

/// Random trials before the estimator takes over.
pub(crate) const STARTUP_TRIALS: u64 = 10;

/// The optimizer's view of a parameter: the continuous range it searches and the mapping
/// between a config value and a point of that range.
fn range(kind: &ParamKind) -> Result<tpe::range::Range> {
    let r = match kind {
        ParamKind::Int { low, high, log: true, .. } => tpe::range((*low as f64).ln(), (*high as f64 + 1.0).ln()),
        ParamKind::Float { low, high, log: true } => tpe::range(low.ln(), above(high.ln())),
        ParamKind::Float { low, high, log: false } => tpe::range(*low, above(*high)),
        other => tpe::range(0.0, other.count().unwrap_or(1) as f64),
    };
    r.map_err(TuneError::TpeRange)
}

/// The next float up, so that a closed range's upper end lies inside tpe's half-open one.
fn above(x: f64) -> f64 {
    x + x.abs().max(1.0) * 1e-12
}

fn to_point(kind: &ParamKind, value: &toml::Value) -> Option<f64> {
    match kind {
        ParamKind::Int { log: true, .. } => value.as_integer().map(|v| (v as f64 + 0.5).ln()),
        ParamKind::Int { low, step, .. } => value.as_integer().map(|v| ((v - low) / step) as f64 + 0.5),
        ParamKind::Float { log, .. } => value.as_float().map(|v| if *log { v.ln() } else { v }),
        ParamKind::Choice(values) => values.iter().position(|v| v == value).map(|i| i as f64 + 0.5),
    }
}

fn from_point(kind: &ParamKind, x: f64) -> toml::Value {
    match kind {
        ParamKind::Int { low, high, log: true, .. } => {
            toml::Value::Integer((x.exp().floor() as i64).clamp(*low, *high))
        }
        ParamKind::Float { low, high, log } => toml::Value::Float((if *log { x.exp() } else { x }).clamp(*low, *high)),
        other => {
            let count = other.count().unwrap_or(1);
            other.value_at((x.max(0.0).floor() as u64).min(count - 1))
        }
    }
}

/// Draws `count` trials of batch `batch` from `history` (earlier trials in id order: their
/// values and objective, larger is better) for the stream `stream_seed`.
pub fn batch(
    space: &Space,
    history: &[(Vec<toml::Value>, f64)],
    stream_seed: u64,
    batch: u64,
    count: usize,
) -> Result<Vec<Vec<toml::Value>>> {
    let mut optimizers = Vec::with_capacity(space.params.len());
    for param in &space.params {
        let estimator = match param.kind {
            ParamKind::Choice(_) => tpe::histogram_estimator(),
            _ => tpe::parzen_estimator(),
        };
        let mut optimizer = tpe::TpeOptimizer::new(estimator, range(&param.kind)?);
        for (values, objective) in history {
            // tpe minimises; a NaN objective is the worst.
            let loss = if objective.is_nan() { f64::MAX } else { -objective };
            let slot = space.params.iter().position(|p| p.path == param.path).expect("own param");
            let point = to_point(&param.kind, &values[slot])
                .ok_or_else(|| TuneError::OutOfRange { param: param.path.clone() })?;
            optimizer.tell(point, loss).map_err(TuneError::TpeTell)?;
        }
        optimizers.push(optimizer);
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(stream_seed ^ batch.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut trials = Vec::with_capacity(count);
    for _ in 0..count {
        let mut values = Vec::with_capacity(space.params.len());
        for (param, optimizer) in space.params.iter().zip(&mut optimizers) {
            // The default estimators cannot fail (their error type is `Infallible`).
            let Ok(x) = optimizer.ask(&mut rng);
            values.push(from_point(&param.kind, x));
        }
        trials.push(values);
    }
    Ok(trials)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn points_round_trip_and_batches_are_deterministic() {
        let space = Space::parse(
            "base = \"dice-memory\"\nlifecycle.max_age = { int = [10, 120] }\nstages.memory.max_age = { int = [31, 300], log = true }\nstages.cascade.max_cosine_distance = { float = [0.05, 0.5] }\nstages.overlap.metric = { choice = [\"iou\", \"dice\"] }\n",
            "s",
            Path::new("."),
        )
        .unwrap();
        let mut history = Vec::new();
        for k in 0..12 {
            let values = crate::sampler::random_values(&space, 1, k);
            for (param, value) in space.params.iter().zip(&values) {
                assert_eq!(&from_point(&param.kind, to_point(&param.kind, value).unwrap()), value, "{}", param.path);
            }
            history.push((values, k as f64));
        }
        let a = batch(&space, &history, 5, 2, 4).unwrap();
        assert_eq!(a, batch(&space, &history, 5, 2, 4).unwrap());
        assert_ne!(a, batch(&space, &history, 6, 2, 4).unwrap());
        for trial in &a {
            space.apply(trial, "x").unwrap();
        }
    }
}
