"""Catalogs: what ``exactgrasp batch CATALOG`` runs, one task per part and pose.

A catalog is

* a **JSONL** file (``.jsonl`` / ``.ndjson``, or ``-`` for standard input): one JSON object a
  line, either a scene (README "Scene files") or ``{"file": "part.dxf", ...}`` naming a part
  file (relative to the JSONL's folder) with scene keys that win over the file's sidecar; each
  may carry the catalog keys ``id`` (stable name for resuming; default ``<jsonl stem>:<line>``),
  ``poses`` and ``openings``;
* a **folder** (searched recursively, hidden entries skipped) or a **glob** of part files:
  ``.json`` scenes, ``.wkt``, ``.geojson``, ``.dxf``, ``.svg``; ``part.json`` beside
  ``part.dxf`` is that part's sidecar (fingers, centre of mass, radius, and the catalog keys),
  not a scene; the id of a file is its path relative to the folder (or the glob's fixed
  prefix), with ``/`` separators;
* a single part file.

**Poses** (``"poses": [...]``): each pose is ``{"rotation": R, "fingers": [...], "openings":
[...], "name": "..."}`` (all optional but ``rotation``); the part (vertices, centre of mass,
fingers given as points or disc centres) is turned about the origin by the exact rational
rotation ``R``: ``{"t": "1/2"}`` (``t = tan(theta/2)``), ``{"cos": "3/5", "sin": "4/5"}`` (a
Pythagorean pair, ``cos^2 + sin^2 = 1`` checked exactly), ``{"pair": [3, 4]}`` (an integer
vector whose length is an integer) or ``{"degrees": 90}`` (multiples of 90 only: other angles
have no rational rotation, the error proposes a ``t``).  Contacts ``{"edge": j, "u": u}``
turn with the part; a pose's own ``fingers`` replace the part's (world frame of the pose).
Each pose is its own task and output line, keyed ``<id>@<name>`` (default name ``pose<k>``).

**Openings** (``"openings": ["3/2", 2]``, per part or per pose): finger distances at which to
say whether the part is still held, ``sigma < sigma1`` (exact), with the margin
``sigma1 - sigma``, in the drop-off result; they will also feed grasp selection.

Examples
--------
>>> import json, pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "c.jsonl").write_text(json.dumps({"id": "tri", "vertices": [[0, 0], [4, 0], [0, 3]],
...                                             "poses": [{"rotation": {"t": "1/2"}}, {"name": "up"}]}) + "\\n")
>>> [i.key for i in read_catalog(str(d / "c.jsonl"))]
['tri@pose0', 'tri@up']
"""
from __future__ import annotations

import decimal
import glob as _glob
import json
import os
import sys
from dataclasses import dataclass, replace
from typing import Any, Dict, Iterable, List, Optional, Tuple

from ...errors import InvalidCatalogError, InvalidPartFileError
from ..formats import CATALOG_KEYS, EXTENSIONS, read_sidecar, sidecar_path

__all__ = ["Task", "read_catalog", "catalog_of_objects", "JSONL_EXTENSIONS"]

JSONL_EXTENSIONS = (".jsonl", ".ndjson")
_CAD = tuple(e for e in EXTENSIONS if e != ".json")
#: Keys of a JSONL line beyond the scene's: the catalog keys and ``file``.
LINE_KEYS = CATALOG_KEYS + ("file",)


@dataclass(frozen=True)
class Task:
    """One part at one pose: what a worker computes (picklable; file bytes travel with it).

    ``mapping`` holds the scene entries known without reading the part file (a JSONL scene,
    a sidecar's); ``path`` names a part file that is read in the main process (``content``),
    so a remote worker needs no shared file system.  ``error`` is a failure found while
    reading the catalog (the worker then only writes the error line).
    """

    key: str
    part_id: str
    source: str
    index: int
    pose: Optional[Dict[str, Any]] = None
    pose_label: Optional[str] = None
    mapping: Optional[Dict[str, Any]] = None
    path: Optional[str] = None
    content: Optional[bytes] = None
    openings: Tuple[Any, ...] = ()
    error: Optional[Dict[str, Any]] = None

    def loaded(self) -> "Task":
        """The task with its part file's bytes (an unreadable file becomes the task's error)."""
        if self.path is None or self.content is not None or self.error is not None:
            return self
        try:
            with open(self.path, "rb") as fh:
                content = fh.read()
        except OSError as exc:
            return replace(self, error=_error_dict(InvalidPartFileError(
                f"{self.source}: cannot read: {exc.strerror}", field="", path=self.path, format="")))
        return replace(self, content=content)


def _error_dict(exc: Exception) -> Dict[str, Any]:
    from .work import error_json

    return error_json(exc)


def _json_loads(text: str) -> Any:
    def constant(name):
        raise ValueError(f"{name} is not a finite number")

    return json.loads(text, parse_float=decimal.Decimal, parse_constant=constant)


