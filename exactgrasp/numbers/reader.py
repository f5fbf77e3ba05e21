"""The one hardened JSON reader for untrusted input (scenes and certificates).

Both :func:`exactgrasp.load_scene` and ``exactgrasp verify`` read their documents with
:func:`read_json`, which enforces the limits of :mod:`exactgrasp.numbers.limits` and
refuses, with one line naming the field:

* a file or text larger than ``MAX_FILE_BYTES``; bytes that are not UTF-8 (a UTF-8 byte
  order mark is ignored);
* nesting deeper than ``MAX_NESTING`` (checked by a scan *before* parsing, so no
  ``RecursionError`` can occur);
* a key repeated in one object (JSON leaves the meaning open; last-wins would hide an
  edit);
* the bare constants ``NaN``, ``Infinity``, ``-Infinity`` (not JSON, and not finite);
* a JSON number with more than ``MAX_DIGITS`` digits (``MAX_INDEX_DIGITS`` for an integer
  read as a Python ``int``);
* more than ``MAX_ROOT_NUMBERS`` strings of the ``root(...)`` form, or one beyond the
  degree and coefficient limits (``MAX_ROOT_DEGREE``, ``MAX_ROOT_BITS``, ``MAX_ROOT_SIZE``).

JSON numbers are never read through a binary float or Python's ``int()`` of text (which
refuses more than 4,300 digits): with ``numbers="text"`` each number token is kept as a
:class:`JsonNumber` (a ``str`` holding its decimal text, read exactly later by
:func:`~exactgrasp.numbers.parse_rational`); with ``numbers="python"`` integers become
``int`` (parsed by GMP) and other numbers ``float``, as :func:`json.load` would give them.

Examples
--------
>>> from exactgrasp.errors import InvalidSceneError
>>> read_json('{"a": [1, 0.5]}', error=InvalidSceneError)
{'a': ['1', '0.5']}
>>> read_json('{"a": 1, "a": 2}', error=InvalidSceneError)
Traceback (most recent call last):
...
exactgrasp.errors.InvalidSceneError: a: duplicate key 'a' (a key may appear once in an object)
>>> read_json('{"v": [[0, NaN]]}', error=InvalidSceneError)
Traceback (most recent call last):
...
exactgrasp.errors.InvalidSceneError: v[0][1]: NaN is not a finite number (JSON has no NaN or Infinity)
"""
from __future__ import annotations

import json
import os
import re
from typing import Any, Dict, List, Tuple, Type, Union


from exactgrasp.numbers import limits
from exactgrasp.numbers._text import looks_like_root, parse_root
from exactgrasp.numbers.errors import InvalidNumberError

__all__ = ["read_json", "JsonNumber", "path_of"]


class JsonNumber(str):
    """The decimal text of a JSON number token, kept so it can be read exactly."""


class _Constant:
    """A bare ``NaN`` / ``Infinity`` met by the parser, reported with its field afterwards."""

    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name


class _Object(dict):
    """An object whose keys repeated (``duplicates`` lists them), reported with its field."""

    __slots__ = ("duplicates",)


def _pairs(pairs: List[Tuple[str, Any]]) -> dict:
    out: Dict[str, Any] = {}
    dups: List[str] = []
    for k, v in pairs:
        if k in out:
            dups.append(k)
        out[k] = v
    if dups:
        obj = _Object(out)
        obj.duplicates = dups
        return obj
    return out


# Strings (with escapes) are skipped whole, so brackets inside them are not counted.
_TOKENS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"|[\[\]{}]', re.DOTALL)
_ROOT_STRING = re.compile(r'"\s*root')


def path_of(parts: List[Any]) -> str:
    """The field path ``a.b[3].c`` of a list of keys and indices.

    Examples
    --------
    >>> path_of(["scene", "vertices", 3, 0])
    'scene.vertices[3][0]'
    """
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += f".{p}" if out else str(p)
    return out


