"""TrackEval's scripts/run_mot_challenge.py flow, for the tests: the command-line options are
the merged default configs (eval, dataset, METRICS and THRESHOLD), each `--KEY VALUE`
(lists and None defaults take several values, booleans True/False, ints parsed, SEQ_INFO
names sequences), then Evaluator(eval_config).evaluate([MotChallenge2DBox(dataset_config)],
metrics). FLOW_MODULE=mottrack imports mottrack.compat.trackeval as trackeval, else PyPI's
trackeval."""

import argparse
import os

if os.environ.get("FLOW_MODULE") == "mottrack":
    import mottrack.compat.trackeval as trackeval
else:
    import trackeval


def main():
    eval_defaults = trackeval.Evaluator.get_default_eval_config()
    eval_defaults["DISPLAY_LESS_PROGRESS"] = False
    dataset_defaults = trackeval.datasets.MotChallenge2DBox.get_default_dataset_config()
    metric_defaults = {"METRICS": ["HOTA", "CLEAR", "Identity"], "THRESHOLD": 0.5}
    config = {**eval_defaults, **dataset_defaults, **metric_defaults}
    parser = argparse.ArgumentParser()
    for key, default in config.items():
        several = isinstance(default, list) or default is None
        parser.add_argument("--" + key, nargs="+" if several else None)
    for key, value in vars(parser.parse_args()).items():
        if value is None:
            continue
        default = config[key]
        if isinstance(default, bool):
            if value not in ("True", "False"):
                raise Exception("Command line parameter " + key + "must be True or False")
            value = value == "True"
        elif isinstance(default, int):
            value = int(value)
        elif key == "SEQ_INFO":
            value = {name: None for name in value}
        config[key] = value
    eval_config = {k: v for k, v in config.items() if k in eval_defaults}
    dataset_config = {k: v for k, v in config.items() if k in dataset_defaults}
    metric_config = {k: v for k, v in config.items() if k in metric_defaults}

    evaluator = trackeval.Evaluator(eval_config)
    datasets = [trackeval.datasets.MotChallenge2DBox(dataset_config)]
    metrics = [metric(metric_config) for metric in [trackeval.metrics.HOTA, trackeval.metrics.CLEAR,
                                                    trackeval.metrics.Identity, trackeval.metrics.VACE]
               if metric.get_name() in metric_config["METRICS"]]
    if not metrics:
        raise Exception("No metrics selected for evaluation")
    evaluator.evaluate(datasets, metrics)


if __name__ == "__main__":
    main()
