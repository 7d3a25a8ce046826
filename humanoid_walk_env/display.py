"""Whether PyBullet's GUI (``render_mode="human"``) can open here, checked before connecting.

On Linux PyBullet's GUI needs an X display. Without one its connect prints "cannot connect to X server" from C
and ends the process (or, with torch loaded, hangs): no Python exception a caller could catch. So the env looks
first and raises :class:`NoDisplayError`, a ``RuntimeError`` saying what to do instead.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys

#: What to do without a display, in every message.
ADVICE = (
    "use render_mode='rgb_array' (headless frames) or None, or run under a display (e.g. xvfb-run -a python ...); "
    "gymnasium's check_env(env) makes a render_mode='human' env unless given skip_render_check=True"
)


class NoDisplayError(RuntimeError):
    """``render_mode="human"`` was asked for where no display can be opened."""


def _x_display_opens(name: str) -> bool | None:
    """True or False when libX11 can tell whether the display opens; None when libX11 is not found."""
    path = ctypes.util.find_library("X11")
    if path is None:
        return None
    try:
        x11 = ctypes.CDLL(path)
    except OSError:
        return None
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(name.encode())
    if not handle:
        return False
    x11.XCloseDisplay(handle)
    return True


def check_gui_display(platform: str | None = None, environ: dict[str, str] | None = None) -> None:
    """Raise :class:`NoDisplayError` where PyBullet's GUI cannot open (Linux and other X11 systems; macOS and
    Windows open their own windows and are not checked).

    :param platform: ``sys.platform`` (for tests)
    :param environ: the environment variables (for tests; default ``os.environ``)
    """
    platform = sys.platform if platform is None else platform
    if platform.startswith(("darwin", "win32", "cygwin")):
        return
    env = os.environ if environ is None else environ
    name = env.get("DISPLAY", "")
    if not name:
        raise NoDisplayError(f"render_mode='human' opens PyBullet's GUI, which needs a display, and $DISPLAY is not "
                             f"set: {ADVICE}")  # fmt: skip
    if _x_display_opens(name) is False:
        raise NoDisplayError(f"render_mode='human' opens PyBullet's GUI, and the X display {name!r} cannot be "
                             f"opened: {ADVICE}")  # fmt: skip
