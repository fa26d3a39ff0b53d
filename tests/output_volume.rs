//! Output volume: skipped work is one line per reason (the list under `-v`), and `compare`
//! shows a short set of fields unless `--fields` asks for others.

mod common;
use common::{DataRoot, stderr_of, stdout_of};

/// Three MOT17 train sequences with det.txt and gt, no feature files.
fn three_plain() -> DataRoot {
    let data = DataRoot::new();
    for name in ["MOT17-02-FRCNN", "MOT17-04-FRCNN", "MOT17-09-SDP"] {
        data.sequence("MOT17", "train", name, true);
    }
    data
}

#[test]
fn skipped_variants_are_one_line_per_reason_and_listed_under_verbose() {
    let data = three_plain();
    std::fs::remove_file(data.path("data/MOT17/train/MOT17-04-FRCNN/det/det.txt")).unwrap();
    std::fs::remove_file(data.path("data/MOT17/train/MOT17-09-SDP/det/det.txt")).unwrap();
    let args = ["run", "--benchmark", "MOT17", "--skip-missing", "--out", "res", "-q"];
    let stderr = stderr_of(&data.succeeds(&args));
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(
        lines,
        [
            "skipped botsort, botsort-reid, deepocsort on 3 sequences: no camera-motion files (docs/trackers.md, \"Camera motion\"); -v lists them",
            "skipped baseline, dice, dice-memory, strongsort on 3 sequences: no feature files (docs/data.md, \"Getting MOT16/MOT17 and the Deep SORT detection files\"); -v lists them",
            "note: not run (--skip-missing) on 2 inputs: detection file not found (expected <SEQ>/det/det.txt); -v lists them",
        ],
        "{stderr}"
    );
    let verbose = stderr_of(&data.succeeds(&[&args[..6], &["-v"]].concat()));
    let listed = verbose
        .lines()
        .filter(|l| l.starts_with("  skipped baseline, dice, dice-memory, strongsort on MOT17-"))
        .count();
    assert_eq!(listed, 3, "{verbose}");
    assert!(verbose.contains("  data/MOT17/train/MOT17-04-FRCNN/det/det.txt: detection file not found"), "{verbose}");
}

#[test]
fn compare_shows_a_short_default_set_of_fields_and_takes_others() {
    let data = three_plain();
    data.succeeds(&["run", "--benchmark", "MOT17", "--variant", "sort,bytetrack", "--out", "res", "--no-eval"]);
    let metric_rows = |stdout: &str| -> Vec<String> {
        let mut names: Vec<String> = stdout
            .lines()
            .skip_while(|l| !l.starts_with("COMBINED"))
            .skip(2)
            .take_while(|l| !l.is_empty())
            .map(|l| l.split_whitespace().next().unwrap().to_string())
            .collect();
        names.sort();
        names
    };
    let stdout = stdout_of(&data.succeeds(&["compare", "--results", "res", "--baseline", "sort"]));
    assert_eq!(
        metric_rows(&stdout),
        ["AssA", "CLR_FN", "CLR_FP", "DetA", "Frag", "HOTA", "IDF1", "IDSW", "MOTA"],
        "{stdout}"
    );
    let stdout =
        stdout_of(&data.succeeds(&["compare", "--results", "res", "--baseline", "sort", "--fields", "HOTA,IDSW"]));
    assert_eq!(metric_rows(&stdout), ["HOTA", "IDSW"], "{stdout}");
    let all = stdout_of(&data.succeeds(&["compare", "--results", "res", "--baseline", "sort", "--fields", "all"]));
    assert!(metric_rows(&all).len() > 40, "{all}");
    let stderr =
        stderr_of(&data.fails(&["compare", "--results", "res", "--baseline", "sort", "--fields", "HOTA,MOTTA"]));
    assert!(stderr.contains("--fields: no field MOTTA; the fields are HOTA, DetA,"), "{stderr}");
    // eval's --metrics chooses families; compare's columns are --fields, and it says so.
    let stderr = stderr_of(&data.fails(&["compare", "--results", "res", "--baseline", "sort", "--metrics", "clear"]));
    assert!(stderr.contains("choose the table's columns with --fields"), "{stderr}");
}
