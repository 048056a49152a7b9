"""Shared fixtures: one in-process ``figures`` run for every test that inspects its files."""
import pytest

from ekfteach.tools.cli import main


@pytest.fixture(scope="session")
def figures_run(tmp_path_factory):
    """The default ``figures`` run, once per test session (per xdist worker): (folder, stdout)."""
    import contextlib
    import io

    folder = tmp_path_factory.mktemp("figures")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["figures", "--out", str(folder)])
    assert code == 0, err.getvalue()
    return folder, out.getvalue()
