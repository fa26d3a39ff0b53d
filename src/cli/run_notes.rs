//! What `mottrack run` says about work it did not do (skipped variants, inputs dropped by
//! `--skip-missing`: one line per reason, the list under `-v`) and its planning warnings in
//! the JSON report.

/// The run's JSON report with its planning warnings as `"warnings": [...]` after the opening
/// brace (absent when there are none).
pub fn with_warnings(json: &str, warnings: &[String]) -> String {
    let list: Vec<String> =
        warnings.iter().map(|w| serde_json::to_string(w).unwrap_or_else(|_| "\"\"".into())).collect();
    match json.strip_prefix("{\n") {
        Some(rest) => format!("{{\n  \"warnings\": [{}],\n{rest}", list.join(", ")),
        None => json.to_string(),
    }
}

/// The skipped variants, one line per set of variants skipped alike for the same missing
/// input: the full line for one sequence, else a summary with the count (each sequence's
/// line under `-v`).
pub fn print_skips(skipped: &[mottrack_run::Skip], verbose: bool) {
    type Group<'a> = (&'a [String], mottrack_run::Missing, Vec<&'a mottrack_run::Skip>);
    let mut groups: Vec<Group<'_>> = Vec::new();
    for skip in skipped {
        match groups
            .iter_mut()
            .find(|(variants, missing, _)| *variants == skip.variants.as_slice() && *missing == skip.missing)
        {
            Some((_, _, members)) => members.push(skip),
            None => groups.push((&skip.variants, skip.missing, vec![skip])),
        }
    }
    for (variants, missing, members) in groups {
        if let [one] = members.as_slice() {
            eprintln!("{one}");
            continue;
        }
        let why = match missing {
            mottrack_run::Missing::Features => {
                format!("no feature files ({})", mottrack_data::mot::catalog::DATA_DOC_SECTION)
            }
            mottrack_run::Missing::CameraMotion => {
                format!("no camera-motion files ({})", mottrack_run::CAMERA_MOTION_DOC_SECTION)
            }
        };
        eprintln!(
            "skipped {} on {} sequences: {why}{}",
            variants.join(", "),
            members.len(),
            if verbose { ":" } else { "; -v lists them" }
        );
        if verbose {
            for skip in members {
                eprintln!("  {skip}");
            }
        }
    }
}

/// The inputs dropped by --skip-missing, one line per reason: the full line when one input has
/// it, else the reason, the count and the first sequences (each line under `-v`).
pub fn print_dropped(dropped: &[mottrack_run::InputProblem], verbose: bool) {
    let reason = |problem: &mottrack_run::InputProblem| match problem {
        mottrack_run::InputProblem::Invalid(error) => error.message.clone(),
        other => other.to_string(),
    };
    let mut groups: Vec<(String, Vec<&mottrack_run::InputProblem>)> = Vec::new();
    for problem in dropped {
        let why = reason(problem);
        match groups.iter_mut().find(|(r, _)| *r == why) {
            Some((_, members)) => members.push(problem),
            None => groups.push((why, vec![problem])),
        }
    }
    for (why, members) in groups {
        if let [one] = members.as_slice() {
            eprintln!("note: not run (--skip-missing): {one}");
            continue;
        }
        eprintln!(
            "note: not run (--skip-missing) on {} inputs: {why}{}",
            members.len(),
            if verbose { ":" } else { "; -v lists them" }
        );
        if verbose {
            for problem in members {
                eprintln!("  {problem}");
            }
        }
    }
}
