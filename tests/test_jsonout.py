"""The fast JSON writer: the text of ``json.dumps(obj, indent=2)`` for every report value."""
from __future__ import annotations

import io
import json

from hypothesis import example, given, settings, strategies as st

from exactgrasp.io.jsonout import Encoder, RawJSON, Streamed, dumps, write_json
from exactgrasp.mechanics.kinds import StanceKind

_scalars = (st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats(allow_nan=True)
            | st.text(max_size=8) | st.sampled_from(list(StanceKind)))
_json = st.recursive(_scalars, lambda kids: st.lists(kids, max_size=4) | st.tuples(kids, kids)
                     | st.dictionaries(st.text(max_size=5), kids, max_size=4), max_leaves=30)


@given(_json)
@example({"a": [], "b": {}, "c": [[]], "d": [{}], "e": (1, 2.5, None, True, False)})
@example({"n": [float("nan"), float("inf"), -float("inf"), -0.0, 1e300, 5e-324]})
@example({"\u00e9\n\"": "\u2603 \\ \t"})
def test_same_text_as_the_standard_library(obj):
    assert dumps(obj) == json.dumps(obj, indent=2)
    buf = io.StringIO()
    write_json(obj, buf)
    assert buf.getvalue() == json.dumps(obj, indent=2) + "\n"


def test_non_string_keys_fall_back_to_the_standard_encoder():
    obj = {"x": {1: "a", 2.5: [True], None: {}}}
    assert dumps(obj) == json.dumps(obj, indent=2)


@given(st.lists(_json, max_size=40), st.integers(1, 3000))
def test_streamed_arrays_are_written_item_by_item(items, size):
    made = []

    def make():
        for it in items:
            made.append(it)
            yield it

    obj = {"head": 1, "items": Streamed(len(items), make), "tail": [Streamed(0, lambda: iter(()))]}
    ref = {"head": 1, "items": items, "tail": [[]]}
    text = "".join(Encoder().chunks(obj, size=size))
    assert text == json.dumps(ref, indent=2)
    assert len(made) == len(items)
    # The standard library's encoder iterates a streamed array too.
    assert json.dumps(obj, indent=2) == json.dumps(ref, indent=2)


def test_frozen_objects_are_encoded_once_per_level():
    enc = Encoder()
    shared = enc.frozen({"exact": "1/3", "decimal": "0.333", "float": 1 / 3})
    obj = {"a": shared, "b": [shared, {"c": shared}]}
    assert dumps(obj, enc) == json.dumps(obj, indent=2)
    assert dumps(obj, enc) == json.dumps(obj, indent=2)  # cached texts reused
    assert set(enc._frozen[id(shared)][1]) == {1, 2, 3}


def test_frozen_cache_is_bounded():
    enc = Encoder(limit=3)
    objs = [enc.frozen({"i": i}) for i in range(10)]
    assert len(enc._frozen) <= 3
    assert dumps(objs, enc) == json.dumps(objs, indent=2)


def test_raw_text_is_verbatim_at_its_level_and_re_encoded_elsewhere():
    inner = {"k": [1, {"z": None}]}
    raw = RawJSON(dumps([inner]).replace("\n", "\n  "), 1)  # the text of [inner] at level 1
    assert dumps({"x": raw}) == json.dumps({"x": [inner]}, indent=2)
    assert dumps([[raw]]) == json.dumps([[[inner]]], indent=2)  # level 2: parsed and encoded again


@settings(max_examples=30)
@given(st.lists(st.lists(_json, max_size=5), max_size=6), st.integers(0, 3))
@example([[1, [2]], [], [{"a": []}]], 2)
@example([[1, [2]], [], [{"a": []}]], 1)
def test_streamed_text_batches_are_the_items_text(batches, level):
    """Items given as their text at their level, in batches (some empty), write as the items would;
    the array placed one level deeper than its texts is re-encoded, not copied."""
    from exactgrasp.io.jsonout import StreamedText

    items = [it for b in batches for it in b]
    ind = "\n" + "  " * level

    def texts():
        return iter([[json.dumps(it, indent=2).replace("\n", ind) for it in b] for b in batches])

    arr = StreamedText(len(items), texts, level)
    # Top level: items at level 1; a value of a top-level dict: items at level 2.
    assert dumps(arr) == json.dumps(items, indent=2)
    assert dumps({"x": arr, "y": [arr]}) == json.dumps({"x": items, "y": [items]}, indent=2)
    assert list(arr) == [RawJSON(t, level) for b in texts() for t in b]


class _ShortWrites(io.RawIOBase):
    """An unbuffered binary file that takes at most 1000 bytes per write (a pipe interrupted by
    a signal mid-write does that)."""

    def __init__(self):
        self.data = bytearray()

    def writable(self):
        return True

    def write(self, b):
        n = min(len(b), 1000)
        self.data += bytes(b[:n])
        return n


def test_every_byte_is_written_through_an_unbuffered_stream_with_short_writes():
    """``python -u`` / ``PYTHONUNBUFFERED`` gives a text stream over a raw file; the text layer
    ignores a short write, so a report piped elsewhere lost parts of its text."""
    obj = {"stances": Streamed(300, lambda: iter([{"i": i, "s": "x" * 50} for i in range(300)])), "n": [1.5] * 40}
    raw = _ShortWrites()
    fh = io.TextIOWrapper(raw, encoding="ascii", write_through=True)
    fh.write("before ")
    write_json(obj, fh)
    fh.write("after")
    fh.flush()
    assert raw.data.decode() == "before " + json.dumps(obj, indent=2) + "\nafter"
