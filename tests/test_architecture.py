"""The layering of the package (import-linter contracts in pyproject.toml) and its consequences."""
from __future__ import annotations

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_import_linter_contracts_hold():
    importlinter = pytest.importorskip("importlinter.cli")
    assert importlinter.lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True, no_logo=True) == 0


ENGINE = ("numbers", "geometry", "mechanics", "contact", "statics", "basket")

#: The scene format's finger-shape fields and the disc reduction's names: none may appear in the
#: engine's code (its docstrings may say what a caller's reduction did).
SHAPE_NAMES = ("finger_radius", "finger_centers", "disc_tolerance", "DiscReduction", "DiscReport",
               "reduce_disc", "has_discs")


def test_no_engine_module_knows_finger_shapes():
    import io
    import tokenize

    names = {name.split(".")[-1] for name in SHAPE_NAMES}
    hits = []
    for layer in ENGINE:
        for path in sorted((ROOT / "exactgrasp" / layer).glob("*.py")):
            text = path.read_text(encoding="utf-8")
            # Names in code only: comments and strings (docstrings included) are other tokens.
            for tok in tokenize.generate_tokens(io.StringIO(text).readline):
                if tok.type == tokenize.NAME and tok.string in names:
                    hits.append(f"{path.relative_to(ROOT)}:{tok.start[0]}: {tok.line.strip()}")
    assert not hits, "\n".join(hits)


def test_every_exception_is_defined_in_errors_py():
    import ast

    defined = []
    for path in sorted((ROOT / "exactgrasp").rglob("*.py")):
        if path.name == "errors.py" and path.parent.name == "exactgrasp":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef) and node.name.endswith("Error"):
                defined.append(f"{path.relative_to(ROOT)}: {node.name}")
    assert not defined, defined
