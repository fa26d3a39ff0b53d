#!/usr/bin/env python3
"""Runs StrongSORT's GSI (dyhBUPT/StrongSORT @ fe70b42, GSI.py, unmodified) on a result file:
GSInterpolation(path_in, path_out, interval, tau), by default interval=20, tau=10 as
strong_sort.py calls it.

The only change is around scikit-learn: from 1.1 `GaussianProcessRegressor.predict` returns a
1-D mean for a one-column target and GSI's `[:, 0]` fails, so the GPR class GSI uses is
wrapped to return the mean as a column (the values are unchanged).

usage: run_gsi.py --repo STRONGSORT_CHECKOUT --in RESULT.txt --out SMOOTHED.txt [--interval 20] [--tau 10]
"""
import argparse
import os
import sys

import numpy as np


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--in", dest="path_in", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--interval", type=int, default=20)
    parser.add_argument("--tau", type=float, default=10)
    opts = parser.parse_args()
    sys.path.insert(0, os.path.abspath(opts.repo))
    import GSI
    from sklearn.gaussian_process import GaussianProcessRegressor

    class ColumnGPR(GaussianProcessRegressor):
        def predict(self, X, return_std=False, return_cov=False):
            mean = super().predict(X)
            return np.asarray(mean).reshape(len(X), -1)

    GSI.GPR = ColumnGPR
    GSI.GSInterpolation(opts.path_in, opts.out, interval=opts.interval, tau=opts.tau)


if __name__ == "__main__":
    main()
