//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The project's root (the folder of its `Cargo.toml`).
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Whether `MOTTRACK_REQUIRE_SHARED=1` (set by `.ci/run`): then every input a test needs
/// must be there, and a missing one fails the test instead of skipping it.
pub fn required() -> bool {
    std::env::var("MOTTRACK_REQUIRE_SHARED").is_ok_and(|v| v == "1")
}

/// Reports that `what` is missing, so that the test (or the part of it that needs `what`,
/// for the reason `why`) does not run; or panics when `MOTTRACK_REQUIRE_SHARED=1`. The one
/// place where a test may skip.
pub fn missing(what: &str, why: &str) {
    if required() {
        panic!("{what} not found, and MOTTRACK_REQUIRE_SHARED=1 requires it ({why})");
    }
    eprintln!("SKIPPED: {what} not found ({why})");
}

/// `../shared` beside the project, or `None` (with a message) when it is absent. With
/// `MOTTRACK_REQUIRE_SHARED=1` (set by `.ci/run`) a missing `../shared` fails the test
/// instead, so CI cannot pass by skipping.
pub fn shared() -> Option<PathBuf> {
    shared_with(&[])
}

/// [`shared`], which must also hold each of `paths` (relative to it).
pub fn shared_with(paths: &[&str]) -> Option<PathBuf> {
    let path = root().join("../shared");
    let needed = ["data", "reference"].iter().chain(paths).map(|p| path.join(p));
    match needed.into_iter().find(|p| !p.exists()) {
        None => Some(path),
        Some(absent) => {
            missing(&absent.display().to_string(), "the test needs the shared benchmark data");
            None
        }
    }
}

/// The first of the programs `names` found on `PATH`, or `None` (with a message, or a
/// panic when `MOTTRACK_REQUIRE_SHARED=1`) when there is none; `why` says what needs it.
pub fn program(names: &[&str], why: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let found =
        std::env::split_paths(&path).flat_map(|dir| names.iter().map(move |n| dir.join(n))).find(|c| c.is_file());
    if found.is_none() {
        missing(&format!("{} on PATH", names.join(" or ")), why);
    }
    found
}

/// The `mottrack` binary under test.
pub fn mottrack() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("mottrack").expect("the mottrack binary is built")
}

/// Lines of a text file.
pub fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .lines()
        .map(str::to_string)
        .collect()
}

/// Writes a 2-D `.npy` file (C order) with the given dtype descr ('<f8' or '<f4') and
/// optional header overrides, for bad-input tests.
pub fn write_npy(path: &Path, descr: &str, fortran: bool, shape: &[usize], values: &[f64]) {
    let shape_text = match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape_text}, }}",
        if fortran { "True" } else { "False" }
    );
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for v in values {
        match descr {
            "<f4" => bytes.extend_from_slice(&(*v as f32).to_le_bytes()),
            "<i4" => bytes.extend_from_slice(&(*v as i32).to_le_bytes()),
            _ => bytes.extend_from_slice(&v.to_le_bytes()),
        }
    }
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
}

/// `mottrack run --mot-dir MOT --detections DETS --out OUT` plus `extra` arguments.
pub fn run_command(mot_dir: &Path, detections: &Path, out: &Path, extra: &[&str]) -> assert_cmd::Command {
    let mut command = mottrack();
    command
        .arg("run")
        .args(extra)
        .arg("--mot-dir")
        .arg(mot_dir)
        .arg("--detections")
        .arg(detections)
        .arg("--out")
        .arg(out);
    command
}

/// `mottrack run` on the bundled benchmark (`data/synth`) into `out`, plus `extra` arguments.
pub fn bundled_run(out: &Path, extra: &[&str]) -> assert_cmd::Command {
    run_command(&root().join("data/synth/train"), &root().join("data/synth/detections"), out, extra)
}

/// `mottrack synth --crowd PEOPLE --frames FRAMES --seed PEOPLE --out DATA`: the crowd the
/// references were made on (`DATA/train/CROWD-<PEOPLE>`, `DATA/detections`).
pub fn synth_crowd(data: &Path, people: u32, frames: u32) {
    let (people, frames) = (people.to_string(), frames.to_string());
    mottrack()
        .args(["synth", "--crowd", &people, "--frames", &frames, "--seed", &people, "--out"])
        .arg(data)
        .assert()
        .success();
}

/// Every built-in tracker on the bundled benchmark into `dir/results` (no evaluation);
/// returns (gt split folder, results folder).
pub fn bundled_results(dir: &Path) -> (PathBuf, PathBuf) {
    let results = dir.join("results");
    bundled_run(&results, &["--quiet", "--no-eval"]).assert().success();
    (root().join("data/synth/train"), results)
}