def _expand(base: Task, catalog: Dict[str, Any], counter: List[int]) -> List[Task]:
    """One task per pose (or one for the part), numbered in catalog order."""
    openings = catalog.get("openings", ())
    poses = catalog.get("poses")
    err = None
    if not isinstance(openings, (list, tuple)):
        err = InvalidCatalogError(f"{base.source}: 'openings' must be a list of numbers", path=base.source)
        openings = ()
    if poses is not None and (not isinstance(poses, list) or not poses
                              or not all(isinstance(p, dict) for p in poses)):
        err = InvalidCatalogError(f"{base.source}: 'poses' must be a non-empty list of objects", path=base.source)
        poses = None
    if poses is None:
        counter[0] += 1
        t = replace(base, index=counter[0] - 1, openings=tuple(openings))
        return [replace(t, error=_error_dict(err)) if err else t]
    out = []
    for k, pose in enumerate(poses):
        name = pose.get("name", f"pose{k}")
        if not isinstance(name, str) or not name:
            name = f"pose{k}"
        counter[0] += 1
        own = pose.get("openings", openings)
        out.append(replace(base, key=f"{base.part_id}@{name}", index=counter[0] - 1, pose=pose, pose_label=name,
                           openings=tuple(own) if isinstance(own, (list, tuple)) else (),
                           error=_error_dict(err) if err else None))
    return out


