"""Part readers: WKT, GeoJSON, DXF, SVG, scene JSON, numpy arrays, shapely geometries, stdin.

A reader turns a file (or object) into a scene in the public format (exact number text), so
validation is :func:`exactgrasp.load_scene`'s, and reports what it did in
:class:`PartFile`: the format, the float policy applied (``floats``: ``None`` when every
number was decimal text, read exactly; ``"shortest-repr"`` or ``"round-N"`` when binary floats
were converted, :class:`~exactgrasp.io.formats._exact.FloatPolicy`) and notes (closing vertex
dropped, curves flattened, units, y axis negated for SVG...).

=========  ==========================================  ===========================  =========
format     what is read                                 numbers                      needs
=========  ==========================================  ===========================  =========
``json``   a scene file (README "Scene files")          decimal text, exact          --
``wkt``    POLYGON, one-member MULTIPOLYGON, LINEARRING decimal text, exact          --
``geojson`` Polygon, MultiPolygon(1), Feature(1)        decimal text, exact          --
``dxf``    one closed LWPOLYLINE / 2-D POLYLINE         floats -> policy             ezdxf
``svg``    one closed path / polygon / rect             floats -> policy             svgelements
array      an ``(n, 2)`` numpy array                    ints exact, floats -> policy numpy
shapely    Polygon, MultiPolygon(1), LinearRing         floats -> policy             shapely
=========  ==========================================  ===========================  =========

``ezdxf``, ``svgelements`` and ``shapely`` are the optional extra ``formats``, imported on
first use; a missing one is a one-line :class:`~exactgrasp.errors.MissingExtraError` (exit 2)
naming the extra.  ``"-"`` reads standard input (the format is recognised from the content).

**Fingers, centre of mass, radius** come from a *sidecar*: ``part.json`` beside ``part.dxf``
(same stem), a JSON object with any of :data:`SIDECAR_KEYS` (the scene keys other than
``vertices``, plus the catalog keys ``id``, ``poses``, ``openings`` that
:mod:`exactgrasp.io.batch` uses), or from keyword overrides (the command-line options
``--finger X,Y``, ``--center-of-mass X,Y``, ``--finger-radius R``), which win over the sidecar.

Examples
--------
>>> s = read_scene("POLYGON ((0 0, 2 -2, 4 0, 2 2, 0 0))", fingers=[["1", "-1"], ["3", "-1"]])
>>> s.polygon.n, s.notes
(4, ('closing vertex equal to the first dropped',))
"""
from __future__ import annotations

import dataclasses
import decimal
import json
import os
import sys
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from ...errors import InvalidPartFileError, InvalidSceneError
from ...numbers import Rational, parse_rational, rational_to_text
from ._exact import FloatPolicy, clean_outline

__all__ = ["PartFile", "FloatPolicy", "read_part", "read_scene", "parse_part", "detect_format", "read_sidecar",
           "FORMATS", "EXTENSIONS", "SIDECAR_KEYS", "CATALOG_KEYS"]

#: Formats by name, and the file extensions that select them.
EXTENSIONS = {".json": "json", ".geojson": "geojson", ".wkt": "wkt", ".dxf": "dxf", ".svg": "svg"}
FORMATS = ("json", "geojson", "wkt", "dxf", "svg")
#: Scene keys a sidecar (or a GeoJSON Feature's properties) may hold.
SCENE_KEYS = ("center_of_mass", "fingers", "finger_radius", "disc_tolerance", "name", "description")
#: Keys of a catalog entry that are not scene keys (see :mod:`exactgrasp.io.batch`).
CATALOG_KEYS = ("id", "poses", "openings")
SIDECAR_KEYS = SCENE_KEYS + CATALOG_KEYS

#: A part file larger than this is refused (a DXF of a whole assembly is not a part).
MAX_BYTES = 64 << 20


