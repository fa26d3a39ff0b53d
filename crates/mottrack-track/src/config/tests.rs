use super::*;

fn config(name: &str) -> TrackerConfig {
    crate::config::VariantConfig::built_in(name).unwrap().config
}

#[test]
fn built_in_configs_parse_and_carry_the_spec_values() {
    let baseline = config("baseline");
    assert_eq!(baseline.detections.min_confidence, 0.3);
    assert_eq!(baseline.detections.nms_max_overlap, 1.0);
    assert_eq!(baseline.motion, MotionConfig::DeepSort { cmc: crate::config::CameraMotionSource::Off });
    assert_eq!(baseline.appearance, AppearanceConfig::Nearest { nn_budget: 100 });
    assert_eq!(
        baseline.stages,
        vec![
            StageConfig::Cascade {
                max_cosine_distance: 0.2,
                gating_threshold: 9.4877,
                cascade_depth: 30,
                solver: SolverKind::Scipy
            },
            StageConfig::Overlap { metric: OverlapMetric::Iou, max_distance: 0.7, solver: SolverKind::Scipy },
        ]
    );
    assert_eq!(baseline.lifecycle, LifecycleConfig::DeepSort { max_age: 30, n_init: 3 });
    assert_eq!(
        baseline.output,
        OutputConfig {
            tracks: OutputTracks::Confirmed,
            max_time_since_update: 1,
            box_: OutputBox::Kalman,
            order: OutputOrder::Tracks,
            format: OutputFormat::Fixed2
        }
    );
    assert_eq!(baseline.detections.order, DetectionOrder::Confidence);
    assert!(baseline.needs_features() && !baseline.needs_float64_features());
    let sort = config("sort");
    assert_eq!(sort.motion, MotionConfig::Xysr { ratio_epsilon: 0.0, cmc: crate::config::CameraMotionSource::Off });
    assert_eq!(sort.stages, vec![StageConfig::SortIou { iou_threshold: 0.3, inertia: OptionalGate(None) }]);
    assert_eq!(sort.lifecycle, LifecycleConfig::Sort { max_age: 1, min_hits: 3 });
    assert_eq!((sort.detections.order, sort.detections.skip_empty_frames), (DetectionOrder::File, false));
    assert_eq!(sort.detections.min_confidence, f64::NEG_INFINITY);
    assert_eq!(sort.output.order, OutputOrder::Reversed);
    assert!(!sort.needs_features());
    let oc = config("ocsort");
    assert_eq!(
        oc.motion,
        MotionConfig::OcSort { ratio_epsilon: 1e-6, delta_t: 3, cmc: crate::config::CameraMotionSource::Off }
    );
    assert_eq!(
        oc.stages,
        vec![
            StageConfig::SortIou { iou_threshold: 0.3, inertia: OptionalGate(Some(0.2)) },
            StageConfig::Ocr { iou_threshold: 0.3 }
        ]
    );
    assert_eq!(oc.lifecycle, LifecycleConfig::Sort { max_age: 30, min_hits: 3 });
    assert_eq!((oc.detections.score_above, oc.detections.skip_empty_frames), (OptionalGate(Some(0.6)), true));
    assert_eq!(oc.output.box_, OutputBox::LastObservation);
    let dice = config("dice");
    assert_eq!(
        dice.stages[1],
        StageConfig::Overlap { metric: OverlapMetric::Dice, max_distance: 0.7, solver: SolverKind::Scipy }
    );
    assert_eq!(dice.stages.len(), 2);
    let memory = config("dice-memory");
    assert_eq!(
        memory.stages[2],
        StageConfig::Memory {
            max_age: 60,
            metric: OverlapMetric::Dice,
            max_distance: 0.7,
            max_cosine_distance: OptionalGate(None),
            gating_threshold: OptionalGate(None),
            solver: SolverKind::Scipy
        }
    );
    for (name, _) in BUILT_IN {
        assert_eq!(config(name).name, name);
    }
}

#[test]
fn missing_and_unknown_keys_are_errors() {
    let text: String = BUILT_IN[0].1.lines().filter(|l| !l.starts_with("n_init")).map(|l| format!("{l}\n")).collect();
    let error = format!("{:#}", TrackerConfig::from_toml(&text, "x.toml").unwrap_err());
    assert!(error.contains("n_init"), "{error}");
    let text = format!("extra = 1\n{}", BUILT_IN[0].1);
    assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
    // An unknown key in a stage, or a key of another stage kind, is an error.
    let text = BUILT_IN[0].1.replace("metric = \"iou\"", "metric = \"iou\"\nmax_age = 60");
    assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
    let text = BUILT_IN[2].1.replace("max_cosine_distance = \"off\"", "max_cosine_distance = 0.3 ");
    let config = TrackerConfig::from_toml(&text, "x.toml").unwrap();
    assert!(
        matches!(config.stages[2], StageConfig::Memory { max_cosine_distance: OptionalGate(Some(v)), .. } if v == 0.3)
    );
    let text = BUILT_IN[2].1.replace("max_cosine_distance = \"off\"", "max_cosine_distance = \"of\"");
    assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
    let text = BUILT_IN[0].1.replace("kind = \"overlap\"", "kind = \"overlapp\"");
    assert!(TrackerConfig::from_toml(&text, "x.toml").is_err());
}

