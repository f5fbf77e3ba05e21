"""Writing JSON reports: the text of ``json.dumps(obj, indent=2)``, fast and streamed.

The standard library encodes indented JSON with its pure-Python generator encoder (its C
encoder does not indent), about 1.5 us per value; a layout of a few hundred thousand
stances spends more time there than in the engine.  :func:`write_json` writes the same
bytes with a direct recursive encoder and, for report parts that repeat (the same number
or contact written many times), reuses their encoded text: a sub-object passed through
:meth:`Encoder.frozen` is encoded once per nesting level.  An array may be a
:class:`Streamed` sequence, produced item by item while it is written, so a report never
holds all its stances at once.

Only what the reports contain is encoded here (dicts with string keys, lists and tuples,
strings, ints, floats, booleans, ``None``); anything else is handed to the standard
encoder, so the output is ``json.dumps(obj, indent=2)`` in every case.

Examples
--------
>>> import io, json
>>> obj = {"a": [1, 2.5, {"b": None}], "c": "x", "d": [], "e": {}, "f": (True,)}
>>> buf = io.StringIO()
>>> write_json(obj, buf)
>>> buf.getvalue() == json.dumps(obj, indent=2) + "\\n"
True
>>> buf = io.StringIO()
>>> write_json({"s": Streamed(2, lambda: iter([{"i": 0}, {"i": 1}]))}, buf)
>>> json.loads(buf.getvalue())
{'s': [{'i': 0}, {'i': 1}]}
"""
from __future__ import annotations

#: The format of every ``--json`` report of the command line (certificates and test vectors
#: have their own); defined here, beside the writer, so an error report needs no number code.
REPORT_FORMAT = "exactgrasp-report/1"

import io
import json
import select
from json.encoder import encode_basestring_ascii as _enc_str
from typing import Any, Callable, Dict, Iterator, List, Optional, TextIO, Tuple

__all__ = ["Encoder", "Streamed", "StreamedText", "RawJSON", "write_json", "dumps"]

_INF = float("inf")


class Streamed(list):
    """A JSON array whose items are made while it is written (never all held at once).

    ``make()`` returns a fresh iterator over the items; ``n`` is their number.  Indexing
    is not supported (the list itself is empty): iterate it, or pass it to
    :func:`write_json` / :func:`json.dumps`.  The standard library's indenting encoder
    iterates it too, so ``json.dumps(obj, indent=2)`` still gives the same text.
    """

    def __init__(self, n: int, make: Callable[[], Iterator[Any]]) -> None:
        super().__init__()
        self._n, self._make = n, make

    def __len__(self) -> int:
        return self._n

    def __bool__(self) -> bool:
        return self._n > 0

    def __iter__(self) -> Iterator[Any]:
        return self._make()

    def __getitem__(self, i):  # pragma: no cover - misuse
        raise TypeError("a streamed JSON array is iterated, not indexed")

    def __repr__(self) -> str:
        return f"Streamed({self._n} items)"


class StreamedText(Streamed):
    """A streamed JSON array whose items are made as JSON text at nesting ``level``, in batches.

    ``batches()`` returns a fresh iterator over lists of item texts (``n`` items in all); each
    text is what the item encodes to at ``level`` (an item of a top-level value's array at
    ``level``).  :class:`Encoder` writes each batch as one join, with no per-item work;
    iterating gives the items as :class:`RawJSON`, so the array placed at another level is
    still written right (re-encoded).

    Examples
    --------
    >>> obj = {"a": StreamedText(3, lambda: iter([["0", "[]"], ['"x"']]), 2)}
    >>> dumps(obj) == json.dumps({"a": [0, [], "x"]}, indent=2)
    True
    """

    def __init__(self, n: int, batches: Callable[[], Iterator[List[str]]], level: int) -> None:
        super().__init__(n, self._items)
        self.batches, self.level = batches, level

    def _items(self) -> Iterator["RawJSON"]:
        level = self.level
        for batch in self.batches():
            for text in batch:
                yield RawJSON(text, level)

    def __repr__(self) -> str:
        return f"StreamedText({len(self)} items at level {self.level})"