def _scan(text: str, error, origin: str) -> None:
    """Nesting depth and ``root`` count, in one pass over the text, before parsing."""
    depth = 0
    deepest = 0
    roots = 0
    bound = limits.MAX_NESTING
    for m in _TOKENS.finditer(text):
        tok = m.group()
        c = tok[0]
        if c == '"':
            if _ROOT_STRING.match(tok):
                roots += 1
        elif c in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
                if depth > bound:
                    line = text.count("\n", 0, m.start()) + 1
                    raise error(f"JSON nesting deeper than {bound} levels (at line {line}; "
                                "exactgrasp.numbers.limits.MAX_NESTING)", field="", limit="max_nesting",
                                path=origin)
        else:
            depth -= 1
    if roots > limits.MAX_ROOT_NUMBERS:
        raise error(f"{roots} root(...) numbers, more than the limit of {limits.MAX_ROOT_NUMBERS} "
                    "(exactgrasp.numbers.limits.MAX_ROOT_NUMBERS)", field="", limit="max_root_numbers",
                    path=origin)


def _decode(data: bytes, error, origin: str) -> str:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{origin} is not UTF-8 text: byte {exc.start} ({data[exc.start:exc.start + 1]!r}) "
                    f"cannot be decoded ({exc.reason})", field="", path=origin, byte=exc.start) from None
    return text[1:] if text.startswith("\ufeff") else text


def _too_large(size: int, error, origin: str):
    return error(f"{origin} has {size} bytes, more than the limit of {limits.MAX_FILE_BYTES} "
                 "(exactgrasp.numbers.limits.MAX_FILE_BYTES)", field="", limit="max_file_bytes",
                 path=origin, size=size)