/// The three MOT17 train sequences of `../shared` that have Deep SORT features.
pub const MOT17_FEATURE_SEQUENCES: [&str; 3] = ["MOT17-05-FRCNN", "MOT17-09-FRCNN", "MOT17-09-SDP"];

/// `mottrack run` on [`MOT17_FEATURE_SEQUENCES`] (`shared` is `../shared`) into `out`, plus
/// `extra` arguments.
pub fn mot17_run(shared: &Path, out: &Path, extra: &[&str]) -> assert_cmd::Command {
    let mut command =
        run_command(&shared.join("data/MOT17/train"), &shared.join("data/detections/MOT17_train"), out, extra);
    for sequence in MOT17_FEATURE_SEQUENCES {
        command.args(["--seq", sequence]);
    }
    command
}

/// `mottrack ARGS --mot-dir MOT --results RESULTS`.
pub fn results_command(args: &[&str], mot_dir: &Path, results: &Path) -> assert_cmd::Command {
    let mut command = mottrack();
    command.args(args).arg("--mot-dir").arg(mot_dir).arg("--results").arg(results);
    command
}

/// The stdout of `mottrack ARGS --mot-dir MOT --results RESULTS`, which must succeed.
pub fn on_results(args: &[&str], mot_dir: &Path, results: &Path) -> String {
    let output = results_command(args, mot_dir, results).output().unwrap();
    assert!(output.status.success(), "mottrack {args:?} failed: {}", stderr_of(&output));
    String::from_utf8(output.stdout).expect("stdout is UTF-8")
}

/// Runs `command`, which must succeed, and returns its output.
pub fn succeeds(command: &mut assert_cmd::Command) -> std::process::Output {
    command.assert().success().get_output().clone()
}

/// Runs `command`, which must fail with exit status 1, and returns its output.
pub fn fails(command: &mut assert_cmd::Command) -> std::process::Output {
    command.assert().failure().code(1).get_output().clone()
}

/// Runs `command`, which must fail with exit status 1 and exactly one `error:` line on stderr
/// holding every one of `needles`; returns the stderr.
pub fn fails_with(command: &mut assert_cmd::Command, needles: &[&str]) -> String {
    let stderr = stderr_of(&fails(command));
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "expected one error line, got:\n{stderr}");
    for needle in needles {
        assert!(errors[0].contains(needle), "{needle:?} not in {:?}", errors[0]);
    }
    stderr
}

/// The feature dimension of [`DataRoot`] feature files (mottrack's default).
pub const FEATURE_DIM: usize = 128;
/// Frames of every [`DataRoot`] sequence.
pub const FRAMES: u32 = 30;

/// A temp folder holding `data/` laid out as the MOTChallenge downloads unpack, with small
/// generated sequences: three people walking, gt, det/det.txt, and (on request) Deep SORT
/// feature files. Commands run with the temp folder as working directory, so `data/` is
/// the default data root.
pub struct DataRoot {
    /// The temp folder (working directory of the commands).
    pub dir: tempfile::TempDir,
}

