"""Mechanics of frictionless contacts: wrenches, equilibrium feasibility and stability.

:mod:`~exactgrasp.mechanics.wrench` (contact wrenches, exact non-negative multipliers)
and :mod:`~exactgrasp.mechanics.stability` (Lemma II.2 and the one stability
classifier, with curvature terms for curved obstacles).  Below contact space in the
pipeline: everything here is a statement about one configuration.
"""