class RawJSON(str):
    """Text that is already the JSON of a value at nesting ``level`` (written verbatim there).

    At another level it is parsed and encoded again, so the output never depends on
    where it is placed.
    """

    __slots__ = ("level",)

    def __new__(cls, text: str, level: int) -> "RawJSON":
        r = super().__new__(cls, text)
        r.level = level
        return r


def _float(o: float) -> str:
    if o != o:
        return "NaN"
    if o == _INF:
        return "Infinity"
    if o == -_INF:
        return "-Infinity"
    return float.__repr__(o)


class Encoder:
    """``json.dumps(indent=2)`` text, with a per-level text cache for frozen sub-objects.

    A dict or list passed through :meth:`frozen` must not change afterwards; the encoder
    holds it (so its ``id`` stays valid) until :meth:`clear`.  ``limit`` bounds the number
    of frozen objects kept: past it the cache starts afresh.
    """

    def __init__(self, limit: int = 200_000) -> None:
        self._frozen: Dict[int, Tuple[Any, Dict[int, str]]] = {}
        self.limit = limit
        self._indent: List[str] = ["\n"]

    def clear(self) -> None:
        self._frozen.clear()

    def frozen(self, obj: Any) -> Any:
        """Mark ``obj`` as immutable from now on: its encoded text is reused; returns ``obj``."""
        if len(self._frozen) >= self.limit:
            self._frozen.clear()
        self._frozen[id(obj)] = (obj, {})
        return obj

    def text(self, o: Any, level: int) -> str:
        """The text of ``o`` at nesting ``level``."""
        out: List[str] = []
        self.encode(o, level, out)
        return out[0] if len(out) == 1 else "".join(out)

    def _ind(self, level: int) -> str:
        ind = self._indent
        while len(ind) <= level:
            ind.append("\n" + "  " * len(ind))
        return ind[level]

    def encode(self, o: Any, level: int, out: List[str]) -> None:
        """Append the text of ``o`` at nesting ``level`` to ``out``."""
        t = type(o)
        if t is str:
            out.append(_enc_str(o))
        elif t is dict or t is list or t is tuple:
            f = self._frozen.get(id(o)) if self._frozen else None
            if f is not None and f[0] is o:
                text = f[1].get(level)
                if text is None:
                    sub: List[str] = []
                    self._container(o, t, level, sub)
                    text = f[1][level] = "".join(sub)
                out.append(text)
            else:
                self._container(o, t, level, out)
        elif o is None:
            out.append("null")
        elif o is True:
            out.append("true")
        elif o is False:
            out.append("false")
        elif t is int:
            out.append(int.__repr__(o))
        elif t is float:
            out.append(_float(o))
        elif t is RawJSON:
            if o.level == level:
                out.append(str.__str__(o))
            else:
                self.encode(json.loads(o), level, out)
        elif isinstance(o, str):  # string enums (kinds, stabilities)
            out.append(_enc_str(o))
        elif isinstance(o, int):
            out.append(int.__repr__(o))
        elif isinstance(o, float):
            out.append(_float(o))
        elif isinstance(o, (list, tuple)):  # Streamed arrays included
            self._container(o, list, level, out)
        elif isinstance(o, dict):
            self._container(o, dict, level, out)
        else:
            out.append(_std(o, level))

    def _container(self, o: Any, t: type, level: int, out: List[str]) -> None:
        if t is dict:
            if not o:
                out.append("{}")
                return
            if any(type(k) is not str for k in o):
                out.append(_std(o, level))
                return
            ind = self._ind(level + 1)
            sep = "{" + ind
            for k, v in o.items():
                out.append(sep + _enc_str(k) + ": ")
                self.encode(v, level + 1, out)
                sep = "," + ind
            out.append(self._ind(level) + "}")
            return
        if not o:
            out.append("[]")
            return
        ind = self._ind(level + 1)
        sep = "[" + ind
        for v in o:
            out.append(sep)
            self.encode(v, level + 1, out)
            sep = "," + ind
        out.append(self._ind(level) + "]")

    def chunks(self, o: Any, size: int = 1 << 16) -> Iterator[str]:
        """The text of ``o`` in pieces of about ``size`` characters (streamed arrays item by item)."""
        out: List[str] = []
        yield from self._chunks(o, 0, out, size)
        if out:
            yield "".join(out)

    def _chunks(self, o: Any, level: int, out: List[str], size: int) -> Iterator[str]:
        if type(o) is StreamedText and o.level == level + 1 and o:
            # Items already text at their level: each batch is one join, written as it is (the
            # text before it goes out first, not copied into it).
            ind = self._ind(level + 1)
            sep = "," + ind
            out.append("[" + ind)
            wrote = False
            for batch in o.batches():
                if not batch:
                    continue
                yield "".join(out)
                out.clear()
                yield sep.join(batch)
                out.append(sep)
                wrote = True
            # The separator after the last batch closes the array (or no item came: empty).
            out[-1] = self._ind(level) + "]" if wrote else "[]"
            return
        if isinstance(o, Streamed) or ((type(o) is dict or type(o) is list) and _has_streamed(o)):
            t = dict if type(o) is dict else list
            if t is dict and any(type(k) is not str for k in o):
                out.append(_std(o, level))
                return
            items = o.items() if t is dict else o
            if not o:
                out.append("{}" if t is dict else "[]")
                return
            ind = self._ind(level + 1)
            sep = ("{" if t is dict else "[") + ind
            pending = 0
            for item in items:
                if t is dict:
                    k, v = item
                    out.append(sep + _enc_str(k) + ": ")
                else:
                    v = item
                    out.append(sep)
                yield from self._chunks(v, level + 1, out, size)
                sep = "," + ind
                pending += 1
                if pending >= 256:
                    pending = 0
                    text = "".join(out)
                    if len(text) >= size:
                        out.clear()
                        yield text
                    else:
                        out[:] = [text]
            out.append(self._ind(level) + ("}" if t is dict else "]"))
            return
        self.encode(o, level, out)


