"""Optuna glue: :func:`suggest` maps a ``mottrack tune`` search space (``configs/tune/*.toml``)
onto an Optuna trial, so that :class:`mottrack.Objective` can be optimised by any Optuna
sampler and storage (see examples/optuna_journal.py)."""

from ._native import space_params


def suggest(trial, space):
    """The parameters of ``space`` (a search space file) suggested by ``trial``:
    ``{key: value}`` for :class:`mottrack.Objective`. Int ranges become
    ``trial.suggest_int(key, low, high, step=step, log=log)``, float ranges
    ``trial.suggest_float(key, low, high, log=log)`` and choices
    ``trial.suggest_categorical(key, choices)``; the parameter names are the dotted keys."""
    params = {}
    for key, kind, spec in space_params(space):
        if kind == "int":
            if spec["log"] and spec["step"] != 1:
                raise ValueError(f"{space}: {key}: Optuna cannot sample a log int range with step {spec['step']}")
            step = {} if spec["log"] else {"step": spec["step"]}
            params[key] = trial.suggest_int(key, spec["low"], spec["high"], log=spec["log"], **step)
        elif kind == "float":
            params[key] = trial.suggest_float(key, spec["low"], spec["high"], log=spec["log"])
        else:
            params[key] = trial.suggest_categorical(key, spec["choices"])
    return params
