//! SORT, ByteTrack and OC-SORT against their reference outputs on three MOT17 sequences.

mod common;

use mottrack::io::detections::DetectionFile;
use mottrack::track::peers::run::{PeerVariant, track_peer_sequence};
use std::collections::HashMap;
use std::path::Path;

const SEQUENCES: [&str; 3] = ["MOT17-05-FRCNN", "MOT17-09-FRCNN", "MOT17-09-SDP"];

fn variant(text: &str) -> PeerVariant {
    toml::from_str(text).unwrap()
}

/// Reference rows keyed by (frame, id): the box.
fn reference(path: &Path) -> Vec<(u32, u64, [f64; 4])> {
    common::lines(path)
        .iter()
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let id: f64 = f[1].parse().unwrap();
            let b = [2, 3, 4, 5].map(|i| f[i].parse::<f64>().unwrap());
            (f[0].parse().unwrap(), id as u64, b)
        })
        .collect()
}

fn compare(shared: &Path, name: &str, text: &str, reference_dir: &str, tolerance: f64) -> Vec<String> {
    let config = variant(text);
    let mut report = Vec::new();
    for seq in SEQUENCES {
        let length = mottrack::io::seqinfo::SeqInfo::read(&shared.join("data/MOT17/train").join(seq))
            .unwrap()
            .length;
        let file = DetectionFile::read(&shared.join("data/detections/MOT17_train").join(format!("{seq}.npy")), length, 128)
            .unwrap();
        let output = track_peer_sequence(&file, &config.peer, |_| {}).unwrap();
        let ours: HashMap<(u32, u64), [f64; 4]> =
            output.rows.iter().map(|r| ((r.frame, r.id), [r.tlwh.x, r.tlwh.y, r.tlwh.w, r.tlwh.h])).collect();
        let refs = reference(&shared.join("reference/peers").join(reference_dir).join(format!("{seq}.txt")));
        let mut matched = 0;
        let mut first_bad = None;
        for &(frame, id, b) in &refs {
            match ours.get(&(frame, id)) {
                Some(o) if o.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tolerance) => matched += 1,
                other => {
                    if first_bad.is_none() {
                        first_bad = Some(format!("frame {frame} id {id} ref {b:?} ours {other:?}"));
                    }
                }
            }
        }
        let extra = output.rows.len() as i64 - matched as i64;
        report.push(format!("{name} {seq}: {matched}/{} matched, {extra} extra; first bad: {first_bad:?}", refs.len()));
    }
    report
}

#[test]
fn peers_match_their_references() {
    let Some(shared) = common::shared() else { return };
    let mut all = Vec::new();
    all.extend(compare(&shared, "sort", include_str!("../configs/sort.toml"), "sort", 0.005 + 1e-9));
    all.extend(compare(&shared, "bytetrack", include_str!("../configs/bytetrack.toml"), "bytetrack", 0.05 + 1e-9));
    all.extend(compare(&shared, "ocsort", include_str!("../configs/ocsort.toml"), "ocsort", 0.05 + 1e-9));
    for line in &all {
        eprintln!("{line}");
    }
    assert!(all.iter().all(|l| l.contains("0 extra; first bad: None")), "{all:#?}");
}
