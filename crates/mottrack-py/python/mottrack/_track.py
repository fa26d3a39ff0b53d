"""`mottrack.track`: whole sequences through a :class:`Tracker`, post-processing included."""

import configparser
import os
from pathlib import Path

import numpy as np

from ._native import InputError, Tracker, camera_file_name, read_det_txt


def _seq_length(folder):
    info = configparser.ConfigParser()
    ini = Path(folder) / "seqinfo.ini"
    if not info.read(ini):
        raise InputError(f"{ini}: no such file (a sequence folder holds seqinfo.ini)")
    try:
        return int(info["Sequence"]["seqLength"])
    except (KeyError, ValueError) as err:
        raise InputError(f"{ini}: no integer seqLength in [Sequence] ({err})") from None


def _feature_start(columns, feature_dim, origin):
    """The first feature column: 10 (the MOT16_POI layout) or 7 (MOT17's)."""
    for lead in (10, 7):
        if columns == lead + feature_dim:
            return lead
    raise InputError(
        f"{origin}: expected {10 + feature_dim} (10 + {feature_dim}) or {7 + feature_dim} (7 + {feature_dim}) "
        f"columns, found {columns} (feature_dim={feature_dim})")


def _camera_file(seq, cmc, split):
    """The camera-motion file of `seq`, as `mottrack run` finds it: in the folder `cmc`, else
    in the data root's ``cmc/`` (the split folder's grandparent)."""
    if cmc is None and split is None:
        raise InputError(
            f"track: the tracker compensates camera motion; pass cmc=<folder of GMC-<VIDEO>.txt> "
            f"(sequence {seq!r} needs {camera_file_name(seq)})")
    folder = Path(os.fspath(cmc)) if cmc is not None else split.parent.parent / "cmc"
    path = folder / camera_file_name(seq)
    if not path.is_file():
        raise InputError(
            f"{path}: no camera-motion file for sequence {seq}; pass cmc=<folder> or set motion.cmc = \"none\"")
    return str(path)


def _inputs(sequences, lengths, detections, names, needs_features):
    """[(name, length, detections array, origin)] of the sequences asked for: from a dict, or
    from a split folder's ``SEQ.npy`` files in `detections`, else (for trackers without
    appearance features) each sequence's ``det/det.txt``, as `mottrack run` does."""
    if isinstance(sequences, dict):
        if lengths is None:
            raise InputError("track: a dict of detection arrays needs lengths={sequence: frames}")
        chosen = sorted(sequences) if names is None else list(names)
        out = []
        for name in chosen:
            if name not in sequences or name not in lengths:
                raise InputError(f"track: sequence {name!r} needs an array and a length")
            out.append((name, int(lengths[name]), np.asarray(sequences[name], dtype=np.float64), f"sequences[{name!r}]"))
        return out
    split = Path(os.fspath(sequences))
    if detections is None and needs_features:
        raise InputError("track: the tracker compares appearance; pass detections=<folder of SEQ.npy>")
    if names is None:
        names = sorted(p.name for p in split.iterdir() if (p / "seqinfo.ini").is_file()) if split.is_dir() else []
    if not names:
        raise InputError(f"{split}: no sequence folder (SEQ/seqinfo.ini)")
    out = []
    for name in names:
        length = _seq_length(split / name)
        path = Path(os.fspath(detections)) / f"{name}.npy" if detections is not None else None
        if path is not None and path.is_file():
            out.append((name, length, np.load(path), str(path)))
        elif not needs_features:
            det = split / name / "det" / "det.txt"
            out.append((name, length, read_det_txt(det, length), str(det)))
        else:
            raise InputError(f"{path}: no such detection file (the tracker compares appearance)")
    return out


def track(sequences, tracker="baseline", *, lengths=None, detections=None, names=None, set=None,
          feature_dim=128, cmc=None, out=None):
    """Runs `tracker` over whole sequences, as `mottrack run` does, and returns
    ``{sequence: result file text}``: the rows of every frame, post-processing
    (interpolation) included, byte for byte what `mottrack run` writes.

    sequences: a dict ``{sequence: array}`` of detection rows in the ``.npy`` layout
    (``frame, id, x, y, w, h, confidence[, 3 more], features...``, one row a detection) with
    ``lengths={sequence: frames}``; or a split folder of sequence folders (``SEQ/seqinfo.ini``)
    with ``detections=`` a folder of ``SEQ.npy`` files (a tracker without appearance features
    reads ``SEQ/det/det.txt`` where there is none). names: the sequences to run (default:
    all). tracker, set: as :class:`Tracker`. feature_dim: the feature length (the first
    feature column is 10 or 7, as the row length says). cmc: the folder of camera-motion
    files (``GMC-<VIDEO>.txt``) for trackers that compensate camera motion (default: the
    data root's ``cmc/`` for a split folder). out: also write ``out/<tracker name>/<SEQ>.txt``.
    """
    split = None if isinstance(sequences, dict) else Path(os.fspath(sequences))
    texts = {}
    name = None
    needs_features = Tracker(tracker, set=set).needs_features
    for seq, length, rows, origin in _inputs(sequences, lengths, detections, names, needs_features):
        if rows.ndim != 2 or (len(rows) and rows.shape[1] < 7):
            raise InputError(f"{origin}: expected an (N, >= 7) array of detection rows, found shape {rows.shape}")
        run = Tracker(tracker, set=set)
        if run.needs_camera:
            run = Tracker(tracker, set=set, camera=_camera_file(seq, cmc, split))
        name = run.name
        lead = _feature_start(rows.shape[1], feature_dim, origin) if run.needs_features and len(rows) else None
        frames = rows[:, 0]
        if len(rows) and not (np.isfinite(frames).all() and (frames == np.floor(frames)).all()):
            raise InputError(f"{origin}: frame numbers (column 0) must be whole numbers")
        outside = np.flatnonzero((frames < 1) | (frames > length))
        if len(outside):
            row = outside[0]
            raise InputError(f"{origin}: row {row}: frame {frames[row]:g} is outside 1..={length}")
        order = np.argsort(frames, kind="stable")
        bounds = np.searchsorted(frames[order], np.arange(1, length + 2))
        for frame in range(1, length + 1):
            picked = rows[order[bounds[frame - 1]:bounds[frame]]]
            features = picked[:, lead:] if lead is not None else None
            run.update(frame, picked[:, 2:6], picked[:, 6], features)
        texts[seq] = run.finish()
    if out is not None and name is not None:
        folder = Path(os.fspath(out)) / name
        folder.mkdir(parents=True, exist_ok=True)
        for seq, text in texts.items():
            part = folder / f".{seq}.txt.part"
            part.write_text(text)
            part.replace(folder / f"{seq}.txt")
    return texts
