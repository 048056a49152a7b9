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
import pathlib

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
    if hasattr(config.option, "nbval_sanitize_with") and config.option.nbval_sanitize_with is None:
        config.option.nbval_sanitize_with = str(SANITIZE)


def pytest_collection_modifyitems(session, config, items):
    rank = {path: i for i, path in enumerate(SLOWEST_FIRST)}
    # a stable sort: within a file, and among the other files, pytest's own order stays
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(rank)))
