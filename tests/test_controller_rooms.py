"""The controllers in baselines/ are rooms with narrow doors: no module imports another's private names or reads
another object's private fields, every module imports on its own (no circular import), each says in its first
line what it does, and the settings' one checker names what it refuses."""

from __future__ import annotations

import ast
import math
import pathlib
import subprocess
import sys
from dataclasses import dataclass

import numpy as np
import pytest

from baselines._settings import check_fields, check_number

BASELINES = pathlib.Path(__file__).resolve().parents[1] / "baselines"
MODULES = sorted(BASELINES.glob("*.py"))


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_no_module_reaches_into_another_ones_private_parts(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("baselines"):
            assert not [a.name for a in node.names if _private(a.name)], (path.name, node.lineno)
        if isinstance(node, ast.Attribute) and _private(node.attr):
            # Only an object's own methods read its private fields (self, or cls in a classmethod).
            assert isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"), (path.name, node.lineno)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_every_module_says_first_what_it_does(path):
    doc = ast.get_docstring(ast.parse(path.read_text()))
    assert doc and len(doc.split("\n\n")[0]) > 30, path.name


def test_every_module_imports_alone_so_no_import_runs_in_a_circle():
    names = [f"baselines.{p.stem}" for p in MODULES if p.stem != "__init__"]
    script = (
        "import importlib, sys\n"
        f"for name in {names!r}:\n"
        "    for m in [m for m in sys.modules if m == 'baselines' or m.startswith('baselines.')]:\n"
        "        del sys.modules[m]\n"
        "    importlib.import_module(name)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


@pytest.mark.parametrize(
    ("value", "kwargs", "word"),
    [
        (True, {}, "a number"),
        ("1", {}, "a number"),
        (math.nan, {"infinite": True}, "a number"),
        (math.inf, {}, "finite"),
        (0.0, {"low": 0.0, "above": True}, "> 0"),
        (-1, {"low": 0.0}, ">= 0"),
        (1.5, {"high": 1.0}, "<= 1"),
        (2.0, {"integer": True}, "an integer"),
    ],
)
def test_check_number_refuses_naming_the_setting(value, kwargs, word):
    with pytest.raises(ValueError, match=f"gain must be {word}"):
        check_number(value, "gain", **kwargs)


def test_check_number_takes_what_is_in_range():
    check_number(np.float32(0.5), "gain", low=0.0, high=1.0)
    check_number(math.inf, "gain", low=0.0, infinite=True)
    check_number(np.int64(3), "steps", low=2, integer=True)


@dataclass(frozen=True)
class _Settings:
    rate: float = 1.0
    pair: tuple[float, float] = (0.0, 1.0)
    on: bool = True
    limit: float | None = None


def test_check_fields_checks_every_field_by_kind():
    check_fields(_Settings(), {"rate": (0.0, None, True)}, flags=("on",), optional=("limit",))
    for bad, word in ((_Settings(rate=0.0), "_Settings.rate"), (_Settings(pair=(0.0, math.nan)), "_Settings.pair"),
                      (_Settings(on=1), "_Settings.on"), (_Settings(limit=math.inf), "_Settings.limit")):  # fmt: skip
        with pytest.raises(ValueError, match=word):
            check_fields(bad, {"rate": (0.0, None, True)}, flags=("on",), optional=("limit",))
