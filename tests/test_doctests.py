"""The docstring examples in the package run and print what they say."""
import doctest
import importlib
import pkgutil

import pytest

import ekfteach

MODULES = [m.name for m in pkgutil.iter_modules(ekfteach.__path__, "ekfteach.") if m.name != "ekfteach.__main__"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
