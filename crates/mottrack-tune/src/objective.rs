//! Objectives: TrackEval field names (`HOTA`, `IDF1`, `MOTA`, ...) of the COMBINED result,
//! maximised, or minimised with a leading `-` (`-IDSW`).

use crate::error::{Result, TuneError};

/// One objective.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Objective {
    /// The TrackEval field name.
    pub field: String,
    /// Smaller is better.
    pub minimise: bool,
}

impl Objective {
    /// The objective as written on the command line.
    pub fn label(&self) -> String {
        if self.minimise { format!("-{}", self.field) } else { self.field.clone() }
    }

    /// The value to maximise for a field value (NaN is the worst).
    pub fn score(&self, value: f64) -> f64 {
        if value.is_nan() {
            f64::NEG_INFINITY
        } else if self.minimise {
            -value
        } else {
            value
        }
    }
}

/// Parses `HOTA,IDF1,-IDSW`; `known` lists the valid field names.
pub fn parse_objectives(text: &str, known: &[String]) -> Result<Vec<Objective>> {
    let mut out: Vec<Objective> = Vec::new();
    for part in text.split(',').map(str::trim) {
        let (field, minimise) = match part.strip_prefix('-') {
            Some(rest) => (rest, true),
            None => (part, false),
        };
        if !known.iter().any(|k| k == field) {
            return Err(TuneError::UnknownObjective { objective: part.to_string(), known: known.to_vec() });
        }
        if out.iter().any(|o| o.field == field) {
            return Err(TuneError::RepeatedObjective { field: field.to_string() });
        }
        out.push(Objective { field: field.to_string(), minimise });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses() {
        let known: Vec<String> = ["HOTA", "IDSW"].iter().map(|s| s.to_string()).collect();
        let o = parse_objectives("HOTA,-IDSW", &known).unwrap();
        assert_eq!(o[1], Objective { field: "IDSW".into(), minimise: true });
        assert_eq!(o[1].score(3.0), -3.0);
        assert!(parse_objectives("HOTTA", &known).is_err());
        assert!(parse_objectives("HOTA,HOTA", &known).is_err());
    }
}
