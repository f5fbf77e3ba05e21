"""Optional dependencies, imported on first use: a missing one is a one-line error naming its extra."""
from __future__ import annotations

import importlib

from ...errors import MissingExtraError

__all__ = ["require"]


def require(module: str, extra: str, what: str):
    """Import ``module`` or raise :class:`~exactgrasp.errors.MissingExtraError` naming ``extra``.

    Examples
    --------
    >>> require("json", "formats", "JSON").__name__
    'json'
    >>> require("no_such_module_xyz", "formats", "reading XYZ")
    Traceback (most recent call last):
    ...
    exactgrasp.errors.MissingExtraError: reading XYZ needs no_such_module_xyz, which is not installed: pip install "exactgrasp[formats]"
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(f"{what} needs {module}, which is not installed: pip install \"exactgrasp[{extra}]\"",
                                extra=extra, module=module) from None
