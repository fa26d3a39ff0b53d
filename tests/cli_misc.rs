//! `mottrack synth` and `mottrack config` messages, and the options every subcommand shares.

mod common;
use common::{DataRoot, mottrack, stderr_of, stdout_of};

#[test]
fn synth_requires_out_and_refuses_a_folder_that_holds_files() {
    let data = DataRoot::new();
    let output = data.mottrack(&["synth"]).assert().failure().code(2).get_output().clone();
    assert!(stderr_of(&output).contains("--out <DIR>"), "{}", stderr_of(&output));
    std::fs::create_dir_all(data.path("busy")).unwrap();
    std::fs::write(data.path("busy/keep.txt"), "mine").unwrap();
    let output = data.mottrack(&["synth", "--out", "busy"]).assert().failure().code(1).get_output().clone();
    assert!(
        stderr_of(&output)
            .contains("error: busy already holds files: choose an empty or new --out folder, or pass --force")
    );
    assert_eq!(std::fs::read_dir(data.path("busy")).unwrap().count(), 1, "nothing written");
    data.mottrack(&["synth", "--out", "busy", "--force", "-q"]).assert().success();
    assert!(data.path("busy/train/SYNTH-01/seqinfo.ini").is_file());
    assert!(data.path("busy/keep.txt").is_file());
}

#[test]
fn the_committed_benchmark_is_not_overwritten_by_default() {
    let root = env!("CARGO_MANIFEST_DIR");
    let output = mottrack()
        .current_dir(root)
        .args(["synth", "--out", "data/synth"])
        .assert()
        .failure()
        .code(1)
        .get_output()
        .clone();
    assert!(stderr_of(&output).contains("data/synth already holds files"));
}

#[test]
fn config_show_prints_a_built_in_config() {
    for name in ["baseline", "dice", "dice-memory", "strongsort", "sort", "bytetrack", "ocsort"] {
        let output = mottrack().args(["config", "show", name]).assert().success().get_output().clone();
        let file = std::fs::read_to_string(format!("{}/configs/{name}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(stdout_of(&output), file);
    }
    let output = mottrack().args(["config", "list"]).assert().success().get_output().clone();
    assert_eq!(stdout_of(&output), "baseline\ndice\ndice-memory\nstrongsort\nsort\nbytetrack\nocsort\n");
    let output = mottrack().args(["config", "show", "dice-memroy"]).assert().failure().code(1).get_output().clone();
    assert!(stderr_of(&output).contains("unknown variant \"dice-memroy\" (did you mean dice-memory?)"));
}

#[test]
fn quiet_verbose_and_data_are_accepted_by_every_subcommand() {
    for subcommand in ["run", "eval", "submit", "synth", "config", "explain", "compare", "plot", "report", "tune"] {
        let output = mottrack().args([subcommand, "--help"]).assert().success().get_output().clone();
        let help = stdout_of(&output);
        for flag in ["-q, --quiet", "-v, --verbose", "--data <DIR>"] {
            assert!(help.contains(flag), "{subcommand} --help lacks {flag}");
        }
    }
}

#[test]
fn every_folder_option_is_out_and_every_file_option_is_output() {
    for (subcommand, folder, file) in
        [("run", true, false), ("eval", false, true), ("submit", false, true), ("synth", true, false)]
    {
        let output = mottrack().args([subcommand, "--help"]).assert().success().get_output().clone();
        let help = stdout_of(&output);
        assert_eq!(help.contains("--out <DIR>"), folder, "{subcommand}");
        assert_eq!(help.contains("--output <FILE"), file, "{subcommand}");
    }
}
