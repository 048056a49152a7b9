"""pytest set-up shared by the unit tests and nbval.

nbval reads ``--nbval-sanitize-with`` as a path relative to the current directory, so a path in
``addopts`` breaks ``pytest /path/to/repo`` run from anywhere else. The sanitize file is set here,
relative to this file, unless the command line names one.
"""
import pathlib

SANITIZE = pathlib.Path(__file__).resolve().parent / "tests" / "nbval-sanitize.cfg"


def pytest_configure(config):
    if hasattr(config.option, "nbval_sanitize_with") and config.option.nbval_sanitize_with is None:
        config.option.nbval_sanitize_with = str(SANITIZE)
