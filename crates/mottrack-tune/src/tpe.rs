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

/// A parameter's values as points of its optimizer's range; a choice's values are looked up
/// in an index built once, not scanned per observation.
enum Points<'a> {
    Choice(crate::choice::ChoiceIndex<'a>),
    Other(&'a ParamKind),
}

impl<'a> Points<'a> {
    fn new(kind: &'a ParamKind) -> Self {
        match kind {
            ParamKind::Choice(values) => Self::Choice(crate::choice::ChoiceIndex::new(values)),
            other => Self::Other(other),
        }
    }

    fn of(&self, value: &toml::Value) -> Option<f64> {
        match self {
            Self::Choice(index) => index.position(value).map(|i| i as f64 + 0.5),
            Self::Other(ParamKind::Int { log: true, .. }) => value.as_integer().map(|v| (v as f64 + 0.5).ln()),
            Self::Other(ParamKind::Int { low, step, .. }) => {
                value.as_integer().map(|v| ((v - low) / step) as f64 + 0.5)
            }
            Self::Other(ParamKind::Float { log, .. }) => value.as_float().map(|v| if *log { v.ln() } else { v }),
            Self::Other(ParamKind::Choice(_)) => unreachable!("a choice is indexed"),
        }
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

/// Draws up to `count` trials of batch `batch` from `history` (earlier trials in id order:
/// their values and objective, larger is better) for the stream `stream_seed`. `go_on` is
/// asked before each trial (and before the optimizers are built): once it says no, no more
/// are drawn, and the ones drawn are the first of the full batch.
pub fn batch(
    space: &Space,
    history: &[(Vec<toml::Value>, f64)],
    stream_seed: u64,
    batch: u64,
    count: usize,
    go_on: &dyn Fn() -> bool,
) -> Result<Vec<Vec<toml::Value>>> {
    if count == 0 || !go_on() {
        return Ok(Vec::new());
    }
    let mut optimizers = Vec::with_capacity(space.params.len());
    for (slot, param) in space.params.iter().enumerate() {
        let estimator = match param.kind {
            ParamKind::Choice(_) => tpe::histogram_estimator(),
            _ => tpe::parzen_estimator(),
        };
        let mut optimizer = tpe::TpeOptimizer::new(estimator, range(&param.kind)?);
        let points = Points::new(&param.kind);
        for (values, objective) in history {
            // tpe minimises; a NaN objective is the worst.
            let loss = if objective.is_nan() { f64::MAX } else { -objective };
            let point = points.of(&values[slot]).ok_or_else(|| TuneError::OutOfRange { param: param.path.clone() })?;
            optimizer.tell(point, loss).map_err(TuneError::TpeTell)?;
        }
        optimizers.push(optimizer);
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(stream_seed ^ batch.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut trials = Vec::with_capacity(count);
    for _ in 0..count {
        if !trials.is_empty() && !go_on() {
            break;
        }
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
                let point = Points::new(&param.kind).of(value).unwrap();
                assert_eq!(&from_point(&param.kind, point), value, "{}", param.path);
            }
            history.push((values, k as f64));
        }
        let go_on = || true;
        let a = batch(&space, &history, 5, 2, 4, &go_on).unwrap();
        assert_eq!(a, batch(&space, &history, 5, 2, 4, &go_on).unwrap());
        assert_ne!(a, batch(&space, &history, 6, 2, 4, &go_on).unwrap());
        for trial in &a {
            space.apply(trial, "x").unwrap();
        }
        // A batch cut short (a spent time budget) holds the first trials of the full one.
        for allowed in 0..=5 {
            let asked = std::cell::Cell::new(0);
            let go_on = || {
                asked.set(asked.get() + 1);
                asked.get() <= allowed
            };
            let cut = batch(&space, &history, 5, 2, 4, &go_on).unwrap();
            assert_eq!(cut, a[..allowed.min(4)], "{allowed}");
        }
    }
}
