//! Paths and outputs: sequence names cannot escape the results folder, every
//! `--output` is written the same way, outputs never replace inputs, stale temporary files
//! are cleaned, and odd entries of a results folder (links out of it, folders or FIFOs named
//! `SEQ.txt`) are refused by what they are. Results-folder locks are in `hardening_locks`.

mod common;
mod hardening_fixture;

use common::{DataRoot, stderr_of, stdout_of};
use hardening_fixture::{files_under, fixture, run};
use std::path::Path;

#[test]
fn seq_must_be_a_plain_folder_name_under_the_split_folder() {
    let data = fixture();
    let before = files_under(data.dir.path());
    let absolute = data.path("e/V").display().to_string();
    for bad in [absolute.as_str(), "../../../e/V", "a/b", "", ".", "..", "S-01/..", "x\ny", ".hidden"] {
        for command in [
            &["run", "--mot-dir", "data/B/train", "--variant", "sort", "--out", "out", "--seq"][..],
            &["eval", "--mot-dir", "data/B/train", "--results", "out", "--seq"],
        ] {
            let mut args = command.to_vec();
            args.push(bad);
            let output = data.mottrack(&args).output().unwrap();
            let stderr = stderr_of(&output);
            assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(stderr.contains("--seq") && stderr.contains("plain folder name"), "{args:?}: {stderr}");
        }
    }
    assert_eq!(files_under(data.dir.path()), before, "nothing was written");

    // `S-01` and `./S-01` are one sequence, run once.
    let output = run(&data, &["--seq", "S-01,./S-01", "--seq", "S-01/"]);
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("wrote 1 result file "), "{stderr}");
    assert_eq!(files_under(&data.path("out")), ["sort/S-01.txt", "sort/config.toml"]);
}

#[test]
fn the_library_refuses_path_like_names_too() {
    let data = fixture();
    let root = mottrack_data::mot::catalog::DataRoot::new(data.path("data"));
    let error = root.find("../../e/V").unwrap_err().to_string();
    assert!(error.contains("plain folder name"), "{error}");
    let (found, problems) =
        mottrack_data::mot::catalog::split_folder(&data.path("data/B/train"), &["../../../e/V".into()]);
    assert!(found.is_empty());
    assert!(problems[0].to_string().contains("plain folder name"), "{}", problems[0]);
}

/// The fixture after `mottrack run --variant sort` on both sequences (results in `out/sort`).
fn with_results() -> DataRoot {
    let data = fixture();
    let output = run(&data, &[]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    data
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success());
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).unwrap().file_type().is_fifo()
}

/// The 7 MOT16 test result files (one row each) in `dir`.
fn mot16_results(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    for n in ["01", "03", "06", "07", "08", "12", "14"] {
        std::fs::write(dir.join(format!("MOT16-{n}.txt")), "1,1,10,20,30,60,1,-1,-1,-1\n").unwrap();
    }
}

const EVAL: &[&str] = &["eval", "--mot-dir", "data/B/train", "--results", "out", "--format", "csv", "--quiet"];

