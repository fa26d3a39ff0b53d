//! `mottrack import`: bring your own detections and embeddings into Deep SORT's feature
//! layout (`<data>/detections/<BENCH>_<split>/<SEQ>.npy`), checked and written atomically.

use crate::cli::Common;
use anyhow::{Context, Result, bail};
use clap::Args;
use mottrack_core::error::ShowPath as _;
use mottrack_data::io::import::{ImportFormat, ImportRequest, import};
use mottrack_data::mot::seqinfo::SeqInfo;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

// Arguments of `mottrack import` (no doc comment: see `cli::Command`).
#[derive(Debug, Args)]
#[command(
    after_help = "Examples and details: mottrack import --help",
    after_long_help = concat!(
        "Examples:\n",
        "  # your detector's det.txt and a row-aligned N x D embeddings .npy\n",
        "  mottrack import --format mot --det data/MOT17/train/MOT17-09-FRCNN/det/det.txt \\\n",
        "      --features feats/MOT17-09-FRCNN.npy --output data/detections/MOT17_train/MOT17-09-FRCNN.npy\n",
        "\n",
        "  # ByteTrack/YOLOX-style frame,id,x,y,w,h,score rows\n",
        "  mottrack import --format bytetrack --det yolox/MOT17-09-FRCNN.txt --features emb.npy \\\n",
        "      --seqinfo data/MOT17/train/MOT17-09-FRCNN --output data/detections/MOT17_train/MOT17-09-FRCNN.npy\n",
        "\n",
        "  # BoxMOT's cache: dets/<SEQ>.txt and embs/<reid>/<SEQ>.txt\n",
        "  mottrack import --format boxmot --det runs/dets_n_embs/yolox_x/dets/MOT17-09-FRCNN.txt \\\n",
        "      --features runs/dets_n_embs/yolox_x/embs/osnet_x1_0/MOT17-09-FRCNN.txt \\\n",
        "      --seqinfo data/MOT17/train/MOT17-09-FRCNN --output data/detections/MOT17_train/MOT17-09-FRCNN.npy\n",
        "\n",
        "Checks row counts, frames against seqLength, finite values, positive box sizes and ",
        "duplicate rows; writes float64 rows frame,-1,x,y,w,h,score,-1,-1,-1 + the embedding, ",
        "in frame order, and <SEQ>.source.toml beside it saying where they came from. See docs/data.md.",
    )
)]
pub struct ImportArgs {
    /// mot, bytetrack or boxmot
    ///
    /// mot: a MOTChallenge det.txt (frame,id,x,y,w,h,score,...); bytetrack: ByteTrack/YOLOX
    /// result files (the same columns, the id dropped); boxmot: BoxMOT's cached
    /// dets/<SEQ>.txt (`frame x1 y1 x2 y2 conf cls`, `#` comments).
    #[arg(long, value_name = "NAME", value_parser = crate::cli::named::<ImportFormat>(), ignore_case = true, hide_possible_values = true)]
    pub format: ImportFormat,

    /// The detections file
    #[arg(long, value_name = "FILE")]
    pub det: PathBuf,

    /// Row-aligned embeddings (N x D)
    ///
    /// A `.npy` of float16, float32 or float64 (any D, e.g. 512 or 2048), or a text matrix
    /// (BoxMOT's embs/<reid>/<SEQ>.txt). Without it, boxes and scores only (for SORT,
    /// ByteTrack and OC-SORT).
    #[arg(long, value_name = "FILE")]
    pub features: Option<PathBuf>,

    /// The sequence's seqinfo.ini (or its folder)
    ///
    /// Frames are checked against its seqLength. Default: the seqinfo.ini two folders above
    /// a `<SEQ>/det/det.txt`.
    #[arg(long, value_name = "PATH")]
    pub seqinfo: Option<PathBuf>,

    /// The `.npy` to write
    ///
    /// Usually `<data>/detections/<BENCH>_<split>/<SEQ>.npy`, where `mottrack run` looks.
    /// Replaced atomically; `<SEQ>.source.toml` is written beside it.
    #[arg(long, value_name = "FILE")]
    pub output: PathBuf,
}

/// Runs `mottrack import`.
pub fn execute(args: ImportArgs, common: &Common) -> Result<ExitCode> {
    if args.output.extension().is_none_or(|e| e != "npy") {
        bail!("--output {}: the file to write must end in .npy", args.output.shown());
    }
    let seqinfo = match &args.seqinfo {
        Some(path) if path.is_dir() => path.join("seqinfo.ini"),
        Some(path) => path.clone(),
        None => match args.det.parent().and_then(Path::parent) {
            Some(dir) if dir.join("seqinfo.ini").is_file() => dir.join("seqinfo.ini"),
            _ => bail!(
                "--seqinfo: give the sequence's seqinfo.ini (its seqLength checks the frames); none was found two folders above {}",
                args.det.shown()
            ),
        },
    };
    let info = SeqInfo::read_file(&seqinfo).with_context(|| format!("the sequence of {}", args.det.shown()))?;
    let mut inputs = vec![
        (args.det.as_path(), "the detections file (--det)".to_string()),
        (seqinfo.as_path(), "the seqinfo.ini".to_string()),
    ];
    if let Some(features) = &args.features {
        inputs.push((features.as_path(), "the embeddings file (--features)".to_string()));
    }
    // The `.npy` and the `<SEQ>.source.toml` written beside it.
    mottrack_data::io::atomic::refuse_input(&args.output, inputs.clone())?;
    mottrack_data::io::atomic::refuse_input(&args.output.with_extension("source.toml"), inputs)?;
    let request = ImportRequest {
        format: args.format,
        detections: args.det.clone(),
        features: args.features.clone(),
        length: info.length,
        output: args.output.clone(),
    };
    let imported = import(&request)?;
    if !common.quiet {
        eprintln!(
            "wrote {} ({} detections, {} embedding values each) and {}",
            args.output.shown(),
            imported.rows,
            imported.dimension,
            imported.sidecar.shown()
        );
    }
    Ok(ExitCode::SUCCESS)
}
