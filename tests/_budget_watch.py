"""Shared by the proofs' budget tests: the largest subdivision a box tree reaches during a proof."""
from __future__ import annotations

from typing import List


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
