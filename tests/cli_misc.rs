//! `mottrack synth` and `mottrack config` messages, the options every subcommand shares, and
//! the allocator options the binary sets.

mod common;
use common::{DataRoot, mottrack, stderr_of, stdout_of};

#[test]
fn synth_requires_out_and_refuses_a_folder_that_holds_files() {
    let data = DataRoot::new();
    let output = data.mottrack(&["synth"]).assert().failure().code(2).get_output().clone();
    assert!(stderr_of(&output).contains("--out <DIR>"), "{}", stderr_of(&output));
    std::fs::create_dir_all(data.path("busy")).unwrap();
    std::fs::write(data.path("busy/keep.txt"), "mine").unwrap();
    let output = data.fails(&["synth", "--out", "busy"]);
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
    let output = common::fails(mottrack().current_dir(root).args(["synth", "--out", "data/synth"]));
    assert!(stderr_of(&output).contains("data/synth already holds files"));
}

#[test]
fn config_show_prints_a_built_in_config() {
    for name in [
        "baseline",
        "dice",
        "dice-memory",
        "strongsort",
        "sort",
        "bytetrack",
        "ocsort",
        "botsort",
        "botsort-reid",
        "deepocsort",
    ] {
        let output = common::succeeds(mottrack().args(["config", "show", name]));
        let file = std::fs::read_to_string(format!("{}/configs/{name}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(stdout_of(&output), file);
    }
    let output = common::succeeds(mottrack().args(["config", "list"]));
    assert_eq!(
        stdout_of(&output),
        "baseline\ndice\ndice-memory\nstrongsort\nsort\nbytetrack\nocsort\nbotsort\nbotsort-reid\ndeepocsort\n"
    );
    let output = common::fails(mottrack().args(["config", "show", "dice-memroy"]));
    assert!(stderr_of(&output).contains("unknown variant \"dice-memroy\" (did you mean dice-memory?)"));
}

#[test]
fn quiet_verbose_and_data_are_accepted_by_every_subcommand() {
    for subcommand in ["run", "eval", "submit", "synth", "config", "explain", "compare", "plot", "report", "tune"] {
        let output = common::succeeds(mottrack().args([subcommand, "--help"]));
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
        let output = common::succeeds(mottrack().args([subcommand, "--help"]));
        let help = stdout_of(&output);
        assert_eq!(help.contains("--out <DIR>"), folder, "{subcommand}");
        assert_eq!(help.contains("--output <FILE"), file, "{subcommand}");
    }
}

/// MOT16-02 with gt and a feature file, and the results of baseline and dice on it.
fn mot16_with_results() -> DataRoot {
    let data = DataRoot::new();
    data.sequence("MOT16", "train", "MOT16-02", true);
    data.features("MOT16_train", "MOT16-02");
    data.mottrack(&["run", "--seq", "MOT16-02", "--variant", "baseline,dice", "-q"]).assert().success();
    data
}

#[test]
fn explain_compare_plot_and_report_find_sequences_in_the_data_root() {
    let data = mot16_with_results();
    let output = data.mottrack(&["explain", "--seq", "MOT16-02", "--results", "results"]).assert().success();
    let stdout = stdout_of(output.get_output());
    assert_eq!(stdout.lines().filter(|l| l.starts_with("totals: ")).count(), 2, "{stdout}");
    assert!(stdout.contains("equal to CLEAR's counts"), "{stdout}");
    let output = data.mottrack(&["compare", "--baseline", "baseline", "--benchmark", "mot16"]).assert().success();
    assert!(stdout_of(output.get_output()).contains("dice"), "{}", stdout_of(output.get_output()));
    data.mottrack(&["plot", "--kind", "bars", "--seq", "MOT16-02", "--output", "bars.svg"]).assert().success();
    assert!(std::fs::read_to_string(data.path("bars.svg")).unwrap().starts_with("<svg"));
    data.mottrack(&["report", "--seq", "MOT16-02", "--out", "report", "-q"]).assert().success();
    assert!(data.path("report/index.html").is_file());
    // --data is the data root everywhere; --mot-dir the split-folder override.
    std::fs::rename(data.path("data"), data.path("elsewhere")).unwrap();
    let output = data.fails(&["explain", "--seq", "MOT16-02"]);
    assert!(
        stderr_of(&output).contains("the data root data does not exist: pass --data DIR"),
        "{}",
        stderr_of(&output)
    );
    data.mottrack(&["explain", "--data", "elsewhere", "--seq", "MOT16-02"]).assert().success();
    data.mottrack(&["explain", "--mot-dir", "elsewhere/MOT16/train", "--seq", "MOT16-02"]).assert().success();
}

#[test]
fn tune_finds_its_sequences_and_features_in_the_data_root() {
    let data = mot16_with_results();
    std::fs::write(data.path("space.toml"), "base = \"baseline\"\nlifecycle.max_age = { int = [10, 40] }\n").unwrap();
    let output =
        data.succeeds(&["tune", "--space", "space.toml", "--seq", "MOT16-02", "--trials", "2", "--out", "tuned", "-q"]);
    assert!(stdout_of(&output).contains("HOTA"), "{}", stdout_of(&output));
    assert!(data.path("tuned/best.toml").is_file());
}

/// The binary's constructor sets mimalloc's options before mimalloc reads them (its verbose
/// mode prints each option as it is first read): a link order that ran it later would show
/// mimalloc's defaults (1 GiB, 10 ms) here.
#[cfg(target_os = "linux")]
#[test]
fn the_allocator_options_are_set_before_the_first_allocation() {
    let output = mottrack().arg("--version").env("MIMALLOC_VERBOSE", "1").assert().success().get_output().clone();
    let log = stderr_of(&output);
    assert!(log.contains("option 'arena_reserve': 262144 KiB"), "{log}");
    assert!(log.contains("option 'purge_delay': -1"), "{log}");
}

/// build.rs links the glibc Linux binary without PIE (unless `MOTTRACK_PIE=1` or a static
/// build): the loader has no relocations to apply at start (ELF type 2, `ET_EXEC`, not 3,
/// `ET_DYN`).
#[cfg(all(target_os = "linux", target_env = "gnu", not(target_feature = "crt-static")))]
#[test]
fn the_linux_binary_is_a_fixed_address_executable() {
    use std::io::Read;
    let mut header = [0_u8; 18];
    std::fs::File::open(env!("CARGO_BIN_EXE_mottrack")).unwrap().read_exact(&mut header).unwrap();
    assert_eq!(&header[..4], b"\x7fELF");
    // EI_DATA: 1 little-endian, 2 big-endian.
    let kind = [header[16], header[17]];
    let kind = if header[5] == 2 { u16::from_be_bytes(kind) } else { u16::from_le_bytes(kind) };
    let pie = option_env!("MOTTRACK_PIE") == Some("1");
    assert_eq!(kind, if pie { 3 } else { 2 }, "ELF type");
}