def _has_streamed(o: Any) -> bool:
    vals = o.values() if type(o) is dict else o
    return any(isinstance(v, Streamed) for v in vals)


def _std(o: Any, level: int) -> str:
    """The standard library's text for ``o`` at nesting ``level`` (what the fast path does not know)."""
    text = json.dumps(o, indent=2)
    return text.replace("\n", "\n" + "  " * level) if level else text


def dumps(o: Any, encoder: Optional[Encoder] = None) -> str:
    """``json.dumps(o, indent=2)``, by the fast encoder.

    Examples
    --------
    >>> dumps({"x": [1, {"y": "z"}]}) == json.dumps({"x": [1, {"y": "z"}]}, indent=2)
    True
    """
    return "".join((encoder or Encoder()).chunks(o))


def write_json(o: Any, fh: TextIO, encoder: Optional[Encoder] = None) -> None:
    """Write ``json.dumps(o, indent=2)`` and a newline to ``fh``, in chunks (streamed arrays
    item by item, so their items need never be held together).

    Every byte is written even when ``fh`` is a text stream over an *unbuffered* binary file
    (``python -u``, ``PYTHONUNBUFFERED``): there a large write to a pipe may be cut short by a
    signal (the command line's budget timer ticks every 50 ms), the text layer drops the rest,
    and a report piped into another program lost parts of its text.  :func:`_write_all`
    writes the bytes itself and resumes after a short write.
    """
    write = _writer(fh)
    for text in (encoder or Encoder()).chunks(o):
        write(text)
    write("\n")


def _writer(fh: TextIO) -> Callable[[str], Any]:
    """``fh.write``, or, when ``fh``'s binary layer is unbuffered, a writer of every byte."""
    raw = getattr(fh, "buffer", None)
    if not isinstance(raw, io.RawIOBase):
        return fh.write  # a buffered layer finishes short writes itself
    fh.flush()
    encoding, errors = fh.encoding or "utf-8", fh.errors or "strict"
    return lambda text: _write_all(raw, text.encode(encoding, errors))


def _write_all(raw: Any, data: bytes) -> None:
    """Write all of ``data`` to an unbuffered binary file, resuming after short writes."""
    view = memoryview(data)
    while view:
        n = raw.write(view)
        if n is None:  # a non-blocking file that is full: wait until it takes more
            select.select([], [raw], [])
            continue
        view = view[n:]
