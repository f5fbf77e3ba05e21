"""Shared by the proofs' tests: a watcher of a box tree's size, and the box proof forced on
convex parts (which the convex lemma of proofs/passage.md section 9 settles without boxes)."""
from __future__ import annotations

import contextlib
from typing import List

import pytest


def watch_sizes(monkeypatch, tree_class) -> List[int]:
    """Patch ``tree_class.split`` to record the tree's size after every split; returns a
    one-element list holding the largest size seen (updated as the proof runs)."""
    most = [0]
    split = tree_class.split

    def watched(self, ids, dims=None):
        out = split(self, ids, dims)
        most[0] = max(most[0], self.size())
        return out

    monkeypatch.setattr(tree_class, "split", watched)
    return most


@contextlib.contextmanager
def boxes_only():
    """A context in which the front door runs the box proof on convex parts too (the tests of
    the box proof and its certificate use convex parts)."""
    import exactgrasp.basket.proved_dropoff as pd

    with pytest.MonkeyPatch.context() as m:
        m.setattr(pd, "convex_lemma", lambda problem, fr: None)
        yield
