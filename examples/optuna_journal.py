#!/usr/bin/env python3
"""One Optuna study of mottrack parameters spread over N worker processes that share a
JournalStorage file (Optuna's way to run one study from several processes and, on a shared
file system, machines). Each worker loads the sequences once (mottrack.Objective) and runs
its share of the trials with its own seeded TPE sampler; at the end the best parameters are
written as a tracker config that `mottrack run --config` runs.

    python examples/optuna_journal.py --space configs/tune/sort.toml \\
        --mot-dir MOT17/train --detections detections/MOT17_train --sequences MOT17-05-FRCNN \\
        --trials 40 --workers 4 --storage study.log --out best.toml

Needs `pip install optuna` (>= 4.0) beside mottrack. More machines: run this script with
--workers on each, the same --storage file on a shared file system and --study name, and
--seed different per machine.
"""

import argparse
import multiprocessing
import time

import optuna
from optuna.storages import JournalStorage
from optuna.storages.journal import JournalFileBackend

import mottrack
import mottrack.optuna


def storage(path):
    return JournalStorage(JournalFileBackend(path))


def objective(args):
    return mottrack.Objective(args.space, args.mot_dir, args.detections, sequences=args.sequences,
                              objective=args.objective)


def worker(args, index, trials):
    """Runs `trials` trials of the study (sampler seeded by --seed and the worker's index)."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    score = objective(args)
    sampler = optuna.samplers.TPESampler(seed=args.seed * 1000 + index, n_startup_trials=args.startup)
    study = optuna.load_study(study_name=args.study, storage=storage(args.storage), sampler=sampler)
    study.optimize(lambda trial: score(mottrack.optuna.suggest(trial, args.space)), n_trials=trials)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--space", required=True, help="a mottrack tune search space (configs/tune/*.toml)")
    parser.add_argument("--mot-dir", required=True, help="the split folder of sequence folders")
    parser.add_argument("--detections", required=True, help="the folder of <SEQ>.npy detection files")
    parser.add_argument("--sequences", nargs="*", default=None, help="sequences to tune on (default: all)")
    parser.add_argument("--objective", default="HOTA", help="a COMBINED field, '-' to minimise (default HOTA)")
    parser.add_argument("--trials", type=int, default=20, help="trials in all, shared by the workers")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--storage", required=True, help="the JournalStorage file")
    parser.add_argument("--study", default="mottrack", help="study name")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--startup", type=int, default=10, help="random trials before TPE, per worker")
    parser.add_argument("--out", help="write the best parameters' tracker config here")
    args = parser.parse_args()

    direction = objective(args).direction
    optuna.create_study(study_name=args.study, storage=storage(args.storage), direction=direction,
                        load_if_exists=True)
    start = time.perf_counter()
    shares = [args.trials // args.workers + (i < args.trials % args.workers) for i in range(args.workers)]
    context = multiprocessing.get_context("spawn")
    processes = [context.Process(target=worker, args=(args, i, n)) for i, n in enumerate(shares) if n > 0]
    for p in processes:
        p.start()
    for p in processes:
        p.join()
    elapsed = time.perf_counter() - start
    failed = [p.exitcode for p in processes if p.exitcode != 0]
    if failed:
        raise SystemExit(f"optuna_journal: {len(failed)} worker(s) failed (exit codes {failed})")

    study = optuna.load_study(study_name=args.study, storage=storage(args.storage))
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    print(f"{len(done)} trials complete ({len(study.trials)} in the study) by {len(processes)} workers in "
          f"{elapsed:.2f} s (start-up included): {len(done) / elapsed:.2f} trials/s")
    print(f"best: trial {study.best_trial.number}, {args.objective} = {study.best_value!r}, "
          f"params {study.best_params}")
    if args.out:
        with open(args.out, "w") as f:
            f.write(objective(args).config_text(study.best_params))
        print(f"wrote {args.out} (mottrack run --config {args.out})")


if __name__ == "__main__":
    main()