@dataclass(frozen=True)
class PartFile:
    """What a reader read: the scene mapping (exact text) and how it got there.

    Attributes
    ----------
    mapping : dict
        The scene in the public format: ``vertices`` as exact text, plus the sidecar's and the
        overrides' scene keys.
    format : str
        ``"json"``, ``"wkt"``, ``"geojson"``, ``"dxf"``, ``"svg"``, ``"array"``, ``"shapely"``.
    source : str
        The path, ``"-"`` for standard input, or ``"<array>"`` / ``"<shapely>"``.
    floats : str or None
        ``None`` when every coordinate was decimal text (read exactly); else the float policy
        that converted binary floats (``"shortest-repr"``, ``"round-N"``).
    notes : tuple of str
        What the reader did.
    catalog : dict
        The sidecar's catalog keys (``id``, ``poses``, ``openings``).
    text : str or None
        A scene JSON document as it was (validated by :func:`exactgrasp.load_scene`'s own
        reader); ``None`` once the mapping was changed or for other formats.
    """

    mapping: Dict[str, Any]
    format: str
    source: str
    floats: Optional[str] = None
    notes: Tuple[str, ...] = ()
    catalog: Dict[str, Any] = field(default_factory=dict)
    text: Optional[str] = None

    def report(self) -> Dict[str, Any]:
        """The reading report in JSON form (what batch lines and ``check --json`` state)."""
        return {"format": self.format, "source": self.source,
                "floats": self.floats or "none (decimal text read exactly)", "notes": list(self.notes)}


def detect_format(name: str, head: bytes = b"") -> str:
    """The format of a file from its extension, else from its first bytes.

    Examples
    --------
    >>> detect_format("part.DXF"), detect_format("-", b"  POLYGON ((0 0, 1 0, 0 1))")
    ('dxf', 'wkt')
    >>> detect_format("-", b'{"type": "Polygon", "coordinates": []}'), detect_format("-", b'{"vertices": []}')
    ('geojson', 'json')
    """
    ext = os.path.splitext(str(name))[1].lower()
    if ext in EXTENSIONS and ext != ".json":
        return EXTENSIONS[ext]
    text = head.lstrip()[:4096].decode("utf-8", "replace")
    if text.startswith("{"):
        if '"vertices"' in text:
            return "json"
        if '"type"' in text and any(f'"{t}"' in text for t in ("Polygon", "MultiPolygon", "Feature",
                                                                  "FeatureCollection")):
            return "geojson"
        return "json"
    if text.startswith("<"):
        return "svg"
    if text.startswith("AutoCAD Binary DXF") or text.startswith("0\n") or text.startswith("0\r\n") \
            or "SECTION" in text[:200]:
        return "dxf"
    word = text.split("(")[0].strip().upper()
    if word.startswith("SRID=") or word.split(" ")[0] in ("POLYGON", "MULTIPOLYGON", "LINEARRING", "LINESTRING",
                                                          "POINT", "GEOMETRYCOLLECTION", "MULTILINESTRING"):
        return "wkt"
    if ext == ".json":
        return "json"
    raise InvalidPartFileError(f"{name}: cannot tell the format (not JSON, WKT, GeoJSON, DXF or SVG); "
                               f"name it with --format {{{','.join(FORMATS)}}}", field="", path=str(name), format="")


def _located(exc: InvalidSceneError, source: str, fmt: str) -> InvalidPartFileError:
    msg = exc.message if isinstance(exc, InvalidPartFileError) else str(exc)
    return InvalidPartFileError(f"{source}: {msg}", field=getattr(exc, "field", ""), path=source, format=fmt)


def _as_text_points(pts: Sequence[Tuple[Rational, Rational]]) -> List[List[str]]:
    return [[rational_to_text(x), rational_to_text(y)] for x, y in pts]


