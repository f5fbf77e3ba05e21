"""The escape proof's default budgets (one place; imported without the proof's numpy/scipy).

A proof stopped by a budget reports its certified bracket, never a guess
(:mod:`exactgrasp.basket.proved`).
"""

#: Wall-clock seconds per proof: typical parts finish in well under it (benchmarks/README.md).
DEFAULT_BUDGET_SECONDS = 30.0
#: Boxes of the subdivision per proof.
DEFAULT_MAX_BOXES = 400_000