def _load_text(source: Union[str, bytes, os.PathLike], error, what: str) -> Tuple[str, str]:
    if isinstance(source, bytes):
        if len(source) > limits.MAX_FILE_BYTES:
            raise _too_large(len(source), error, "the text")
        return _decode(source, error, "the text"), "<bytes>"
    if isinstance(source, str) and source.lstrip().startswith(("{", "[")):
        if len(source) > limits.MAX_FILE_BYTES:
            raise _too_large(len(source), error, "the text")
        return source, "<string>"
    path = os.fspath(source)
    if not os.path.exists(path):
        raise error(f"no such file: {path}", field="", path=path)
    if os.path.isdir(path):
        raise error(f"{path} is a directory, not a {what} file", field="", path=path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(limits.MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise error(f"cannot read {path}: {exc.strerror or exc}", field="", path=path) from None
    if len(data) > limits.MAX_FILE_BYTES:
        size = os.path.getsize(path)
        raise _too_large(size, error, path)
    return _decode(data, error, path), path


def _number_token(numbers: str):
    if numbers == "text":
        return JsonNumber, JsonNumber

    def as_int(tok: str):
        # Long tokens are refused afterwards, with their field (int() of text stops at 4,300 digits).
        return _LongInt(tok) if len(tok) > limits.MAX_INDEX_DIGITS else int(tok)

    def as_float(tok: str):
        return _LongFloat(tok) if len(tok) > limits.MAX_INDEX_DIGITS else float(tok)

    return as_int, as_float


class _LongInt(str):
    """An integer token too long for a Python ``int``, refused with its field after parsing."""


class _LongFloat(str):
    """A non-integer number token beyond the digit limit, refused with its field after parsing."""


def _digits_of(tok: str) -> int:
    return sum(ch.isdigit() for ch in tok)


def _check_root_limits(text: str, error, path) -> None:
    """A ``root(...)`` string beyond the degree or coefficient limits, refused with its field
    before any reader tries to isolate its roots (its syntax and meaning are the reader's)."""
    try:
        parse_root(text)
    except InvalidNumberError as exc:
        limit = getattr(exc, "limit", None)
        if limit is not None:
            raise error(exc.message, field=path_of(path), limit=limit) from None


def _check_tree(value: Any, error, numbers: str, check_roots: bool) -> Any:
    """Report constants, repeated keys and over-long numbers with their field; convert tokens."""
    # Iterative walk (depth is bounded by the scan, but a loop needs no recursion at all).
    root = [value]
    stack: List[Tuple[Any, Any, List[Any]]] = [(root, 0, [])]
    while stack:
        parent, key, path = stack.pop()
        v = parent[key]
        if isinstance(v, _Constant):
            raise error(f"{v.name} is not a finite number (JSON has no NaN or Infinity)",
                        field=path_of(path), constant=v.name)
        if isinstance(v, str):
            if type(v) is _LongInt:
                raise error(f"a JSON integer with {len(v.lstrip('-'))} digits, more than the limit of "
                            f"{limits.MAX_INDEX_DIGITS} for an index or count "
                            "(exactgrasp.numbers.limits.MAX_INDEX_DIGITS)", field=path_of(path),
                            limit="max_index_digits", digits=len(v.lstrip("-")))
            if isinstance(v, (JsonNumber, _LongFloat)):
                mantissa = v.split("e")[0].split("E")[0]
                n = _digits_of(mantissa)
                if n > limits.MAX_DIGITS:
                    raise error(f"a JSON number with {n} digits, more than the limit of {limits.MAX_DIGITS} "
                                "(exactgrasp.numbers.limits.MAX_DIGITS)", field=path_of(path),
                                limit="max_digits", digits=n)
                if type(v) is _LongFloat:
                    parent[key] = float(v)
            elif check_roots and looks_like_root(v):
                _check_root_limits(v, error, path)
            continue
        if isinstance(v, dict):
            if isinstance(v, _Object):
                k = v.duplicates[0]
                raise error(f"duplicate key {k!r} (a key may appear once in an object)",
                            field=path_of(path + [k]), key=k)
            for k in v:
                stack.append((v, k, path + [k]))
        elif isinstance(v, list):
            for i in range(len(v)):
                stack.append((v, i, path + [i]))
    return root[0]


def read_json(source: Union[str, bytes, os.PathLike], *, error: Type[Exception], numbers: str = "text",
              what: str = "scene", check_roots: bool = True) -> Any:
    """Parse an untrusted JSON document within the limits of :mod:`exactgrasp.numbers.limits`.

    Parameters
    ----------
    source : path, str or bytes
        A file path, a JSON text (a ``str`` starting with ``{`` or ``[``) or its UTF-8 bytes.
    error : exception class
        What to raise; it is called as ``error(message, field=..., **data)``
        (:class:`~exactgrasp.errors.InvalidSceneError`,
        :class:`~exactgrasp.errors.InvalidCertificateError`).
    numbers : {"text", "python"}
        ``"text"``: every number token is a :class:`JsonNumber` (its exact decimal text);
        ``"python"``: integers are ``int``, other numbers ``float``.
    what : str
        The kind of document, for messages (``"scene"``, ``"certificate"``).
    check_roots : bool
        Refuse ``root(...)`` strings beyond the degree and coefficient limits
        (:func:`~exactgrasp.numbers.limits.check_root`) here, with their field.

    Returns
    -------
    The parsed document (dicts, lists, str, bool, None and numbers as above).

    Raises
    ------
    error
        With ``field`` naming the entry (``""`` for the document) and, for a limit,
        ``limit`` naming it (``"max_file_bytes"``, ``"max_nesting"``, ``"max_digits"``,
        ``"max_root_numbers"``).

    Examples
    --------
    >>> from exactgrasp.errors import InvalidCertificateError
    >>> read_json('{"edge": 3, "x": 0.5}', error=InvalidCertificateError, numbers="python")
    {'edge': 3, 'x': 0.5}
    >>> read_json("[" * 100 + "]" * 100, error=InvalidCertificateError)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidCertificateError: JSON nesting deeper than 64 levels (at line 1; exactgrasp.numbers.limits.MAX_NESTING)
    """
    text, origin = _load_text(source, error, what)
    _scan(text, error, origin)
    as_int, as_float = _number_token(numbers)
    try:
        value = json.loads(text, parse_int=as_int, parse_float=as_float, parse_constant=_Constant,
                           object_pairs_hook=_pairs)
    except json.JSONDecodeError as exc:
        raise error(f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}", field="",
                    path=origin, line=exc.lineno, column=exc.colno) from None
    except RecursionError:  # pragma: no cover - the scan bounds the depth far below the parser's limit
        raise error(f"JSON nesting too deep (exactgrasp.numbers.limits.MAX_NESTING = {limits.MAX_NESTING})",
                    field="", limit="max_nesting", path=origin) from None
    return _check_tree(value, error, numbers, check_roots)