impl DataRoot {
    /// An empty `data/`.
    pub fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("data")).unwrap();
        Self { dir }
    }

    /// `<temp>/<relative>`.
    pub fn path(&self, relative: &str) -> PathBuf {
        self.dir.path().join(relative)
    }

    /// The boxes of the three people in `frame` (1-based): (id, x, y, w, h).
    fn people(frame: u32) -> Vec<(u32, f64, f64, f64, f64)> {
        let t = f64::from(frame);
        vec![
            (1, 100.0 + 4.0 * t, 200.0, 40.0, 100.0),
            (2, 600.0 - 3.0 * t, 220.0, 45.0, 110.0),
            (3, 300.0, 400.0 + t, 50.0, 120.0),
        ]
    }

    /// `data/<bench>/<split>/<name>/` with seqinfo.ini, det/det.txt and, with `gt`, gt/gt.txt.
    pub fn sequence(&self, bench: &str, split: &str, name: &str, gt: bool) -> &Self {
        let dir = self.path(&format!("data/{bench}/{split}/{name}"));
        std::fs::create_dir_all(dir.join("det")).unwrap();
        std::fs::write(
            dir.join("seqinfo.ini"),
            format!("[Sequence]\nname={name}\nimDir=img1\nframeRate=30\nseqLength={FRAMES}\nimWidth=1920\nimHeight=1080\nimExt=.jpg\n"),
        )
        .unwrap();
        let mut det = String::new();
        let mut truth = String::new();
        for frame in 1..=FRAMES {
            for (id, x, y, w, h) in Self::people(frame) {
                det.push_str(&format!("{frame},-1,{},{},{w},{h},0.9,-1,-1,-1\n", x + 1.0, y - 1.0));
                truth.push_str(&format!("{frame},{id},{x},{y},{w},{h},1,1,1\n"));
            }
        }
        std::fs::write(dir.join("det/det.txt"), det).unwrap();
        if gt {
            std::fs::create_dir_all(dir.join("gt")).unwrap();
            std::fs::write(dir.join("gt/gt.txt"), truth).unwrap();
        }
        self
    }

    /// `data/detections/<folder>/<name>.npy`: the det.txt boxes with a per-person feature
    /// (N x (10 + 128), float64, the MOT16_POI layout).
    pub fn features(&self, folder: &str, name: &str) -> PathBuf {
        let path = self.path(&format!("data/detections/{folder}/{name}.npy"));
        let mut values = Vec::new();
        let mut rows = 0;
        for frame in 1..=FRAMES {
            for (id, x, y, w, h) in Self::people(frame) {
                values.extend_from_slice(&[f64::from(frame), -1.0, x + 1.0, y - 1.0, w, h, 0.9, -1.0, -1.0, -1.0]);
                let mut feature = vec![0.01; FEATURE_DIM];
                feature[id as usize * 7] = 1.0;
                values.extend(feature);
                rows += 1;
            }
        }
        write_npy(&path, "<f8", false, &[rows, 10 + FEATURE_DIM], &values);
        path
    }

    /// `mottrack ARGS` run in the temp folder.
    pub fn mottrack(&self, args: &[&str]) -> assert_cmd::Command {
        let mut command = mottrack();
        command.current_dir(self.dir.path()).env_remove("MOTTRACK_DATA").args(args);
        command
    }

    /// `mottrack ARGS` in the temp folder, which must succeed: its output.
    pub fn succeeds(&self, args: &[&str]) -> std::process::Output {
        succeeds(&mut self.mottrack(args))
    }

    /// `mottrack ARGS` in the temp folder, which must fail with exit status 1: its output.
    pub fn fails(&self, args: &[&str]) -> std::process::Output {
        fails(&mut self.mottrack(args))
    }
}

/// The stderr of a finished command, as text.
pub fn stderr_of(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The stdout of a finished command, as text.
pub fn stdout_of(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Runs `mottrack ARGS` to its end and returns its exit code, its stderr, and its peak
/// resident memory in KiB (the rusage `wait4` reports for that one child, so other children
/// never count). The child is forked (not spawned sharing this process's memory), so its
/// peak includes no more of this process than what is resident at the fork: a test that
/// compares peaks keeps this process small (its own test binary).
pub fn peak_memory_kib(args: &[&std::ffi::OsStr]) -> (Option<i32>, String, i64) {
    use std::io::Read;
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("mottrack"));
    child
        .args(args)
        .env_remove("MOTTRACK_DATA")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped());
    // An empty pre_exec makes std fork and exec instead of posix_spawn (which runs the child
    // in this process's memory until its exec, and the kernel counts that memory's peak).
    // SAFETY: the closure does nothing, so it is async-signal-safe.
    unsafe { std::os::unix::process::CommandExt::pre_exec(&mut child, || Ok(())) };
    // Reaped by the wait4 below, which also reports the child's own rusage.
    #[allow(clippy::zombie_processes)]
    let mut child = child.spawn().expect("mottrack starts");
    let mut stderr = String::new();
    child.stderr.take().expect("piped").read_to_string(&mut stderr).expect("stderr is text");
    let mut status = 0;
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: wait4 reaps this child (not yet waited for) and fills the two structs given.
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as libc::pid_t, "wait4 reaps the child");
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (code, stderr, usage.ru_maxrss)
}

/// The decompressed bytes of the golden file `tests/golden/<relative>` (gzip).
pub fn golden_gz(relative: &str) -> Vec<u8> {
    use std::io::Read;
    let path = root().join("tests/golden").join(relative);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
    let mut bytes = Vec::new();
    flate2::read::GzDecoder::new(file).read_to_end(&mut bytes).unwrap();
    bytes
}

/// `(frame, id) -> [x, y, w, h]` of a MOTChallenge result file's text (ids may print as
/// floats, `4.0`, as Deep OC-SORT's do); a repeated `(frame, id)` fails the test, naming
/// `origin`.
pub fn boxes_by_key(text: &str, origin: &str) -> std::collections::HashMap<(u32, u64), [f64; 4]> {
    let mut map = std::collections::HashMap::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let id = f[1].parse::<u64>().unwrap_or_else(|_| {
            let id = f[1].parse::<f64>().unwrap();
            assert!(id.fract() == 0.0 && id >= 0.0, "{origin}: id {id} in {line}");
            id as u64
        });
        let key = (f[0].parse().unwrap(), id);
        let b = [2, 3, 4, 5].map(|i| f[i].parse::<f64>().unwrap());
        assert!(map.insert(key, b).is_none(), "{origin}: duplicate row {line}");
    }
    map
}

