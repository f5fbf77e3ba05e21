"""The cyclic garbage collector paused for one engine call (the contour walk, the drop-off flood).

Both allocate many small objects that stay alive until the call returns and form no reference
cycles that must be freed during it; the collector would only traverse them again and again.
"""
from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def collector_paused() -> Iterator[None]:
    """Disable the cyclic collector for the block; restore it after, whatever happens (and only
    if it was enabled: a caller that disabled it keeps it disabled).

    Examples
    --------
    >>> import gc
    >>> with collector_paused():
    ...     gc.isenabled()
    False
    >>> gc.isenabled()
    True
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()
