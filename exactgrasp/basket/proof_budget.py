"""The escape proof's default budgets (one place; imported without the proof's numpy/scipy).

A proof stopped by a budget reports its certified bracket, never a guess
(:mod:`exactgrasp.basket.proved`).
"""

#: Wall-clock seconds per proof: typical parts finish in well under it (benchmarks/README.md).
DEFAULT_BUDGET_SECONDS = 30.0
#: Boxes of the escape proof's 3-D subdivision (about 1.1 kB each, peaks included: a proof
#: stopped here stays under 0.8 GiB resident; benchmarks/README.md).
DEFAULT_MAX_BOXES = 700_000
#: Boxes of the drop-off proof's 4-D subdivision: a 4-D box has about 40 neighbours, twice a
#: 3-D one's, so the same memory holds fewer (stopped here: under 0.9 GiB resident).
DEFAULT_PASSAGE_MAX_BOXES = 400_000