#[test]
fn every_output_goes_to_stdout_fifos_devices_and_files_alike() {
    let data = with_results();
    let input = ["--mot-dir", "data/B/train", "--results", "out"];
    let commands: Vec<Vec<&str>> = vec![
        EVAL.to_vec(),
        [&["explain"][..], &input, &["--format", "csv"]].concat(),
        [&["compare"][..], &input, &["--baseline", "sort", "--format", "csv"]].concat(),
        [&["plot"][..], &input, &["--kind", "bars"]].concat(),
    ];
    for command in &commands {
        let file = data.path("report.out");
        let _ = std::fs::remove_file(&file);
        let output = data.mottrack(&[&command[..], &["--output", "report.out"]].concat()).output().unwrap();
        assert!(output.status.success(), "{command:?}: {}", stderr_of(&output));
        let expected = std::fs::read(&file).unwrap();
        assert!(!expected.is_empty());

        // `-` is standard output, and no file named `-` appears.
        let output = data.mottrack(&[&command[..], &["--output", "-"]].concat()).output().unwrap();
        assert!(output.status.success(), "{command:?} -: {}", stderr_of(&output));
        assert_eq!(output.stdout, expected, "{command:?} --output -");
        assert!(!data.path("-").exists());

        // /dev/stdout is written through (it used to fail: a rename onto /dev).
        let output = data.mottrack(&[&command[..], &["--output", "/dev/stdout"]].concat()).output().unwrap();
        assert!(output.status.success(), "{command:?} /dev/stdout: {}", stderr_of(&output));
        assert_eq!(output.stdout, expected, "{command:?} --output /dev/stdout");

        // A FIFO stays a FIFO and its reader gets the bytes.
        let fifo = data.path("pipe");
        let _ = std::fs::remove_file(&fifo);
        mkfifo(&fifo);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        let output = data.mottrack(&[&command[..], &["--output", "pipe"]].concat()).output().unwrap();
        assert!(output.status.success(), "{command:?} fifo: {}", stderr_of(&output));
        assert_eq!(reader.join().unwrap(), expected, "{command:?} --output FIFO");
        assert!(is_fifo(&fifo), "{command:?}: the FIFO was replaced by a regular file");

        // /dev/null is written through and stays a device.
        let output = data.mottrack(&[&command[..], &["--output", "/dev/null"]].concat()).output().unwrap();
        assert!(output.status.success(), "{command:?} /dev/null: {}", stderr_of(&output));
    }
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null is still a device");

    // submit: the zip on standard output, the listing on standard error.
    mot16_results(&data.path("test-results"));
    let output = data
        .mottrack(&["submit", "--results", "test-results", "--benchmark", "MOT16", "--output", "-"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(output.stdout.starts_with(b"PK\x03\x04"), "a zip on stdout");
    assert!(stderr_of(&output).contains("packed 7 MOT16 sequences, 7 rows, into standard output"));
    let output = data
        .mottrack(&["submit", "--results", "test-results", "--benchmark", "MOT16", "--output", "sub.zip"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert_eq!(std::fs::read(data.path("sub.zip")).unwrap(), output_zip(&data));
}

fn output_zip(data: &DataRoot) -> Vec<u8> {
    data.mottrack(&["submit", "--results", "test-results", "--benchmark", "MOT16", "--output", "-"])
        .output()
        .unwrap()
        .stdout
}

#[test]
fn outputs_never_replace_the_inputs() {
    let data = with_results();
    let result = data.path("out/sort/S-01.txt");
    let result_bytes = std::fs::read(&result).unwrap();
    let gt = data.path("data/B/train/S-02/gt/gt.txt");
    let gt_bytes = std::fs::read(&gt).unwrap();
    std::os::unix::fs::symlink(&gt, data.path("gt-link.txt")).unwrap();
    for (output, what) in [
        ("out/sort/S-01.txt", "the result file of sort on S-01"),
        ("data/B/train/S-02/gt/gt.txt", "the gt file of S-02"),
        ("gt-link.txt", "the gt file of S-02"),
        ("data/B/train/S-01/seqinfo.ini", "the seqinfo.ini of S-01"),
    ] {
        for command in [EVAL, &["explain", "--mot-dir", "data/B/train", "--results", "out"]] {
            let output = data.mottrack(&[command, &["--output", output]].concat()).output().unwrap();
            let stderr = stderr_of(&output);
            assert_eq!(output.status.code(), Some(1), "{command:?} {output:?}: {stderr}");
            assert!(
                stderr.contains(&format!("is an input of this command ({what}); choose another output path")),
                "{stderr}"
            );
        }
    }
    assert_eq!(std::fs::read(&result).unwrap(), result_bytes);
    assert_eq!(std::fs::read(&gt).unwrap(), gt_bytes);

    // submit onto one of the files it packs.
    mot16_results(&data.path("test-results"));
    let packed = data.path("test-results/MOT16-03.txt");
    let before = std::fs::read(&packed).unwrap();
    let output = data
        .mottrack(&[
            "submit",
            "--results",
            "test-results",
            "--benchmark",
            "MOT16",
            "--output",
            "test-results/MOT16-03.txt",
        ])
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is an input of this command (the result file of MOT16-03)"), "{stderr}");
    assert_eq!(std::fs::read(&packed).unwrap(), before);

    // synth over a folder of unrelated files: refused without --force; with it, only the
    // benchmark's own files are written and nothing else is deleted.
    let folder = data.path("mine");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("README.md"), "my notes").unwrap();
    std::fs::write(folder.join("notes.txt"), "keep me").unwrap();
    let output = data.mottrack(&["synth", "--out", "mine", "--quiet"]).output().unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(stderr_of(&output).contains("already holds files"), "{}", stderr_of(&output));
    assert_eq!(std::fs::read_to_string(folder.join("README.md")).unwrap(), "my notes");
    let output = data.mottrack(&["synth", "--out", "mine", "--force", "--quiet"]).output().unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert_eq!(std::fs::read_to_string(folder.join("notes.txt")).unwrap(), "keep me");
}

#[test]
fn temporary_files_of_killed_runs_are_removed_and_never_packed_or_read() {
    let data = with_results();
    // pid 4294967295 is above any Linux pid_max: never alive. pid 1 always is.
    let dead = data.path("out/sort/.S-01.txt.tmp4294967295");
    let alive = data.path("out/sort/.S-01.txt.tmp1");
    std::fs::write(&dead, "1,1,0,0,1,1,1,-1,-1,-1\n").unwrap();
    std::fs::write(&alive, "partial").unwrap();
    // eval never reads them, and says so with -v.
    let output = data
        .mottrack(&["-v", "eval", "--mot-dir", "data/B/train", "--results", "out", "--format", "csv"])
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains(".S-01.txt.tmp1 (a hidden or temporary file, never read)"), "{stderr}");
    let output = run(&data, &[]);
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "note: removed {}, a temporary file left by process 4294967295, which is no longer running",
            Path::new("out/sort/.S-01.txt.tmp4294967295").display()
        )),
        "{stderr}"
    );
    assert!(!dead.exists());
    assert!(alive.exists(), "the temporary file of a live process stays");

    // submit skips them (said with -v) and never packs them.
    mot16_results(&data.path("test-results"));
    std::fs::write(data.path("test-results/.MOT16-01.txt.tmp4294967295"), "1,1,0,0,1,1,1\n").unwrap();
    let output = data
        .mottrack(&["-v", "submit", "--results", "test-results", "--benchmark", "MOT16", "--output", "sub.zip"])
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains(".MOT16-01.txt.tmp4294967295 (a hidden or temporary file)"), "{stderr}");
    assert!(stdout_of(&output).contains("packed 7 MOT16 sequences, 7 rows"), "{}", stdout_of(&output));
    let zip = std::fs::read(data.path("sub.zip")).unwrap();
    assert!(!zip.windows(4).any(|w| w == b".tmp"), "no temporary file in the zip");
}

