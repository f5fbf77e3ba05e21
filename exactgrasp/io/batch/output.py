"""The results file of a batch: one JSON line per task, crash-safe, resumable, canonical at the end.

* **Atomic lines.**  Only the main process writes; each line is written whole with one
  ``write`` on an ``O_APPEND`` descriptor, then ``fsync``: a crash or ``SIGKILL`` loses at most
  the line being written, never one already written.
* **Resume.**  Opening the file reads the complete lines (their ``key``); a torn last line
  (no newline, or not JSON) is cut off.  A key whose line was computed with other operations,
  another mode or another detail is run again; with ``retry_failed`` so are ``error`` and ``budget`` lines.
* **Lock.**  The file is locked (``flock``) while a batch writes it: a second batch on the same
  file is refused instead of interleaving.
* **Canonical order.**  When a batch finishes, the file is rewritten (to a temporary file,
  ``fsync``, ``os.replace``) with one line per key, the newest, in catalog order (keys no longer
  in the catalog last, by key).  So the finished file does not depend on completion order:
  the same catalog gives the same file, byte for byte, on every backend.

Examples
--------
>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "out.jsonl")
>>> with ResultsFile(path) as f:
...     f.append('{"key": "b", "status": "ok"}'); f.append('{"key": "a", "status": "ok"}')
...     n = f.finalize({"a": 0, "b": 1})
>>> open(path).read()
'{"key": "a", "status": "ok"}\\n{"key": "b", "status": "ok"}\\n'
"""
from __future__ import annotations

import fcntl
import json
import os
import tempfile
from typing import Dict, List, Optional, Tuple

from ...errors import InvalidCatalogError

__all__ = ["ResultsFile"]


class ResultsFile:
    """An append-only JSONL results file (see the module docstring)."""

    def __init__(self, path: str):
        self.path = os.fspath(path)
        self.fd: Optional[int] = None
        self.torn = 0

    def __enter__(self) -> "ResultsFile":
        try:
            self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        except OSError as exc:
            raise InvalidCatalogError(f"cannot open the output {self.path}: {exc.strerror}", path=self.path) from None
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            self.fd = None
            raise InvalidCatalogError(f"{self.path} is being written by another batch (locked)",
                                      path=self.path) from None
        return self

    def __exit__(self, *exc) -> None:
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def _read(self) -> Tuple[List[Tuple[str, str]], int]:
        """``[(key, line)]`` of the complete lines, and the byte offset where they end."""
        with open(self.path, "rb") as fh:
            data = fh.read()
        out = []
        good_end = 0
        pos = 0
        while pos < len(data):
            nl = data.find(b"\n", pos)
            if nl < 0:
                break  # torn: written without its newline
            raw = data[pos:nl]
            try:
                rec = json.loads(raw.decode("utf-8"))
                key = rec["key"] if isinstance(rec, dict) else None
            except (ValueError, KeyError, UnicodeDecodeError):
                key = None
            if key is None:
                break  # torn inside (a crash mid-write of a later line cannot leave valid JSON here)
            out.append((str(key), raw.decode("utf-8")))
            pos = nl + 1
            good_end = pos
        return out, good_end

    def load(self) -> Dict[str, dict]:
        """The complete lines already in the file, by key (the newest); cuts a torn tail off."""
        lines, end = self._read()
        size = os.fstat(self.fd).st_size
        if end < size:
            self.torn = size - end
            os.ftruncate(self.fd, end)
            os.fsync(self.fd)
        out: Dict[str, dict] = {}
        for key, line in lines:
            out[key] = json.loads(line)
        return out

    def append(self, line: str) -> None:
        """Write one complete line and make it durable."""
        data = (line.rstrip("\n") + "\n").encode("utf-8")
        view = memoryview(data)
        while view:
            n = os.write(self.fd, view)
            view = view[n:]
        os.fsync(self.fd)

    def finalize(self, order: Dict[str, int]) -> int:
        """Rewrite the file canonically (one line per key, catalog order); returns the line count."""
        lines, _ = self._read()
        newest: Dict[str, str] = {}
        for key, line in lines:
            newest[key] = line
        big = len(order) + 1
        keys = sorted(newest, key=lambda k: (order.get(k, big), "" if k in order else k))
        folder = os.path.dirname(os.path.abspath(self.path))
        fd, tmp = tempfile.mkstemp(prefix=".exactgrasp-batch-", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
                for k in keys:
                    fh.write(newest[k] + "\n")
                fh.flush()
                os.fsync(fh.fileno())
            os.chmod(tmp, 0o644)
            os.replace(tmp, self.path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        try:
            dfd = os.open(folder, os.O_RDONLY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)
        except OSError:  # pragma: no cover - file systems without directory fsync
            pass
        return len(keys)
