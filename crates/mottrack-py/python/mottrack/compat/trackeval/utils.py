"""TrackEval's config helpers and exception, as ``trackeval.utils`` has them."""

import argparse
import os


class TrackEvalException(Exception):
    """An expected evaluation error (a missing file, an invalid config value, bad input)."""


def get_code_path():
    """The folder TrackEval's default paths are relative to (here: the ``mottrack`` package's parent)."""
    return os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def init_config(config, default_config, name=None):
    """Fills the keys ``config`` lacks from ``default_config`` (in place; ``None``: the
    defaults) and prints the config under ``name`` when its ``PRINT_CONFIG`` is true."""
    if config is None:
        config = default_config
    else:
        for key, value in default_config.items():
            if key not in config:
                config[key] = value
    if name and config["PRINT_CONFIG"]:
        print("\n%s Config:" % name)
        for key in config:
            print("%-20s : %-30s" % (key, config[key]))
    return config


def _parse_value(setting, value, default):
    if isinstance(default, bool):
        if value not in ("True", "False"):
            raise Exception("Command line parameter " + setting + "must be True or False")
        return value == "True"
    if isinstance(default, int):
        return int(value)
    return value


def update_config(config):
    """Updates ``config`` from the command line: ``--KEY VALUE`` for every key (lists and
    ``None`` defaults take several values; booleans ``True``/``False``; ints parsed)."""
    parser = argparse.ArgumentParser()
    for setting, default in config.items():
        if isinstance(default, list) or default is None:
            parser.add_argument("--" + setting, nargs="+")
        else:
            parser.add_argument("--" + setting)
    for setting, value in vars(parser.parse_args()).items():
        if value is not None:
            config[setting] = _parse_value(setting, value, config[setting])
    return config


def validate_metrics_list(metrics_list):
    """The metrics' names, checking that names and fields are unique."""
    names = [metric.get_name() for metric in metrics_list]
    if len(names) != len(set(names)):
        raise TrackEvalException("Code being run with multiple metrics of the same name")
    fields = [field for metric in metrics_list for field in metric.fields]
    if len(fields) != len(set(fields)):
        raise TrackEvalException("Code being run with multiple metrics with fields of the same name")
    return names
