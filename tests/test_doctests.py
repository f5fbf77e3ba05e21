"""Run every docstring example in the package (numpydoc Examples sections must be runnable)."""
from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import exactgrasp

MODULES = sorted(m.name for m in pkgutil.walk_packages(exactgrasp.__path__, "exactgrasp.")
                 if not m.name.endswith("__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    mod = importlib.import_module(name)
    res = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.failed == 0, f"{res.failed} failing docstring examples in {name}"
