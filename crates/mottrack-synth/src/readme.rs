//! The `README.md` written beside the benchmark: how it was made, its layout, and what each
//! sequence holds (its actors, and every occlusion gap of 5 frames or more).

use super::SyntheticSequence;
use super::gaps::{BASELINE_LIMIT, FLICKER_BELOW, MEMORY_LIMIT};
use std::fmt::Write;

/// The README text for `sequences` generated with `seed`.
pub fn readme_text(seed: u64, sequences: &[SyntheticSequence]) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "# Synthetic occlusion benchmark (generated, seed {seed})\n");
    let _ = writeln!(
        text,
        "Written by `mottrack synth --seed {seed}`; regenerate instead of editing. Nothing here comes from\n\
         MOTChallenge: the scenes are scripted and the detections simulated.\n\n\
         Layout (MOTChallenge train layout plus Deep SORT detection files):\n\n\
         - `train/<SEQ>/seqinfo.ini`, `train/<SEQ>/gt/gt.txt` (`frame,id,x,y,w,h,conf,class,visibility`;\n\
         \x20 class 1 pedestrian, 2 person on vehicle, 7 static person, 12 reflection, 3 parked vehicle, 9 occluder;\n\
         \x20 only conf-1 class-1 rows are evaluated), `train/<SEQ>/det/det.txt` (`frame,-1,x,y,w,h,score,-1,-1,-1`)\n\
         - `detections/<SEQ>.npy`: float32 matrix N x 138, the det.txt rows followed by a 128-d unit feature.\n\n\
         Gap = frames in which the detector missed an evaluated pedestrian between two detections of it.\n\
         Under {BASELINE_LIMIT} frames Deep SORT's cascade can keep the id (max_age 30); {BASELINE_LIMIT} to {} only the\n\
         occlusion memory can (memory_max_age 60); {MEMORY_LIMIT} or more, neither.\n",
        MEMORY_LIMIT - 1
    );
    for sequence in sequences {
        let scene = &sequence.scene;
        let stats = sequence.stats();
        let _ = writeln!(text, "## {}\n\n{}.\n", scene.name, scene.summary);
        let _ = writeln!(
            text,
            "{} frames at {} fps, {}x{}; {} gt rows ({} evaluated boxes of {} pedestrians); {} detections \
             ({} false positives, {} scored below 0.3).\n",
            scene.frames,
            scene.frame_rate,
            scene.width,
            scene.height,
            stats.gt_rows,
            stats.evaluated_boxes,
            stats.evaluated_ids,
            stats.detections,
            stats.false_positives,
            stats.low_scores
        );
        let _ = writeln!(
            text,
            "Gaps: {} of 1-{} frames (flicker), {} of {}-{}, {} of {}-{}, {} of {} or more.\n",
            stats.gaps.flicker,
            FLICKER_BELOW - 1,
            stats.gaps.short,
            FLICKER_BELOW,
            BASELINE_LIMIT - 1,
            stats.gaps.medium,
            BASELINE_LIMIT,
            MEMORY_LIMIT - 1,
            stats.gaps.long,
            MEMORY_LIMIT
        );
        let _ = writeln!(text, "| id | class | role | gaps of 5+ frames (first frame + length) |\n|---|---|---|---|");
        for actor in &scene.actors {
            let gaps: Vec<String> = sequence
                .gaps
                .iter()
                .filter(|g| g.id == actor.id && g.length >= FLICKER_BELOW)
                .map(|g| format!("{}+{}", g.first, g.length))
                .collect();
            let considered = if actor.kind.considered() { "" } else { ", conf 0" };
            let _ = writeln!(
                text,
                "| {} | {}{} | {} | {} |",
                actor.id,
                actor.kind.class(),
                considered,
                actor.role,
                gaps.join(", ")
            );
        }
        for occluder in &scene.occluders {
            let r = occluder.rect;
            let _ = writeln!(
                text,
                "| {} | {}, conf 0 | {} at x {}..{}, y {}..{} |  |",
                occluder.id,
                occluder.class,
                occluder.name,
                r.x,
                r.right(),
                r.y,
                r.bottom()
            );
        }
        text.push('\n');
    }
    text
}