def parse_part(content: bytes, fmt: str, source: str = "-", floats: FloatPolicy = FloatPolicy(),
               flatten: Any = None) -> PartFile:
    """Read part file ``content`` (bytes) of format ``fmt``; the scene keys it holds come along.

    ``flatten`` is the curve tolerance (exact text or rational; ``None``: curves are refused).

    Examples
    --------
    >>> p = parse_part(b"POLYGON ((0 0, 1 0, 0 1, 0 0))", "wkt", "tri.wkt")
    >>> p.mapping["vertices"], p.floats, p.notes
    ([['0', '0'], ['1', '0'], ['0', '1']], None, ('closing vertex equal to the first dropped',))
    """
    tol = _tolerance(flatten)
    notes: List[str] = []
    props: Dict[str, Any] = {}
    used_floats = False
    try:
        if len(content) > MAX_BYTES:
            raise InvalidPartFileError(f"the file has {len(content)} bytes, more than the limit {MAX_BYTES}",
                                       field="", path=source, format=fmt)
        if fmt == "json":
            try:
                data = json.loads(content.decode("utf-8"), parse_float=decimal.Decimal,
                                  parse_constant=_no_constant)
            except (UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise InvalidPartFileError(f"not valid JSON: {exc}", field="", path=source, format=fmt) from None
            if not isinstance(data, dict):
                raise InvalidPartFileError("a scene must be a JSON object with a 'vertices' key", field="",
                                           path=source, format=fmt)
            data = dict(data)
            catalog = {k: data.pop(k) for k in CATALOG_KEYS if k in data}
            return PartFile(data, "json", source, None, (), catalog, None if catalog else content.decode("utf-8"))
        if fmt == "wkt" or fmt == "geojson":
            from .text import read_geojson, read_wkt

            try:
                text = content.decode("utf-8")
            except UnicodeDecodeError:
                raise InvalidPartFileError("the file is not UTF-8 text", field="", path=source, format=fmt) from None
            pts, notes, props = (read_wkt if fmt == "wkt" else read_geojson)(text)
        elif fmt == "dxf":
            from .dxf import read_dxf

            pts, notes, used_floats = read_dxf(content, floats, tol)
        elif fmt == "svg":
            from .svg import read_svg

            pts, notes, used_floats = read_svg(content, floats, tol)
        else:
            raise InvalidPartFileError(f"unknown format {fmt!r}; expected one of {', '.join(FORMATS)}",
                                       field="format", path=source, format=fmt)
    except InvalidSceneError as exc:
        raise _located(exc, source, fmt) from None
    return _part(pts, notes, props, fmt, source, floats if used_floats else None)


def _part(pts, notes, props, fmt, source, policy: Optional[FloatPolicy]) -> PartFile:
    cleaned = clean_outline(pts, notes)
    if len(cleaned) < 3:
        raise InvalidPartFileError(f"{source}: the outline has {len(cleaned)} distinct vertices; a polygon needs 3",
                                   field="vertices", path=source, format=fmt)
    mapping = dict(props)
    mapping["vertices"] = _as_text_points(cleaned)
    return PartFile(mapping, fmt, source, policy.label if policy else None, tuple(notes))


def _tolerance(flatten: Any) -> Optional[Rational]:
    if flatten is None:
        return None
    try:
        tol = parse_rational(flatten)
    except ValueError as exc:
        raise InvalidPartFileError(f"--flatten: {exc}", field="flatten", path="", format="") from None
    if tol <= 0:
        raise InvalidPartFileError(f"--flatten takes a tolerance > 0, got {rational_to_text(tol)}",
                                   field="flatten", path="", format="")
    return tol


def _no_constant(name: str):
    raise InvalidPartFileError(f"{name} is not a finite number", field="", path="", format="json")


def _policy(floats: Union[None, int, FloatPolicy]) -> FloatPolicy:
    if isinstance(floats, FloatPolicy):
        return floats
    return FloatPolicy(digits=floats)


def read_sidecar(path: Union[str, os.PathLike]) -> Dict[str, Any]:
    """The sidecar JSON object at ``path`` (numbers kept exact: ints and ``Decimal``).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "part.json"
    >>> _ = p.write_text('{"fingers": [[0.5, 0], [0, 0.5]], "finger_radius": 0}')
    >>> read_sidecar(p)["fingers"]
    [[Decimal('0.5'), 0], [0, Decimal('0.5')]]
    """
    path = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            data = json.loads(fh.read().decode("utf-8"), parse_float=decimal.Decimal, parse_constant=_no_constant)
    except OSError as exc:
        raise InvalidPartFileError(f"{path}: cannot read the sidecar: {exc.strerror}", field="", path=path,
                                   format="sidecar") from None
    except (UnicodeDecodeError, json.JSONDecodeError, InvalidPartFileError) as exc:
        raise InvalidPartFileError(f"{path}: the sidecar is not valid JSON: {exc}", field="", path=path,
                                   format="sidecar") from None
    if not isinstance(data, dict):
        raise InvalidPartFileError(f"{path}: a sidecar is a JSON object", field="", path=path, format="sidecar")
    for key in data:
        if key not in SIDECAR_KEYS:
            raise InvalidPartFileError(f"{path}: unknown sidecar key {key!r}; allowed: {', '.join(SIDECAR_KEYS)}",
                                       field=str(key), path=path, format="sidecar")
    return data


def sidecar_path(path: str) -> Optional[str]:
    """``part.json`` beside ``part.dxf`` (same stem), if there is one and it is not the part itself."""
    if path == "-":
        return None
    stem, ext = os.path.splitext(path)
    cand = stem + ".json"
    if ext.lower() != ".json" and os.path.isfile(cand):
        return cand
    return None


def read_part(source: Any, *, format: Optional[str] = None, floats: Union[None, int, FloatPolicy] = None,
              flatten: Any = None, sidecar: Union[None, bool, str, os.PathLike] = None) -> PartFile:
    """Read a part from a file path, ``"-"`` (stdin), WKT / GeoJSON text, a numpy array or shapely geometry.

    Parameters
    ----------
    source : path, str, numpy array or shapely geometry
        A path (the format from its extension or content), ``"-"`` for standard input, a text
        holding WKT, GeoJSON or a scene (recognised by its first characters), an ``(n, 2)``
        array of vertices or a shapely ``Polygon`` / ``LinearRing``.
    format : str, optional
        Force the format (``json``, ``wkt``, ``geojson``, ``dxf``, ``svg``).
    floats : int or FloatPolicy, optional
        ``None``: binary floats by their shortest repr; an int ``N``: rounded to ``N``
        decimal places (the ``--round`` option).
    flatten : number or text, optional
        Replace curves by chords within this tolerance (exact; default: curves are refused).
    sidecar : bool or path, optional
        The sidecar JSON (default: ``part.json`` beside a ``part.dxf`` path when it exists;
        ``False``: none).

    Returns
    -------
    PartFile

    Raises
    ------
    InvalidPartFileError
        A one-line message starting with the source (exit status 2).
    MissingExtraError
        The format needs the optional extra ``formats``.

    Examples
    --------
    >>> import numpy as np
    >>> p = read_part(np.array([[0.0, 0.0], [1.5, 0.0], [0.0, 0.1], [0.0, 0.0]]))
    >>> p.mapping["vertices"], p.floats
    ([['0', '0'], ['3/2', '0'], ['0', '1/10']], 'shortest-repr')
    """
    policy = _policy(floats)
    if not isinstance(source, (str, bytes, os.PathLike)):
        from .objects import is_shapely, read_array, read_shapely

        if is_shapely(source):
            pts, notes, _ = read_shapely(source, policy)
            return _part(pts, notes, {}, "shapely", "<shapely>", policy)
        try:
            pts, notes, used = read_array(source, policy)
        except InvalidSceneError as exc:
            raise _located(exc, "<array>", "array") from None
        return _part(pts, notes, {}, "array", "<array>", policy if used else None)
    if isinstance(source, bytes):
        content, name = source, "<bytes>"
    elif isinstance(source, str) and source != "-" and source.lstrip()[:1] in ("{", "<") or \
            isinstance(source, str) and source.lstrip().upper().startswith(("POLYGON", "MULTIPOLYGON", "LINEARRING",
                                                                            "SRID=")):
        content, name = source.encode("utf-8"), "<string>"
    elif source == "-":
        content, name = sys.stdin.buffer.read(), "-"
    else:
        name = os.fspath(source)
        if not os.path.exists(name):
            raise InvalidPartFileError(f"no such file: {name}", field="", path=name, format="")
        if os.path.isdir(name):
            raise InvalidPartFileError(f"{name} is a directory, not a part file", field="", path=name, format="")
        if os.path.getsize(name) > MAX_BYTES:
            raise InvalidPartFileError(f"{name}: the file has more than {MAX_BYTES} bytes", field="", path=name,
                                       format="")
        try:
            with open(name, "rb") as fh:
                content = fh.read()
        except OSError as exc:
            raise InvalidPartFileError(f"cannot read {name}: {exc.strerror}", field="", path=name, format="") from None
    fmt = format or detect_format(name, content[:4096])
    if fmt not in FORMATS:
        raise InvalidPartFileError(f"unknown format {fmt!r}; expected one of {', '.join(FORMATS)}", field="format",
                                   path=name, format=fmt)
    part = parse_part(content, fmt, name, policy, flatten)
    side = None
    if sidecar is None or sidecar is True:
        side = sidecar_path(name) if name not in ("<string>", "<bytes>") else None
        if sidecar is True and side is None:
            raise InvalidPartFileError(f"{name}: no sidecar {os.path.splitext(name)[0]}.json", field="", path=name,
                                       format="sidecar")
    elif sidecar is not False:
        side = os.fspath(sidecar)
    if side is not None:
        part = with_sidecar(part, read_sidecar(side), side)
    return part


def with_sidecar(part: PartFile, data: Mapping[str, Any], where: str = "sidecar") -> PartFile:
    """``part`` with a sidecar's scene keys (over the file's own) and catalog keys."""
    mapping = dict(part.mapping)
    catalog = dict(part.catalog)
    for k, v in data.items():
        (catalog if k in CATALOG_KEYS else mapping)[k] = v
    return dataclasses.replace(part, mapping=mapping, catalog=catalog, text=None,
                               notes=part.notes + (f"fingers / centre of mass / radius from {where}",)
                               if any(k in data for k in SCENE_KEYS) else part.notes)


def with_overrides(part: PartFile, *, fingers: Any = None, center_of_mass: Any = None, finger_radius: Any = None,
                   disc_tolerance: Any = None) -> PartFile:
    """``part`` with scene keys given directly (command-line options win over the sidecar)."""
    mapping = dict(part.mapping)
    for key, value in (("fingers", fingers), ("center_of_mass", center_of_mass), ("finger_radius", finger_radius),
                       ("disc_tolerance", disc_tolerance)):
        if value is not None:
            mapping[key] = value
    if mapping == part.mapping:
        return part
    return dataclasses.replace(part, mapping=mapping, text=None)


def scene_of(part: PartFile):
    """The validated :class:`~exactgrasp.scene.Scene` of a part, the reader's notes first.

    Examples
    --------
    >>> [n.split(":")[0] for n in scene_of(parse_part(b"POLYGON ((0 0, 0 1, 1 0))", "wkt")).notes]
    ['vertices were clockwise; reversed to counter-clockwise']
    """
    from ...scene import load_scene

    try:
        scene = load_scene(part.text if part.text is not None else part.mapping)
    except InvalidSceneError as exc:
        if part.format == "json":
            raise
        raise InvalidPartFileError(f"{part.source}: {exc}", field=exc.field, path=part.source,
                                   format=part.format) from None
    if not part.notes:
        return scene
    return dataclasses.replace(scene, notes=tuple(part.notes) + tuple(scene.notes))


def read_scene(source: Any, *, format: Optional[str] = None, floats: Union[None, int, FloatPolicy] = None,
               flatten: Any = None, sidecar: Union[None, bool, str, os.PathLike] = None, fingers: Any = None,
               center_of_mass: Any = None, finger_radius: Any = None, disc_tolerance: Any = None):
    """:func:`read_part` and validation: a :class:`~exactgrasp.scene.Scene` from any supported input.

    The keyword scene entries (``fingers``, ``center_of_mass``, ``finger_radius``,
    ``disc_tolerance``) win over the sidecar's; the scene's ``notes`` start with the reader's.

    Examples
    --------
    >>> import numpy as np
    >>> s = read_scene(np.array([[0, 0], [4, 0], [0, 3]]), fingers=[["1", "0"], ["0", "1"]])
    >>> s.sigma0_squared
    mpq(2,1)
    """
    part = read_part(source, format=format, floats=floats, flatten=flatten, sidecar=sidecar)
    part = with_overrides(part, fingers=fingers, center_of_mass=center_of_mass, finger_radius=finger_radius,
                          disc_tolerance=disc_tolerance)
    return scene_of(part)
