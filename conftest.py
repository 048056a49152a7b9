"""pytest set-up shared by the unit tests and nbval.

nbval reads ``--nbval-sanitize-with`` as a path relative to the current directory, so a path in
``addopts`` breaks ``pytest /path/to/repo`` run from anywhere else. The sanitize file is set here,
relative to this file, unless the command line names one.

The test command runs on every core with pytest-xdist, one file per worker at a time
(``--dist loadfile``). The files in :data:`SLOWEST_FIRST` take longest here, so they are collected,
and handed out, first; the short files then fill in around them and the workers finish together
(``--no-loadscope-reorder`` keeps this order; xdist would otherwise start with the files that have
the most tests). Only the order changes: every test still runs.
"""
import atexit
import gc
import os
import pathlib

# One BLAS thread per process. The test command already runs one worker per core, and each worker
# starts notebook kernels; OpenBLAS would spread each large matrix product over every core in every one
# of them, and its idle threads spin, taking CPU the other worker needs (here: 80 CPU-seconds a run
# instead of 84-92, and 1.5-2 s less in notebooks 07, 08 and 11 run alone). Set before numpy's first
# import (BLAS reads it then); the workers and kernels inherit it. A value you set is kept, so
# ``OPENBLAS_NUM_THREADS=$(nproc) python -m pytest`` checks the stored outputs with threaded BLAS.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS"):
    os.environ.setdefault(_name, "1")

ROOT = pathlib.Path(__file__).resolve().parent
SANITIZE = ROOT / "tests" / "nbval-sanitize.cfg"
#: the longest files of the suite, longest first (measured with ``pytest --durations=0``)
SLOWEST_FIRST = (
    "tests/test_site.py",
    "tests/test_cli.py",
    "notebooks/11_ukf_and_particle_filter.ipynb",
    "notebooks/07_consistency.ipynb",
    "notebooks/12_data_association.ipynb",
    "notebooks/08_linearisation.ipynb",
    "tests/test_edition.py",
    "tests/test_figures.py",
)


def pytest_configure(config):
    # At exit, Python's last cyclic garbage collection walks every object still alive: after the site
    # build (Sphinx, myst-nb, the theme) about 400 000 of them, 0.7 s per process here, and the test run
    # waits for its workers to exit. gc.freeze(), registered here (so it runs after the exit handlers
    # the session registers later), skips that walk. The price: objects in reference cycles still alive
    # at that moment are never finalised (their __del__ and weakref callbacks do not run; the operating
    # system frees the memory). pytest's check for exceptions raised in __del__ collects garbage at
    # unconfigure, before any exit handler; the handlers themselves (tmp_path clean-up,
    # weakref.finalize, logging) still run.
    atexit.register(gc.freeze)
    if hasattr(config.option, "nbval_sanitize_with") and config.option.nbval_sanitize_with is None:
        config.option.nbval_sanitize_with = str(SANITIZE)


def pytest_collection_modifyitems(session, config, items):
    rank = {path: i for i, path in enumerate(SLOWEST_FIRST)}
    # a stable sort: within a file, and among the other files, pytest's own order stays
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(rank)))
