"""Claims about the order of the stances, the first puncture, the escape route and the depth."""
from __future__ import annotations

from collections import Counter
from typing import List, Sequence

from ..numbers.kernel import OrderKey

from ._base import (FORMAT3, _get, _malformed, _text)


class RouteClaims:
    def ids(self, key: str) -> List[str]:
        v = _get(self.cert, key, list, "")
        for sid in v:
            if not isinstance(sid, str):
                raise _malformed(f"ids must be strings, got {sid!r}", key)
        return v

    def known(self, key: str, ids: Sequence[str]) -> None:
        missing = [i for i in ids if i not in self.by_id]
        self.claim(f"{key}: references only stances of the certificate", not missing,
                   f"unknown stance id(s) {missing} (no such entry in 'stances')")

    def order(self) -> None:
        groups = _get(self.cert, "order", list, "")
        flat = []
        for g in groups:
            if not isinstance(g, list) or not g or not all(isinstance(i, str) for i in g):
                raise _malformed("each group must be a non-empty list of ids", "order")
            flat.extend(g)
        self.known("order", flat)
        counts = Counter(flat)  # one pass: a certificate may list many stances
        dup = sorted(i for i, n in counts.items() if n > 1)
        self.claim("order: lists each stance once", not dup, f"repeated {dup}")
        every = set(self.by_id)
        self.claim("order: lists every stance", set(flat) == every,
                   f"missing {sorted(every - set(flat))}")
        prev = None
        for gi, g in enumerate(groups):
            h = self.by_id[g[0]]["height"]
            for sid in g[1:]:
                self.claim(f"order: group {gi} is an exact tie", self.by_id[sid]["height"] == h,
                           f"height({sid!r}) = {_text(self.by_id[sid]['height'])} != height({g[0]!r}) = {_text(h)}")
            if prev is not None:
                self.claim(f"order: group {gi} is higher than group {gi - 1}", h > prev[1],
                           f"height({g[0]!r}) = {_text(h)} is not above height({prev[0]!r}) = {_text(prev[1])}")
            prev = (g[0], h)
        self.claim("order: heights sorted, ties exactly equal", True)

    def is_basket(self, sid: str) -> bool:
        d = self.by_id[sid]
        return not d["single"] and d["role"] == "min" and d["compressive"]

    def depth(self) -> None:
        h0 = self.h0
        path = self.ids("path")
        limiting = self.ids("limiting")
        self.known("path", path)
        self.known("limiting", limiting)
        # Format /3 states the proved depth as 'depth' (the escape claims) and the contour
        # search's value, which these claims are about, as 'fast_depth'.
        key = "fast_depth" if self.cert.get("format") == FORMAT3 else "depth"
        depth_t = self.cert.get(key, "missing")
        fp_t = self.cert.get("first_puncture", "missing")
        if depth_t == "missing" or fp_t == "missing":
            raise _malformed(f"missing key {key!r} or 'first_puncture'", "")
        depth = None if depth_t is None else self.num(depth_t, key)
        fp = None if fp_t is None else self.num(fp_t, "first_puncture")
        H = {sid: d["height"] for sid, d in self.by_id.items()}
        basket_exits = [sid for sid, d in self.by_id.items() if d["exit_of"] == "basket"]
        for sid in basket_exits:
            self.claim(f"stance {sid!r}: an exit of the basket lies above it (height > h0)", H[sid] > h0,
                       f"height {_text(H[sid])} <= h0 = {_text(h0)}")
            self.claim(f"stance {sid!r}: an exit of the basket is not itself a basket",
                       not self.is_basket(sid), "a compressive minimum")
        if basket_exits:
            low = min((H[sid] for sid in basket_exits), key=OrderKey)
            self.claim("first_puncture == min(height - h0) over the exits of the basket",
                       fp is not None and fp == low - h0,
                       f"stated {fp_t}, computed {_text(low - h0)}")
        else:
            self.claim("first_puncture is null (the basket has no exits)", fp is None, f"stated {fp_t}")
        if depth is None:
            self.claim("depth is null only without a limiting stance", not limiting,
                       f"limiting {limiting} but no depth")
            return
        self.claim("limiting is not empty (a depth needs a limiting stance)", bool(limiting))
        hl = H[limiting[0]]
        for sid in limiting[1:]:
            self.claim(f"limiting: {sid!r} ties with {limiting[0]!r}", H[sid] == hl,
                       f"height {_text(H[sid])} != {_text(hl)}")
        self.claim("depth == height(limiting) - h0", depth == hl - h0,
                   f"stated {_text(depth)}, computed {_text(hl - h0)}")
        # The escape route.
        self.claim("path: starts with an exit of the basket", bool(path) and path[0] in basket_exits,
                   f"path {path}")
        self.claim("path: passes the limiting stance", limiting[0] in path, f"{limiting[0]!r} not in {path}")
        basin, basin_h = "the grasp", h0
        for i, sid in enumerate(path):
            if self.is_basket(sid):
                prev = path[i - 1] if i else None
                ok = prev is not None and not self.by_id[prev]["single"] and \
                    self.by_id[prev]["role"] == "max" and self.by_id[prev]["compressive"] and H[sid] < H[prev]
                self.claim(f"path: basket {sid!r} is entered over a barrier (a compressive maximum above it)", ok,
                           f"preceded by {prev!r}")
                self.claim(f"path: basket {sid!r} is not the end of the route", i + 1 < len(path),
                           "the route ends in a basket, not an escape")
                basin, basin_h = sid, H[sid]
            elif self.by_id[sid]["single"]:
                self.claim(f"path: single-finger exit {sid!r} lies above the basket it leaves ({basin})",
                           H[sid] > basin_h, f"height {_text(H[sid])} <= {_text(basin_h)}")
        last = self.by_id[path[-1]]
        self.claim("path: ends where the part escapes (a single-finger exit, a stance that no compressive "
                   "forces hold, or a neutral (degenerate) barrier)",
                   last["single"] or not last["compressive"] or last["role"] == "degenerate",
                   f"the route ends at {path[-1]!r}, a compressive {last['role']} of the contour")
        top = max((H[sid] for sid in path), key=OrderKey)
        self.claim("path: limiting is the highest stance on the route", top == hl,
                   f"the route reaches {_text(top)} above height(limiting) = {_text(hl)}")
        self.claim("depth >= first_puncture", fp is not None and depth >= fp,
                   f"depth {_text(depth)} < first_puncture {fp_t}")
        for sid in basket_exits:
            if self.by_id[sid]["single"]:
                self.claim(f"depth <= height({sid!r}) - h0 (a single-finger exit lets the part fall)",
                           depth <= H[sid] - h0, f"depth {_text(depth)} > {_text(H[sid] - h0)}")

    # -- drop-off -------------------------------------------------------------------