def _scene_with_catalog_keys(path: str) -> Optional[Dict[str, Any]]:
    """A ``.json`` scene file that holds catalog keys (poses, openings, id), parsed; else None."""
    if not path.lower().endswith(".json"):
        return None
    try:
        with open(path, "rb") as fh:
            data = _json_loads(fh.read().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None  # the worker reports what is wrong with the file
    if isinstance(data, dict) and "vertices" in data and any(k in data for k in CATALOG_KEYS):
        return data
    return None


def _file_task(path: str, part_id: str, counter: List[int], extra: Optional[Dict[str, Any]] = None) -> List[Task]:
    base = Task(key=part_id, part_id=part_id, source=path, index=0, path=path)
    catalog: Dict[str, Any] = {}
    mapping: Dict[str, Any] = {}
    scene = _scene_with_catalog_keys(path)
    if scene is not None:
        # A scene file with its own poses / openings: read here, so each pose is a task.
        scene.pop("id", None)
        catalog = {k: scene.pop(k) for k in CATALOG_KEYS if k in scene}
        scene.update({k: v for k, v in (extra or {}).items() if k not in CATALOG_KEYS})
        catalog.update({k: v for k, v in (extra or {}).items() if k in CATALOG_KEYS})
        return _expand(replace(base, path=None, mapping=scene), catalog, counter)
    try:
        side = sidecar_path(path)
        if side is not None:
            for k, v in read_sidecar(side).items():
                (catalog if k in CATALOG_KEYS else mapping)[k] = v
    except InvalidPartFileError as exc:
        counter[0] += 1
        return [replace(base, index=counter[0] - 1, error=_error_dict(exc))]
    for k, v in (extra or {}).items():
        (catalog if k in CATALOG_KEYS else mapping)[k] = v
    if mapping:
        base = replace(base, mapping=mapping)
    return _expand(base, catalog, counter)


def _is_sidecar(path: str) -> bool:
    stem = os.path.splitext(path)[0]
    return path.lower().endswith(".json") and any(os.path.isfile(stem + e) or os.path.isfile(stem + e.upper())
                                                  for e in _CAD)


def _part_files(root: str) -> List[str]:
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
        for f in sorted(filenames):
            if f.startswith("."):
                continue
            p = os.path.join(dirpath, f)
            if os.path.splitext(f)[1].lower() in EXTENSIONS and not _is_sidecar(p):
                out.append(p)
    return out


def _rel_id(path: str, root: str) -> str:
    return os.path.relpath(path, root).replace(os.sep, "/")


def _jsonl(lines: Iterable[str], source: str, base_dir: str, counter: List[int]) -> List[Task]:
    stem = os.path.splitext(os.path.basename(source))[0] or "stdin"
    out: List[Task] = []
    for lineno, raw in enumerate(lines, start=1):
        if not raw.strip():
            continue
        where = f"{source}:{lineno}"
        default_id = f"{stem}:{lineno}"
        try:
            obj = _json_loads(raw)
        except (json.JSONDecodeError, ValueError) as exc:
            counter[0] += 1
            msg = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
            out.append(Task(key=default_id, part_id=default_id, source=where, index=counter[0] - 1,
                            error=_error_dict(InvalidCatalogError(f"{where}: not valid JSON: {msg}", path=where))))
            continue
        if not isinstance(obj, dict):
            counter[0] += 1
            out.append(Task(key=default_id, part_id=default_id, source=where, index=counter[0] - 1,
                            error=_error_dict(InvalidCatalogError(f"{where}: a catalog line is a JSON object",
                                                                  path=where))))
            continue
        pid = obj.get("id", default_id)
        if not isinstance(pid, str) or not pid or "@" in pid:
            pid = default_id
        if "file" in obj:
            f = obj.pop("file")
            extra = {k: v for k, v in obj.items() if k != "id"}
            if not isinstance(f, str):
                counter[0] += 1
                out.append(Task(key=pid, part_id=pid, source=where, index=counter[0] - 1,
                                error=_error_dict(InvalidCatalogError(f"{where}: 'file' must be a path", path=where))))
                continue
            path = f if os.path.isabs(f) else os.path.join(base_dir, f)
            out.extend(replace(t, source=f"{where} ({f})") for t in _file_task(path, pid, counter, extra))
            continue
        catalog = {k: obj.pop(k) for k in CATALOG_KEYS if k in obj}
        out.extend(_expand(Task(key=pid, part_id=pid, source=where, index=0, mapping=obj), catalog, counter))
    return out


def _dedupe(tasks: List[Task]) -> List[Task]:
    seen: Dict[str, str] = {}
    out = []
    for t in tasks:
        if t.key in seen:
            err = InvalidCatalogError(f"{t.source}: duplicate id {t.key!r} (first at {seen[t.key]})", path=t.source)
            key = f"{t.key}#{t.index}"
            out.append(replace(t, key=key, part_id=key, error=_error_dict(err)))
            continue
        seen[t.key] = t.source
        out.append(t)
    return out


def read_catalog(catalog: str) -> List[Task]:
    """The tasks of a catalog path (JSONL, folder, glob, one part file, ``-``), in catalog order.

    Raises
    ------
    InvalidCatalogError
        The catalog itself cannot be read (no such file, an empty glob); a bad *part* is a
        task with an ``error`` instead, so the batch records it and goes on.
    """
    counter = [0]
    if catalog == "-":
        return _dedupe(_jsonl(sys.stdin.read().splitlines(), "stdin", os.getcwd(), counter))
    if os.path.isdir(catalog):
        files = _part_files(catalog)
        if not files:
            raise InvalidCatalogError(f"{catalog}: no part files (.json .wkt .geojson .dxf .svg) in the folder",
                                      path=catalog)
        return _dedupe([t for f in files for t in _file_task(f, _rel_id(f, catalog), counter)])
    if os.path.isfile(catalog):
        if catalog.lower().endswith(JSONL_EXTENSIONS):
            try:
                with open(catalog, encoding="utf-8") as fh:
                    lines = fh.read().splitlines()
            except (OSError, UnicodeDecodeError) as exc:
                raise InvalidCatalogError(f"{catalog}: cannot read the catalog: {exc}", path=catalog) from None
            return _dedupe(_jsonl(lines, catalog, os.path.dirname(os.path.abspath(catalog)), counter))
        return _file_task(catalog, os.path.basename(catalog), counter)
    if _glob.has_magic(catalog):
        files = sorted(f for f in _glob.glob(catalog, recursive=True)
                       if os.path.isfile(f) and os.path.splitext(f)[1].lower() in EXTENSIONS and not _is_sidecar(f))
        if not files:
            raise InvalidCatalogError(f"{catalog}: the pattern matches no part files", path=catalog)
        fixed = catalog[:min((catalog.find(c) for c in "*?[" if c in catalog))]
        root = fixed if fixed.endswith(("/", os.sep)) else (os.path.dirname(fixed) or ".")
        return _dedupe([t for f in files for t in _file_task(f, _rel_id(f, root), counter)])
    raise InvalidCatalogError(f"no such catalog: {catalog} (a JSONL file, a folder, a glob or a part file)",
                              path=catalog)


def catalog_of_objects(items: Iterable[Any]) -> List[Task]:
    """Tasks from Python objects: scene mappings (with optional catalog keys), ``Scene`` objects,
    or ``(id, mapping_or_scene_or_path)`` pairs.

    Examples
    --------
    >>> [t.key for t in catalog_of_objects([{"vertices": [[0, 0], [1, 0], [0, 1]]}, ("b", "part.dxf")])]
    ['0', 'b']
    """
    counter = [0]
    out: List[Task] = []
    for k, item in enumerate(items):
        pid = str(k)
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str):
            pid, item = item
        if isinstance(item, (str, os.PathLike)):
            out.extend(_file_task(os.fspath(item), pid, counter))
            continue
        if hasattr(item, "to_mapping") and hasattr(item, "polygon"):
            item = item.to_mapping()
        if not isinstance(item, dict):
            counter[0] += 1
            out.append(Task(key=pid, part_id=pid, source=f"item {k}", index=counter[0] - 1,
                            error=_error_dict(InvalidCatalogError(
                                f"item {k}: expected a scene mapping, a Scene, a path or an (id, ...) pair, "
                                f"got {type(item).__name__}", path=f"item {k}"))))
            continue
        obj = dict(item)
        pid = obj.pop("id", pid) if isinstance(obj.get("id", pid), str) else pid
        catalog = {c: obj.pop(c) for c in CATALOG_KEYS if c in obj}
        out.extend(_expand(Task(key=pid, part_id=pid, source=f"item {k}", index=0, mapping=obj), catalog, counter))
    return _dedupe(out)