#[test]
fn links_out_of_a_results_folder_and_non_files_named_seq_txt_are_refused_as_what_they_are() {
    let data = with_results();
    std::fs::write(data.path("secret.txt"), "SECRET-FIRST-LINE\n").unwrap();
    let target = data.path("out/sort/S-02.txt");
    let secret = data.path("secret.txt");
    type Make = Box<dyn Fn(&Path)>;
    let cases: Vec<(&str, Make)> = vec![
        ("is a link to", Box::new(move |p: &Path| std::os::unix::fs::symlink(&secret, p).unwrap())),
        ("is a folder, not a file", Box::new(|p: &Path| std::fs::create_dir(p).unwrap())),
        ("is a FIFO, not a file", Box::new(|p: &Path| mkfifo(p))),
        (
            "is a dangling link (to nowhere.txt",
            Box::new(|p: &Path| std::os::unix::fs::symlink("nowhere.txt", p).unwrap()),
        ),
    ];
    for (needle, make) in &cases {
        std::fs::remove_file(&target).or_else(|_| std::fs::remove_dir(&target)).unwrap();
        make(&target);
        let output = data.mottrack(EVAL).timeout(std::time::Duration::from_secs(120)).output().unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "{needle}: {stderr}");
        assert!(stderr.contains(&format!("S-02.txt: {needle}")), "{needle}: {stderr}");
        assert!(!stderr.contains("SECRET") && !stderr.contains("not found"), "{stderr}");
    }

    mot16_results(&data.path("test-results"));
    let target = data.path("test-results/MOT16-06.txt");
    for (needle, make) in &cases {
        std::fs::remove_file(&target).or_else(|_| std::fs::remove_dir(&target)).unwrap();
        make(&target);
        let output = data
            .mottrack(&["submit", "--results", "test-results", "--benchmark", "MOT16", "--output", "sub.zip"])
            .timeout(std::time::Duration::from_secs(120))
            .output()
            .unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "{needle}: {stderr}");
        assert!(stderr.contains(&format!("MOT16-06.txt: {needle}")), "{needle}: {stderr}");
        assert!(!stderr.contains("missing") && !stderr.contains("SECRET"), "{needle}: {stderr}");
        assert!(!data.path("sub.zip").exists());
    }
}