#[test]
fn sort_family_parts_need_the_ocsort_motion_model() {
    let sort = BUILT_IN.iter().find(|(n, _)| *n == "sort").unwrap().1;
    let vdc = sort.replace("inertia = \"off\"", "inertia = 0.2");
    let error = format!("{:#}", TrackerConfig::from_toml(&vdc, "x.toml").unwrap_err());
    assert!(error.contains("inertia") && error.contains("ocsort"), "{error}");
    let last = sort.replace("box = \"kalman\"", "box = \"last-observation\"");
    assert!(TrackerConfig::from_toml(&last, "x.toml").is_err());
    let oc = BUILT_IN.iter().find(|(n, _)| *n == "ocsort").unwrap().1;
    let plain = oc.replace("kind = \"ocsort\"", "kind = \"xysr\"").replace("delta_t = 3", "");
    let error = format!("{:#}", TrackerConfig::from_toml(&plain, "x.toml").unwrap_err());
    assert!(error.contains("ocsort"), "{error}");
    let nan = sort.replace("min_confidence = -inf", "min_confidence = nan");
    assert!(TrackerConfig::from_toml(&nan, "x.toml").is_err());
}

#[test]
fn parts_must_fit_together() {
    let text: String = BUILT_IN[0]
        .1
        .replace("kind = \"nearest\"", "kind = \"none\"")
        .lines()
        .filter(|l| !l.starts_with("nn_budget"))
        .map(|l| format!("{l}\n"))
        .collect();
    let error = format!("{:#}", TrackerConfig::from_toml(&text, "x.toml").unwrap_err());
    assert!(error.contains("compares appearance"), "{error}");
}

#[test]
fn parameters_are_addressed_by_dotted_paths() {
    let mut table: toml::Table = toml::from_str(BUILT_IN[2].1).unwrap();
    set_parameter(&mut table, "lifecycle.max_age", 20.into()).unwrap();
    set_parameter(&mut table, "stages.cascade.max_cosine_distance", 0.3.into()).unwrap();
    set_parameter(&mut table, "stages.1.max_distance", 0.6.into()).unwrap();
    set_parameter(&mut table, "stages.memory.max_age", 90.into()).unwrap();
    assert!(set_parameter(&mut table, "lifecycle.max_agee", 1.into()).is_err());
    assert!(set_parameter(&mut table, "stages.7.max_distance", 1.into()).is_err());
    assert!(set_parameter(&mut table, "stages.nothing.max_distance", 1.into()).is_err());
    let config = TrackerConfig::from_toml(&toml::to_string(&table).unwrap(), "x").unwrap();
    assert_eq!(config.lifecycle, LifecycleConfig::DeepSort { max_age: 20, n_init: 3 });
    assert!(matches!(config.stages[0], StageConfig::Cascade { max_cosine_distance: 0.3, .. }));
    assert!(matches!(config.stages[1], StageConfig::Overlap { max_distance: 0.6, .. }));
    assert!(matches!(config.stages[2], StageConfig::Memory { max_age: 90, .. }));
}

/// Every number in a built-in config (and every gate that may be a number) has a unit:
/// a field added without one would escape the range check.
#[test]
fn every_numeric_key_of_the_built_ins_has_a_unit() {
    fn leaves(value: &toml::Value, path: String, out: &mut Vec<String>) {
        match value {
            toml::Value::Table(table) => {
                for (key, value) in table {
                    let path = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
                    leaves(value, path, out);
                }
            }
            toml::Value::Array(items) => {
                for item in items {
                    let kind = item.get("kind").and_then(toml::Value::as_str);
                    leaves(item, format!("{path}.{}", kind.unwrap_or("?")), out);
                }
            }
            toml::Value::Integer(_) | toml::Value::Float(_) => out.push(path),
            toml::Value::String(text) if text == "off" => out.push(path),
            _ => {}
        }
    }
    let documented: Vec<String> = documented_ranges().into_iter().map(|k| k.key).collect();
    let mut numeric = Vec::new();
    for (_, text) in BUILT_IN {
        leaves(&toml::from_str(text).unwrap(), String::new(), &mut numeric);
    }
    for key in &numeric {
        assert!(documented.contains(key), "{key} has no unit (add serialize_with = \"<Unit>::serialize\")");
    }
    assert_eq!(documented.len(), 51);
}

/// A value out of range in a file is reported at its own line and column, named by its
/// path (with the stage's kind).
#[test]
fn an_out_of_range_value_names_its_place_and_path() {
    let text = BUILT_IN[2].1.replacen("max_distance = ", "max_distance = 1.5 #", 1);
    let line = text.lines().position(|l| l.starts_with("max_distance = 1.5")).unwrap() + 1;
    let error = TrackerConfig::from_toml(&text, "x.toml").unwrap_err();
    assert_eq!(
        error.to_string(),
        format!(
            "x.toml:{line}:16: invalid tracker config: stages.1.max_distance (overlap) = 1.5 is outside 0..=1 (1 - overlap)"
        )
    );
    assert_eq!(error.rule(), "stages.1.max_distance (overlap) = 1.5 is outside 0..=1 (1 - overlap)");
    let text = BUILT_IN[0].1.replacen("max_age = 30", "max_age = 20000", 1);
    let error = TrackerConfig::from_toml(&text, "b.toml").unwrap_err().to_string();
    assert!(error.contains("lifecycle.max_age = 20000 must be from 0 to 10000 frames"), "{error}");
    assert!(config("baseline").validate().is_ok());
    let mut bad = config("baseline");
    bad.detections.nms_max_overlap = f64::NAN;
    let error = bad.validate().unwrap_err().to_string();
    assert_eq!(error, "detections.nms_max_overlap = NaN is outside 0..=1 (overlap)");
}
