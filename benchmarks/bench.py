"""Benchmarks, not tests: what the adapter costs, what the Monte Carlo study costs, and how long the
whole test command takes. Prints its measurements; asserts nothing.

    python benchmarks/bench.py                 # everything (the test command takes a couple of minutes)
    python benchmarks/bench.py --skip-tests    # without the test command
"""
import argparse
import pathlib
import subprocess
import sys
import time
import timeit

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from ekfteach import LectureEKF, bearing_residual, measure, measurement_jacobian
from ekfteach.consistency import monte_carlo, scaled_studies

ROOT = pathlib.Path(__file__).resolve().parent.parent
SIGMA = np.diag([0.04, 0.03, 0.01])
Q = np.diag([0.01, 0.0025])
LANDMARK = np.array([5.0, 3.0])
Z = measure(np.array([0.1, -0.1, 0.02]), LANDMARK)


def per_call(fn, number, repeat):
    """Best of ``repeat`` timings of ``number`` calls, per call, in microseconds."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def bench_update(number=2000, repeat=7):
    ekf = LectureEKF(np.zeros(3), SIGMA, np.eye(2), Q)

    bare = ExtendedKalmanFilter(dim_x=3, dim_z=2)
    bare.x, bare.P, bare.R = np.zeros((3, 1)), SIGMA.copy(), Q.copy()
    z_col = Z.reshape(2, 1)

    def h_jacobian(x):
        return measurement_jacobian(x[:, 0], LANDMARK)

    def hx(x):
        return measure(x[:, 0], LANDMARK).reshape(2, 1)

    def bare_update():
        bare.update(z_col, h_jacobian, hx, residual=bearing_residual)

    lecture = per_call(lambda: ekf.update_landmark(Z, LANDMARK), number, repeat)
    plain = per_call(bare_update, number, repeat)
    return lecture, plain


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-tests", action="store_true", help="do not time the whole test command")
    args = parser.parse_args(argv)

    lecture, plain = bench_update()
    print(f"update_landmark, LectureEKF:                  {lecture:7.1f} us per call")
    print(f"ExtendedKalmanFilter.update, same functions:  {plain:7.1f} us per call")
    print(f"adapter cost: {lecture / plain:.2f}x the bare filterpy update (budget 1.5x)")

    t0 = time.perf_counter()
    monte_carlo(60, seed=2026)
    one = time.perf_counter() - t0
    t0 = time.perf_counter()
    scaled_studies(60, seed=2026)
    five = time.perf_counter() - t0
    print(f"Monte Carlo study, 60 runs of 20 steps:       {one:7.2f} s")
    print(f"notebook 07's five studies (5 x 60 runs):      {five:7.2f} s")

    if not args.skip_tests:
        t0 = time.perf_counter()
        res = subprocess.run([sys.executable, "-m", "pytest", "-q"], cwd=ROOT, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        last = res.stdout.strip().splitlines()[-1] if res.stdout.strip() else "(no output)"
        print(f"whole test command (python -m pytest):        {wall:7.1f} s, exit {res.returncode}: {last}")


if __name__ == "__main__":
    main()