/// A config named `gt` (the built-in sort renamed) in `gt2.toml`.
fn config_named_gt(data: &DataRoot) {
    let output = data.mottrack(&["config", "show", "sort"]).output().unwrap();
    let text = stdout_of(&output).replacen("name = \"sort\"", "name = \"gt\"", 1);
    assert!(text.contains("name = \"gt\""));
    std::fs::write(data.path("gt2.toml"), text).unwrap();
}

#[test]
fn an_out_inside_or_around_the_inputs_is_refused_and_force_clears_only_result_files() {
    let data = fixture();
    config_named_gt(&data);
    let before = files_under(&data.path("data"));
    let gt = data.path("data/B/train/S-01/gt/gt.txt");
    let gt_bytes = std::fs::read(&gt).unwrap();
    for out in ["data/B/train/S-01", "data/B/train/S-01/new", "data/B/train", "data", "."] {
        let args = ["run", "--mot-dir", "data/B/train", "--config", "gt2.toml", "--no-eval", "--force", "--out", out];
        let output = data.mottrack(&args).output().unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "--out {out}: {stderr}");
        assert!(stderr.contains("--out") && stderr.contains("choose an --out outside"), "--out {out}: {stderr}");
    }
    assert_eq!(std::fs::read(&gt).unwrap(), gt_bytes);
    assert_eq!(files_under(&data.path("data")), before, "nothing written or removed under the data");

    // --force replaces the result files and config.toml of the run's sequences only: not other
    // .txt files, and a link named like a result file is not followed.
    let data = with_results();
    std::fs::write(data.path("secret.txt"), "secret").unwrap();
    std::fs::write(data.path("out/sort/notes.txt"), "my notes").unwrap();
    std::fs::write(data.path("out/sort/S-99.txt"), "not a sequence of the split").unwrap();
    std::fs::remove_file(data.path("out/sort/S-02.txt")).unwrap();
    std::os::unix::fs::symlink("../../secret.txt", data.path("out/sort/S-02.txt")).unwrap();
    let config = data.path("out/sort/config.toml");
    std::fs::write(&config, std::fs::read_to_string(&config).unwrap() + "\n# changed\n").unwrap();
    let output = run(&data, &["--seq", "S-01"]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    let output = run(&data, &["--seq", "S-01", "--force"]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert_eq!(std::fs::read_to_string(data.path("out/sort/notes.txt")).unwrap(), "my notes");
    assert!(data.path("out/sort/S-99.txt").exists());
    assert_eq!(std::fs::read_to_string(data.path("secret.txt")).unwrap(), "secret");
    assert!(data.path("out/sort/S-01.txt").is_file());
}

#[test]
fn a_planted_link_as_lock_file_or_temporary_file_is_never_followed() {
    let data = fixture();
    std::fs::write(data.path("precious.txt"), "precious").unwrap();
    std::fs::create_dir_all(data.path("out")).unwrap();
    std::os::unix::fs::symlink("../precious.txt", data.path("out/.mottrack.lock")).unwrap();
    let output = run(&data, &[]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(".mottrack.lock") && stderr.contains("not a regular file"), "{stderr}");
    assert_eq!(std::fs::read_to_string(data.path("precious.txt")).unwrap(), "precious");
    assert!(!data.path("out/sort").exists(), "nothing written");
}

/// `sub/test/MOT16-NN/seqinfo.ini` (seqLength 5) for the 7 MOT16 test sequences.
fn mot16_test_split(data: &DataRoot) {
    for n in ["01", "03", "06", "07", "08", "12", "14"] {
        let dir = data.path(&format!("sub/test/MOT16-{n}"));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("seqinfo.ini"), "[Sequence]\nseqLength=5\n").unwrap();
    }
}

