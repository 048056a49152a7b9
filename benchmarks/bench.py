"""Benchmarks, not tests: what the adapter costs against honest baselines, how a batch update grows
with the number of landmarks, how fast the command line answers, and how long the test command takes.
Prints its measurements; asserts nothing.

    python benchmarks/bench.py                 # everything (the test command takes 40-45 s of it here)
    python benchmarks/bench.py --skip-tests    # without the test command

Every ratio is the median of 7 paired runs (the two sides timed back to back, best of 3 repeats
each), so a load change on a shared machine hits both sides of a pair alike. The baselines are
written here in plain numpy: the bare filterpy update calls model functions of this file, not
ekfteach's validating ones. ``benchmarks/scaling.csv`` and ``scaling.png`` get the batch table.
"""
import argparse
import csv
import io
import pathlib
import platform
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from ekfteach import LectureEKF
from ekfteach.studies.consistency import monte_carlo, scaled_studies

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
SIGMA = np.diag([0.04, 0.03, 0.01])
R_CONTROL = np.diag([0.0025, 0.0016])
Q = np.diag([0.01, 0.0025])
LANDMARK = np.array([5.0, 3.0])
POSE = np.array([0.1, -0.1, 0.02])
PAIRS = 7


# ---- the baseline's model: plain numpy, no validation, written here -----------------------------
def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def plain_hx(x, landmarks):
    """Stacked [r, psi, ...] (2N, 1) at the column state x."""
    d = landmarks - x[:2, 0]
    return np.column_stack([np.hypot(d[:, 0], d[:, 1]), wrap(np.arctan2(d[:, 1], d[:, 0]) - x[2, 0])]).reshape(-1, 1)


def plain_H(x, landmarks):
    """Stacked H (2N, 3) at the column state x."""
    d = landmarks - x[:2, 0]
    q = (d * d).sum(axis=1)
    r = np.sqrt(q)
    H = np.zeros((2 * len(landmarks), 3))
    H[0::2, 0], H[0::2, 1] = -d[:, 0] / r, -d[:, 1] / r
    H[1::2, 0], H[1::2, 1], H[1::2, 2] = d[:, 1] / q, -d[:, 0] / q, -1.0
    return H


def plain_hx1(x, m):
    """[r, psi] (2, 1) of one landmark, the way one writes it by hand."""
    dx, dy = m[0] - x[0, 0], m[1] - x[1, 0]
    return np.array([[np.sqrt(dx * dx + dy * dy)], [wrap(np.arctan2(dy, dx) - x[2, 0])]])


def plain_H1(x, m):
    """H (2, 3) of one landmark, the way one writes it by hand."""
    dx, dy = m[0] - x[0, 0], m[1] - x[1, 0]
    q = dx * dx + dy * dy
    r = np.sqrt(q)
    return np.array([[-dx / r, -dy / r, 0.0], [dy / q, -dx / q, -1.0]])


def plain_residual(a, b):
    y = a - b
    y[1::2] = wrap(y[1::2])
    return y


