//! The HTML report is bounded by what it draws: a flickering tracker's 100 k boxes (an
//! identity switch on every box) make a page of a few hundred KB, not tens of MB; and a
//! sequence whose gt rows are all zero-marked (nothing scored) is reported as such instead of
//! failing the page.

mod common;
use std::path::Path;

/// `frames` frames of `people` standing still; the gt, a steady tracker, and one whose id of
/// every person alternates between two ids every frame.
fn flickering_benchmark(dir: &Path, frames: u32, people: u32) -> (std::path::PathBuf, std::path::PathBuf) {
    let mot = dir.join("mot");
    let results = dir.join("results");
    let sequence = mot.join("FLICK-01");
    std::fs::create_dir_all(sequence.join("gt")).unwrap();
    std::fs::write(
        sequence.join("seqinfo.ini"),
        format!("[Sequence]\nname=FLICK-01\nimDir=img1\nframeRate=30\nseqLength={frames}\nimWidth=1920\nimHeight=1080\nimExt=.jpg\n"),
    )
    .unwrap();
    let (mut gt, mut steady, mut flicker) = (String::new(), String::new(), String::new());
    for f in 1..=frames {
        for p in 0..people {
            let (x, y) = (20 + (p % 20) * 90, 20 + (p / 20) * 200);
            gt.push_str(&format!("{f},{},{x},{y},60,150,1,1,1.0\n", p + 1));
            steady.push_str(&format!("{f},{},{x},{y},60,150,1,-1,-1,-1\n", p + 1));
            flicker.push_str(&format!("{f},{},{x},{y},60,150,1,-1,-1,-1\n", 2 * (p + 1) + f % 2));
        }
    }
    std::fs::write(sequence.join("gt/gt.txt"), gt).unwrap();
    for (name, text) in [("steady", steady), ("flicker", flicker)] {
        std::fs::create_dir_all(results.join(name)).unwrap();
        std::fs::write(results.join(name).join("FLICK-01.txt"), text).unwrap();
    }
    (mot, results)
}

#[test]
fn a_flickering_tracker_makes_a_page_bounded_by_its_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let (mot, results) = flickering_benchmark(dir.path(), 1000, 100);
    let explain = common::on_results(&["explain", "--format", "json", "--kind", "idsw"], &mot, &results);
    let explain: serde_json::Value = serde_json::from_str(&explain).unwrap();
    let switches: u64 = explain["trackers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["sequences"][0]["totals"]["IDSW"].as_u64().unwrap())
        .sum();
    assert_eq!(switches, 100 * 999, "a switch in every frame but the first, for each person");
    let report = dir.path().join("report");
    common::results_command(&["report", "--baseline", "steady"], &mot, &results)
        .arg("--out")
        .arg(&report)
        .assert()
        .success();
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    // 49aac7c wrote 36.5 MB here (a rect per span and a mark per switch).
    assert!(html.len() < 1_000_000, "the page has {} bytes", html.len());
    assert_eq!(html.matches("data-plot=\"timeline\"").count(), 2, "both timelines are drawn");
    assert!(html.contains("frames per column"), "the caption says the timeline is drawn coarser");
    // Marks only where the events table links: at most its 25 rows.
    assert!(html.matches("class=\"mark\"").count() <= 25);
}

#[test]
fn a_sequence_without_scored_gt_is_reported_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let mot = dir.path().join("mot");
    let results = dir.path().join("results");
    for sequence in ["SYNTH-01", "SYNTH-02"] {
        let from = common::root().join("data/synth/train").join(sequence);
        std::fs::create_dir_all(mot.join(sequence).join("gt")).unwrap();
        std::fs::copy(from.join("seqinfo.ini"), mot.join(sequence).join("seqinfo.ini")).unwrap();
        let gt = std::fs::read_to_string(from.join("gt/gt.txt")).unwrap();
        // The gt boxes are the results of both trackers.
        for tracker in ["a", "b"] {
            std::fs::create_dir_all(results.join(tracker)).unwrap();
            let rows: String = gt
                .lines()
                .map(|l| {
                    let f: Vec<&str> = l.split(',').collect();
                    format!("{},{},{},{},{},{},1,-1,-1,-1\n", f[0], f[1], f[2], f[3], f[4], f[5])
                })
                .collect();
            std::fs::write(results.join(tracker).join(format!("{sequence}.txt")), rows).unwrap();
        }
        // SYNTH-02: every gt row zero-marked.
        let gt: String = if sequence == "SYNTH-02" {
            gt.lines()
                .map(|l| {
                    let mut f: Vec<&str> = l.split(',').collect();
                    f[6] = "0";
                    f.join(",") + "\n"
                })
                .collect()
        } else {
            gt
        };
        std::fs::write(mot.join(sequence).join("gt/gt.txt"), gt).unwrap();
    }
    common::results_command(&["eval", "--quiet"], &mot, &results).assert().success();
    let report = dir.path().join("report");
    common::results_command(&["report", "--baseline", "a"], &mot, &results)
        .arg("--out")
        .arg(&report)
        .assert()
        .success();
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert_eq!(html.matches("no scored ground truth").count(), 2, "said once per tracker on SYNTH-02");
    assert_eq!(html.matches("data-plot=\"timeline\"").count(), 2, "SYNTH-01's timelines are drawn");
}
