use super::*;

fn sequence(root: &Path, relative: &str) {
    let dir = root.join(relative);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("seqinfo.ini"), "[Sequence]\nseqLength=5\n").unwrap();
}

#[test]
fn a_name_finds_its_benchmark_split_and_detector_versions() {
    let temp = tempfile::tempdir().unwrap();
    let root = temp.path();
    sequence(root, "MOT16/train/MOT16-02");
    sequence(root, "MOT16/test/MOT16-01");
    for detector in ["DPM", "FRCNN", "SDP"] {
        sequence(root, &format!("MOT17/train/MOT17-09-{detector}"));
    }
    let data = DataRoot::new(root);
    assert_eq!(data.benchmarks(), ["MOT16", "MOT17"]);
    let found = data.find("MOT16-02").unwrap();
    assert_eq!((found[0].split, found[0].benchmark_folder.as_deref()), (Some(Split::Train), Some("MOT16")));
    assert_eq!(data.find("MOT16-01").unwrap()[0].split, Some(Split::Test));
    let names: Vec<String> = data.find("MOT17-09").unwrap().into_iter().map(|s| s.name).collect();
    assert_eq!(names, ["MOT17-09-DPM", "MOT17-09-FRCNN", "MOT17-09-SDP"]);
    let error = data.find("MOT16-2").unwrap_err().to_string();
    assert!(error.contains("did you mean MOT16-02"), "{error}");
    assert_eq!(data.split("mot16", Split::Train).unwrap().len(), 1);
    let candidates = data.feature_candidates(&found[0]);
    assert_eq!(candidates[0], root.join("detections/MOT16_train/MOT16-02.npy"));
    assert_eq!(candidates[1], root.join("detections/MOT16_POI_train/MOT16-02.npy"));
    let error = data.benchmark("MOT20").unwrap_err().to_string();
    assert!(error.contains("it holds MOT16, MOT17"), "{error}");
}

#[test]
fn a_split_list_names_the_splits_sequences() {
    let temp = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(temp.path().join("B/splits_txt")).unwrap();
    std::fs::write(temp.path().join("B/splits_txt/val.txt"), "v_1\n\nv_2\n").unwrap();
    assert_eq!(split_list(&temp.path().join("B"), Split::Val).unwrap().unwrap(), ["v_1", "v_2"]);
    assert!(split_list(&temp.path().join("B"), Split::Train).unwrap().is_none());
    std::fs::write(temp.path().join("B/splits_txt/val.txt"), "v_1\n../v\n").unwrap();
    let error = split_list(&temp.path().join("B"), Split::Val).unwrap_err().to_string();
    assert!(error.contains("val.txt:2"), "{error}");
}

#[test]
fn a_parent_of_split_folders_points_one_level_down() {
    let temp = tempfile::tempdir().unwrap();
    sequence(temp.path(), "MOT16/train/MOT16-02");
    let (_, problems) = split_folder(&temp.path().join("MOT16"), &[]);
    let message = problems[0].to_string();
    assert!(message.contains("did you mean") && message.contains("MOT16/train"), "{message}");
    let (found, problems) = split_folder(&temp.path().join("MOT16/train"), &["MOT16-02".into(), "X".into()]);
    assert_eq!(found.len(), 1);
    assert_eq!(problems.len(), 1);
    assert_eq!(found[0].benchmark_folder.as_deref(), Some("MOT16"));
}

#[test]
fn a_name_leaves_room_for_its_temporary_file_name() {
    assert!(sequence_name(&"a".repeat(230)).is_ok());
    assert!(sequence_name(&"a".repeat(231)).unwrap_err().to_string().contains("at most 230"));
    // `.<SEQ>.txt.tmp<PID>` of the longest name fits NAME_MAX (255).
    assert!(format!(".{}.txt.tmp{}", "a".repeat(230), u32::MAX).len() <= 255);
}

#[test]
fn odd_folder_names_in_a_split_folder_are_skipped_and_control_characters_refused() {
    let temp = tempfile::tempdir().unwrap();
    sequence(temp.path(), "train/S-01");
    sequence(temp.path(), &format!("train/{}", "a".repeat(231)));
    let (found, problems) = split_folder(&temp.path().join("train"), &[]);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(found.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(), ["S-01"]);
    assert_eq!(odd_folders(&temp.path().join("train")).len(), 1);
    sequence(temp.path(), "train/bad\nname");
    let (found, problems) = split_folder(&temp.path().join("train"), &[]);
    assert!(found.is_empty());
    assert!(matches!(&problems[..], [CatalogError::Folder(BadFolder::Control(_))]), "{problems:?}");
    assert!(
        problems[0].to_string().ends_with(
            "bad\\nname\": its name holds a control character (NUL, newline, escape, ...); rename the folder"
        )
    );
}
