"""Figures like the paper's: contact space with contours and stances, and the part.

matplotlib is imported lazily (``pip install "exactgrasp[plot]"``).  Plots are
pictures of exact results: the numbers drawn are floats of exact values, and
the sampled sigma field is only a background for orientation.
"""
from .figures import plot_depth, plot_drop_off, plot_layout
from .escape import plot_escape
from .planning import plot_select

__all__ = ["plot_layout", "plot_depth", "plot_drop_off", "plot_select", "plot_escape"]