/// peers.md's exactness criterion: every `reference` row reproduced in `ours` with the same
/// (frame, id) and every box value within `tolerance`, and no extra rows. `Ok` is the line
/// "LABEL: M / N reference rows matched, E extra rows" (also printed); `Err` adds the first
/// difference.
pub fn reference_rows_matched(
    label: &str,
    reference: &std::collections::HashMap<(u32, u64), [f64; 4]>,
    ours: &std::collections::HashMap<(u32, u64), [f64; 4]>,
    tolerance: f64,
) -> Result<String, String> {
    let mut keys: Vec<_> = reference.keys().collect();
    keys.sort();
    let (mut matched, mut first) = (0, None);
    for key in keys {
        let b = &reference[key];
        match ours.get(key) {
            Some(o) if o.iter().zip(b).all(|(x, y)| (x - y).abs() <= tolerance) => matched += 1,
            other => {
                first.get_or_insert_with(|| format!("frame {} id {}: reference {b:?}, ours {other:?}", key.0, key.1));
            }
        }
    }
    let extra = ours.len() - matched.min(ours.len());
    let line = format!("{label}: {matched} / {} reference rows matched, {extra} extra rows", reference.len());
    eprintln!("{line}");
    if matched == reference.len() && ours.len() == reference.len() {
        Ok(line)
    } else {
        Err(format!("{line}; first difference: {first:?}"))
    }
}

/// An identity camera-motion file `GMC-<name>.txt` of `frames` lines in `dir` (what the
/// references of synthetic sequences were made with).
pub fn identity_cmc(dir: &Path, name: &str, frames: u32) {
    std::fs::create_dir_all(dir).unwrap();
    let text: String =
        (0..frames).map(|k| format!("{k}\t1.000000\t0.000000\t0.000000\t0.000000\t1.000000\t0.000000\t\n")).collect();
    std::fs::write(dir.join(format!("GMC-{name}.txt")), text).unwrap();
}

/// The one table of hostile names every writer is tested with (as tracker folders, sequence
/// folders and `seqinfo.ini` names): spreadsheet formulas, cell and row forging for CSV and
/// Markdown, HTML, entities, wide and combining characters (`ä` precomposed and decomposed),
/// names equal but for case or punctuation (anchors must differ), a very long name. (The
/// classic `=cmd|' /C calc'!A0` holds a `/`, which no folder name can: `-C` here.)
pub fn hostile_names() -> Vec<String> {
    let mut names: Vec<String> = [
        "=cmd|' -C calc'!A0",
        "+1",
        "-x",
        "@SUM(1)",
        "a|b",
        "a,b\"c",
        "<script>alert(1)<\\script>",
        "&amp;",
        "名前",
        "\u{e4}",
        "a\u{308}",
        "Dice Memory",
        "dice-memory",
        "dice_memory",
        "dice.memory",
        "x`y`*z*[l](u)",
        "sp ace~tilde",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    names.push(format!("long-{}-end", "名".repeat(70)));
    names
}

/// Plans a run of `variants` on `<dir>/train/SEQ-01` with the features of
/// `<dir>/dets/SEQ-01.npy` (`feature_dim` values; the plan checks the file), lets `change`
/// alter that file, then runs the plan: each job's outcome, in the plan's order.
pub fn run_after_the_check(
    dir: &Path,
    variants: &[&str],
    feature_dim: usize,
    change: impl FnOnce(&Path),
) -> Vec<Result<PathBuf, String>> {
    use mottrack_run::{CameraMotionFiles, FeatureSource, RunRequest, plan, run};
    let (sequences, problems) = mottrack_data::mot::catalog::split_folder(&dir.join("train"), &["SEQ-01".to_string()]);
    assert!(problems.is_empty(), "{problems:?}");
    let names: Vec<String> = variants.iter().map(|v| v.to_string()).collect();
    let request = RunRequest {
        sequences,
        configs: mottrack_track::variants::built_in(&names).unwrap(),
        features: FeatureSource::Folder(dir.join("dets")),
        camera_motion: CameraMotionFiles::Folder(dir.join("cmc")),
        out_dir: dir.join("out"),
        feature_dim,
        skip_missing: false,
        force: false,
        progress: Default::default(),
        problems: Vec::new(),
    };
    let plan = plan(request).unwrap();
    change(&dir.join("dets/SEQ-01.npy"));
    let reports = run(&plan).unwrap();
    assert_eq!(reports.len(), variants.len());
    reports.into_iter().map(|r| r.outcome.map_err(|error| error.to_string())).collect()
}
