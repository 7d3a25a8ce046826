"""Saving and loading model files so that a damaged file says so in one line and a save never destroys one.

SB3's ``load`` on a truncated or foreign file raises from deep inside ``zipfile``, ``torch`` or ``pickle`` (a
traceback of dozens of lines that never names the file); :func:`load_model` raises :class:`ModelFileError` naming
the file and what is wrong. SB3's ``save`` writes in place, so a save cut short (Ctrl-C, a full disk, a crash)
leaves half a zip where the last good model was; :func:`atomic_save` writes beside it and renames, which on one
file system either happens whole or not at all.
"""

from __future__ import annotations

import os
import pathlib
import zipfile
from typing import Any


class ModelFileError(ValueError):
    """A model or statistics file that cannot be read: its message names the file and the problem."""


def _reason(path: pathlib.Path, error: BaseException) -> str:
    if path.suffix == ".zip" and path.is_file() and not zipfile.is_zipfile(path):
        return f"not a zip file ({path.stat().st_size} bytes): damaged, truncated or not a saved model"
    text = str(error).splitlines()[0] if str(error) else ""
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def load_model(cls: Any, path: str | os.PathLike[str], **kwargs: Any) -> Any:
    """``cls.load(path, **kwargs)``, with a damaged file reported in one line.

    :param cls: the algorithm class (SB3 ``BaseAlgorithm`` subclass)
    :param path: the model zip
    :param kwargs: passed on to ``cls.load`` (``env``, ``device``, ...)
    :raises FileNotFoundError: no such file
    :raises ModelFileError: the file is not a readable model of ``cls``, naming the file and what is wrong
    """
    p = pathlib.Path(path)
    if not p.is_file() and p.suffix != ".zip" and p.with_suffix(".zip").is_file():
        p = p.with_suffix(".zip")  # SB3's own rule: a path without the suffix means the .zip
    if not p.is_file():
        raise FileNotFoundError(f"no model file {p}")
    try:
        return cls.load(str(p), **kwargs)
    except ModelFileError:
        raise
    except (zipfile.BadZipFile, EOFError, KeyError, RuntimeError, OSError, ValueError, TypeError) as error:
        raise ModelFileError(f"{p}: cannot load a {cls.__name__}: {_reason(p, error)}") from error
    except Exception as error:  # unpickling a damaged file can raise almost anything
        raise ModelFileError(f"{p}: cannot load a {cls.__name__}: {_reason(p, error)}") from error


def atomic_save(obj: Any, path: str | os.PathLike[str]) -> pathlib.Path:
    """``obj.save`` to a temporary file in the same folder, then renamed over ``path``: an interrupted or
    failed save leaves the previous file whole (and no temporary file behind).

    :param obj: anything with ``save(path)`` (an SB3 model, a ``VecNormalize``)
    :param path: where the file goes (SB3 models: a ``.zip`` name)
    :return: the path written
    """
    target = pathlib.Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    # The same suffix, so SB3 adds none to the temporary name (it appends .zip to a name without it).
    temporary = target.with_name(f".{target.stem}.saving-{os.getpid()}{target.suffix}")
    try:
        obj.save(str(temporary))
        os.replace(temporary, target)
    finally:
        if temporary.exists():
            temporary.unlink()
    return target
