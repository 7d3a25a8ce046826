"""A short GIF of an episode, headless: the frames PyBullet's ``rgb_array`` renderer gives, every few
control steps, written with Pillow (matplotlib's own dependency: nothing new to install). Small
enough to commit beside a figure; ``enjoy --video walk.mp4`` films every control step instead."""

from __future__ import annotations

import pathlib
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np

#: Control steps between frames (60 Hz / 5 = 12 frames per second), the longest clip, and its width.
GIF_EVERY = 5
GIF_SECONDS = 4.0
GIF_WIDTH = 200
#: The part of the frame kept (left, top, right, bottom, as fractions): the camera follows the torso,
#: which stays in the middle, so the sky and the floor's far edges are cut.
GIF_CROP = (0.22, 0.22, 0.78, 0.98)


class GifRecorder(gym.Wrapper):
    """Keeps a frame every ``every`` control steps of the first episode, up to ``seconds`` of it, and
    writes them to ``path`` as a looping GIF on ``close()``. Put it right over the env (under the
    action wrappers), so that it sees every control step.

    :param env: an env with ``render_mode="rgb_array"``
    :param path: the GIF to write
    :param every: control steps between frames
    :param seconds: simulated seconds of the clip at most
    :param width: frame width in pixels (height in proportion)
    """

    def __init__(
        self,
        env: gym.Env,
        path: str | pathlib.Path,
        every: int = GIF_EVERY,
        seconds: float = GIF_SECONDS,
        width: int = GIF_WIDTH,
    ) -> None:
        super().__init__(env)
        if env.render_mode != "rgb_array":
            raise ValueError(f"env must have render_mode='rgb_array', got {env.render_mode!r}")
        if every < 1 or seconds <= 0 or width < 16:
            raise ValueError(f"every must be >= 1, seconds > 0 and width >= 16; got {every}, {seconds}, {width}")
        self.path = pathlib.Path(path)
        self.every, self.width = int(every), int(width)
        dt = float(env.unwrapped.dt)
        self.frame_seconds = self.every * dt
        self.max_frames = max(1, round(seconds / self.frame_seconds))
        self.frames: list[np.ndarray] = []
        self._episodes = 0
        self._steps = 0

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._episodes += 1
        self._steps = 0
        if self._episodes == 1:
            self.frames.append(self.env.render())
        return obs, info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        out = self.env.step(action)
        self._steps += 1
        if self._episodes == 1 and self._steps % self.every == 0 and len(self.frames) < self.max_frames:
            self.frames.append(self.env.render())
        return out

    def close(self) -> None:
        if self.frames:
            write_gif(self.frames, self.path, self.frame_seconds, self.width)
        super().close()


def write_gif(frames: list[np.ndarray], path: pathlib.Path, frame_seconds: float, width: int = GIF_WIDTH) -> None:
    """Write RGB frames as a looping GIF, cropped to ``GIF_CROP``, resized to ``width`` and on one shared
    32-colour palette.

    :param frames: RGB arrays (height, width, 3)
    :param path: the GIF to write
    :param frame_seconds: seconds each frame shows
    :param width: width in pixels
    """
    from PIL import Image

    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames]
    w, h = images[0].size
    box = (round(GIF_CROP[0] * w), round(GIF_CROP[1] * h), round(GIF_CROP[2] * w), round(GIF_CROP[3] * h))
    images = [im.crop(box) for im in images]
    height = round(images[0].height * width / images[0].width)
    images = [im.resize((width, height), Image.Resampling.LANCZOS) for im in images]
    palette = images[len(images) // 2].quantize(colors=32)
    quantized = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    path.parent.mkdir(parents=True, exist_ok=True)
    quantized[0].save(
        path, save_all=True, append_images=quantized[1:], duration=round(1000 * frame_seconds), loop=0, optimize=True
    )