#[test]
fn submit_refuses_to_write_over_a_seqinfo_ini_it_reads() {
    let data = DataRoot::new();
    mot16_test_split(&data);
    mot16_results(&data.path("test-results"));
    let seqinfo = data.path("sub/test/MOT16-01/seqinfo.ini");
    let args = ["submit", "--results", "test-results", "--benchmark", "MOT16", "--mot-dir", "sub/test", "--output"];
    let output = data.mottrack(&[&args[..], &["sub/test/MOT16-01/seqinfo.ini"]].concat()).output().unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "seqinfo.ini: is an input of this command (the seqinfo.ini of MOT16-01); choose another output path"
        ),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&seqinfo).unwrap(), "[Sequence]\nseqLength=5\n");
    let output = data.mottrack(&[&args[..], &["test-results/MOT16-03.txt"]].concat()).output().unwrap();
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains(
            "MOT16-03.txt: is an input of this command (the result file of MOT16-03); choose another output path"
        ),
        "{stderr}"
    );
}

#[test]
fn only_this_tools_temporary_names_are_removed_and_only_once_every_check_passed() {
    let data = with_results();
    let dead = 4294967295u32;
    let user = [data.path(&format!("out/sort/.notes.tmp{dead}")), data.path(&format!("out/.x.tmp{dead}"))];
    for path in &user {
        std::fs::write(path, "the user's").unwrap();
    }
    let ours = data.path(&format!("out/sort/.S-01.txt.tmp{dead}"));
    std::fs::write(&ours, "partial").unwrap();
    // Refused (another config's results): nothing removed.
    let config = data.path("out/sort/config.toml");
    let original = std::fs::read_to_string(&config).unwrap();
    std::fs::write(&config, format!("{original}\n# changed\n")).unwrap();
    let output = run(&data, &[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(ours.exists(), "removed before the refusal");
    std::fs::write(&config, original).unwrap();
    let config_tmp = data.path(&format!("out/sort/.config.toml.tmp{dead}"));
    std::fs::write(&config_tmp, "partial").unwrap();
    let output = run(&data, &[]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(!ours.exists() && !config_tmp.exists(), "{}", stderr_of(&output));
    for path in &user {
        assert_eq!(std::fs::read_to_string(path).unwrap(), "the user's", "{}", path.display());
    }
}

#[test]
fn submit_fails_early_on_a_huge_binary_file_without_reading_it_whole() {
    let data = DataRoot::new();
    mot16_results(&data.path("test-results"));
    // 300 MB of zeros, sparse on disk.
    let file = std::fs::File::create(data.path("test-results/MOT16-01.txt")).unwrap();
    file.set_len(300 << 20).unwrap();
    let (results, zip) = (data.path("test-results"), data.path("sub.zip"));
    let args = ["submit".as_ref(), "--results".as_ref(), results.as_os_str(), "--benchmark".as_ref(), "MOT16".as_ref()];
    let args: Vec<&std::ffi::OsStr> = args.into_iter().chain(["--output".as_ref(), zip.as_os_str()]).collect();
    let (code, stderr, peak) = common::peak_memory_kib(&args);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("MOT16-01.txt") && stderr.contains("binary data"), "{stderr}");
    assert!(peak < 150 << 10, "peak RSS of submit: {peak} KiB");
}

#[test]
fn an_odd_folder_name_in_the_split_folder_is_skipped_not_fatal() {
    let data = fixture();
    // (A name with a control character is refused instead: tests/messages.rs.)
    let odd = data.path(&format!("data/B/train/{}", "a".repeat(231)));
    std::fs::create_dir_all(&odd).unwrap();
    std::fs::write(odd.join("seqinfo.ini"), "[Sequence]\nseqLength=30\n").unwrap();
    let output = run(&data, &["-v"]);
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("wrote 2 result files"), "{stderr}");
    assert!(stderr.contains("note: skipped the folder") && stderr.contains("not a valid sequence name"), "{stderr}");
    assert!(!stderr.contains("--seq"), "{stderr}");
}

#[test]
fn quiet_silences_notes_but_not_errors() {
    let data = with_results();
    let dead = data.path("out/sort/.S-01.txt.tmp4294967295");
    std::fs::write(&dead, "partial").unwrap();
    let output = run(&data, &["-q"]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(!dead.exists());
    assert_eq!(stderr_of(&output), "", "-q prints nothing on success");

    std::fs::create_dir_all(data.path("tr")).unwrap();
    mot16_results(&data.path("tr/one"));
    std::fs::remove_file(data.path("tr/one/MOT16-14.txt")).unwrap();
    let args = ["submit", "--results", "tr", "--benchmark", "MOT16", "--allow-missing", "--output", "sub.zip"];
    let output = data.mottrack(&args).output().unwrap();
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("packing one (the one tracker in tr)") && stderr.contains("MOT16-14"), "{stderr}");
    let output = data.mottrack(&[&["-q"][..], &args].concat()).output().unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert_eq!(stderr_of(&output), "");
}

#[test]
fn run_help_names_the_report_sub_folders_as_they_are_made() {
    let output = common::mottrack().args(["run", "--help"]).output().unwrap();
    let help = stdout_of(&output).split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(help.contains("last two components of the split folder"), "{help}");
    assert!(!help.contains("<BENCH>-<split>"), "{help}");
}

#[test]
fn results_of_sequences_the_run_does_not_know_are_never_put_under_another_config() {
    // out/sort holds sort's results of the B split; a run of a changed sort config on another
    // split (its only sequence O-01) must not leave them beside its config.toml.
    let data = fixture();
    data.sequence("C", "train", "O-01", true);
    assert!(run(&data, &[]).status.success());
    let old = std::fs::read(data.path("out/sort/S-01.txt")).unwrap();
    let changed = mottrack_track::config::BUILT_IN.iter().find(|(n, _)| *n == "sort").unwrap().1;
    let changed = changed.replacen("max_age = 1", "max_age = 5", 1);
    assert!(changed.contains("max_age = 5"), "the sort config has max_age = 1");
    std::fs::write(data.path("sortB.toml"), changed).unwrap();
    let other = |extra: &[&str]| {
        let mut args = vec!["run", "--mot-dir", "data/C/train", "--config", "sortB.toml", "--no-eval", "--out", "out"];
        args.extend_from_slice(extra);
        data.mottrack(&args).output().unwrap()
    };
    let output = other(&[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(stderr_of(&output).contains("holds results of a different config"), "{}", stderr_of(&output));
    let output = other(&["--force"]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("S-01.txt, S-02.txt hold results of other sequences"), "{stderr}");
    assert_eq!(std::fs::read(data.path("out/sort/S-01.txt")).unwrap(), old, "nothing replaced");
    assert!(!data.path("out/sort/O-01.txt").exists(), "nothing written");
}
