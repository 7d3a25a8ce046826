"""The old import paths of the SB3 pieces that moved to ``humanoid_walk_sb3`` (kept for a deprecation period).

The env package itself imports no SB3: only these shims do, when an old path is imported. Each shim is a
package (``assist_curriculum/__init__.py``), not a module file at the old path, so that git sees the moved
file as renamed and merges other branches' edits of the old path into the new one."""

from __future__ import annotations

import importlib
import warnings
from types import ModuleType


def moved(old: str, new: str) -> ModuleType:
    """Warn that ``old`` moved to ``new`` and return the new module.

    :param old: the old module or attribute path
    :param new: the module it lives in now
    """
    warnings.warn(f"{old} moved to {new}; import it from there", DeprecationWarning, stacklevel=3)
    return importlib.import_module(new)