def landmarks_around(n):
    """``n`` landmarks on a circle of radius 6 around the pose."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([POSE[0] + 6 * np.cos(a), POSE[1] + 6 * np.sin(a)])


def readings(landmarks):
    return plain_hx(POSE.reshape(3, 1), landmarks).reshape(-1, 2) + 0.01


def paired(f, g, number):
    """Median over PAIRS of (time f / time g), and the median per-call times in microseconds."""
    ratios, tf, tg = [], [], []
    for _ in range(PAIRS):
        a = min(timeit.repeat(f, number=number, repeat=3)) / number
        b = min(timeit.repeat(g, number=number, repeat=3)) / number
        ratios.append(a / b)
        tf.append(a * 1e6)
        tg.append(b * 1e6)
    return statistics.median(ratios), statistics.median(tf), statistics.median(tg)


# ---- one update and one predict against bare filterpy ---------------------------------------------
def bench_update(number=2000):
    one = LANDMARK.reshape(1, 2)
    z = readings(one)
    ekf = LectureEKF(np.zeros(3), SIGMA, R_CONTROL, Q)
    bare = ExtendedKalmanFilter(dim_x=3, dim_z=2)
    bare.R = Q.copy()
    x0, P0, z_col, z_i = np.zeros((3, 1)), SIGMA.copy(), z.reshape(2, 1), z[0]

    def lecture():
        ekf.x, ekf.P = x0, P0
        ekf.update_landmark(z_i, LANDMARK)

    def plain():
        bare.x, bare.P = x0, P0
        bare.update(z_col, plain_H1, plain_hx1, args=(LANDMARK,), hx_args=(LANDMARK,), residual=plain_residual)

    return paired(lecture, plain, number)


def bench_predict(number=2000):
    u = np.array([1.0, 0.1])
    ekf = LectureEKF(np.zeros(3), SIGMA, R_CONTROL, Q)
    bare = ExtendedKalmanFilter(dim_x=3, dim_z=2)
    x0, P0 = np.zeros((3, 1)), SIGMA.copy()

    def plain_predict_x(u):
        a = bare.x[2, 0] + u[1]
        bare.x = bare.x + np.array([[u[0] * np.cos(a)], [u[0] * np.sin(a)], [u[1]]])
        bare.x[2, 0] = wrap(bare.x[2, 0])
    bare.predict_x = plain_predict_x

    def lecture():
        ekf.x, ekf.P = x0, P0
        ekf.predict(u)

    def plain():
        bare.x, bare.P = x0, P0
        a = bare.x[2, 0] + u[1]
        c, s = np.cos(a), np.sin(a)
        bare.F = np.array([[1.0, 0.0, -u[0] * s], [0.0, 1.0, u[0] * c], [0.0, 0.0, 1.0]])
        G = np.array([[c, -u[0] * s], [s, u[0] * c], [0.0, 1.0]])
        bare.Q = G @ R_CONTROL @ G.T
        bare.predict(u)

    return paired(lecture, plain, number)


# ---- batch against incremental as N grows -------------------------------------------------------
def bench_scaling(ns=(1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64)):
    rows = []
    for n in ns:
        landmarks = landmarks_around(n)
        z = readings(landmarks)
        ekf = LectureEKF(np.zeros(3), SIGMA, R_CONTROL, Q)
        x0, P0 = POSE.reshape(3, 1).copy(), SIGMA.copy()

        def batch():
            ekf.x, ekf.P = x0, P0
            ekf.update_batch(z, landmarks)

        def incremental():
            ekf.x, ekf.P = x0, P0
            for z_i, m in zip(z, landmarks):
                ekf.update_landmark(z_i, m)

        ratio, t_batch, t_inc = paired(batch, incremental, max(5, 1000 // n))
        rows.append({"landmarks": n, "batch_us": round(t_batch, 1), "incremental_us": round(t_inc, 1),
                     "batch_per_landmark_us": round(t_batch / n, 2), "incremental_per_landmark_us": round(t_inc / n, 2),
                     "batch_over_incremental": round(ratio, 3)})
    return rows


def write_scaling(rows):
    """The table and the plot, each through a temporary file replaced into place (never half a file)."""
    from matplotlib.figure import Figure

    from ekfteach.tools.files import write_atomic

    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
    write_atomic(HERE / "scaling.csv", text.getvalue().encode())

    fig = Figure(figsize=(6.4, 4.2), dpi=100)
    ax = fig.add_subplot()
    n = [r["landmarks"] for r in rows]
    ax.loglog(n, [r["batch_us"] for r in rows], "o-", label="one batch update (one 2N x 2N S)")
    ax.loglog(n, [r["incremental_us"] for r in rows], "s-", label="N incremental updates (N 2x2 S)")
    ax.set_xlabel("landmarks N")
    ax.set_ylabel("time per step (microseconds)")
    ax.set_title("LectureEKF: batch against incremental update")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=100, metadata={"Software": None})
    write_atomic(HERE / "scaling.png", png.getvalue())


# ---- the command line ----------------------------------------------------------------------------
def wall(cmd, runs=PAIRS):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def bench_cli():
    py = sys.executable
    base = wall([py, "-c", "import numpy"])
    return {
        "python -c 'import numpy'": base,
        "python -m ekfteach --help": wall([py, "-m", "ekfteach", "--help"]),
        "python -m ekfteach figures --steps 0 (an argument error)": wall([py, "-m", "ekfteach", "figures", "--steps", "0"]),
        "python -c 'import filterpy.kalman'": wall([py, "-c", "import filterpy.kalman"]),
        "python -m ekfteach example": wall([py, "-m", "ekfteach", "example"]),
    }, base


def machine():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        model = next(line.split(":", 1)[1].strip() for line in out.splitlines() if line.startswith("Model name"))
    except (OSError, StopIteration):
        model = platform.processor() or "unknown CPU"
    return f"{model}, Python {platform.python_version()}, numpy {np.__version__}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-tests", action="store_true", help="do not time the whole test command")
    args = parser.parse_args(argv)
    print(f"machine: {machine()}")

    ratio, lecture, plain = bench_update()
    print(f"update_landmark, LectureEKF:                         {lecture:7.1f} us per call")
    print(f"ExtendedKalmanFilter.update, plain numpy models:     {plain:7.1f} us per call")
    print(f"  ratio {ratio:.2f}x (goal <= 1.3x)")
    ratio, lecture, plain = bench_predict()
    print(f"predict, LectureEKF:                                 {lecture:7.1f} us per call")
    print(f"ExtendedKalmanFilter.predict, plain numpy F, G R G^T: {plain:7.1f} us per call")
    print(f"  ratio {ratio:.2f}x")

    rows = bench_scaling()
    write_scaling(rows)
    print("batch update against N incremental updates (benchmarks/scaling.csv, scaling.png):")
    print("     N   batch us   N incremental us   batch / incremental")
    for r in rows:
        print(f"  {r['landmarks']:4d} {r['batch_us']:10.1f} {r['incremental_us']:18.1f} {r['batch_over_incremental']:13.2f}")

    cli, base = bench_cli()
    print(f"command line, median of {PAIRS} runs:")
    for label, t in cli.items():
        print(f"  {label:58s} {t:6.2f} s  ({t - base:+.2f} s against numpy)")

    t0 = time.perf_counter()
    monte_carlo(60, seed=2026)
    one = time.perf_counter() - t0
    t0 = time.perf_counter()
    scaled_studies(60, seed=2026)
    five = time.perf_counter() - t0
    print(f"Monte Carlo study, 60 runs of 20 steps:              {one:7.2f} s")
    print(f"notebook 07's five studies (5 x 60 runs):            {five:7.2f} s")

    if not args.skip_tests:
        t0 = time.perf_counter()
        res = subprocess.run([sys.executable, "-m", "pytest", "-q"], cwd=ROOT, capture_output=True, text=True)
        wall_s = time.perf_counter() - t0
        last = res.stdout.strip().splitlines()[-1] if res.stdout.strip() else "(no output)"
        print(f"whole test command (python -m pytest):               {wall_s:7.1f} s, exit {res.returncode}: {last}")


if __name__ == "__main__":
    main()
