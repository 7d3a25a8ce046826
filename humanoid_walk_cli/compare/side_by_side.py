"""The demo's clip: several saved agents walking from the same reset seed, filmed headless (PyBullet DIRECT,
the env's ``rgb_array`` TinyRenderer frames), one panel each with its name on it, side by side in one GIF.

Each agent is played as ``enjoy`` plays it (its run's env arguments and wrappers, its VecNormalize statistics,
greedy), for the clip's first seconds only: the comparison's table has the full episodes. An agent that falls
stays on its last frame, marked ``fell``, while the others walk on.
"""

from __future__ import annotations

import pathlib
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: Control steps between frames (60 Hz / 6 = 10 frames per second), the clip's length, one panel's width.
EVERY = 6
SECONDS = 6.0
PANEL_WIDTH = 180
#: The size each frame is rendered at, before the crop: the env's default.
RENDER_SIZE = (320, 240)


@dataclass(frozen=True)
class Panel:
    """One agent of the clip.

    :param label: the name written on its panel (``"teacher: BalancedGait"``)
    :param folder: the log folder its run is in (``results/demo/logs``, ``pretrained``)
    :param algo: the algo name
    :param exp_id: the run number, 0 for the latest
    """

    label: str
    folder: str
    algo: str
    exp_id: int = 0


@dataclass(frozen=True)
class Filmed:
    """What one panel showed.

    :param label: its label
    :param distance: forward distance of the torso in the clip, m
    :param steps: control steps it walked in the clip
    :param fell: True if it fell within the clip
    :param seconds: simulated seconds of the clip
    """

    label: str
    distance: float
    steps: int
    fell: bool
    seconds: float

    def describe(self) -> str:
        """One line: ``label: 8.3 m in 8.0 s, no fall``."""
        end = f"fell at {self.steps} control steps" if self.fell else "no fall"
        return f"{self.label}: {self.distance:.1f} m in {self.seconds:.1f} s, {end}"


def film(
    panels: Sequence[Panel],
    env_id: str,
    path: str | pathlib.Path,
    seed: int = 0,
    seconds: float = SECONDS,
    every: int = EVERY,
    width: int = PANEL_WIDTH,
) -> list[Filmed]:
    """Play every panel's agent from reset seed ``seed`` for ``seconds`` and write the GIF.

    :param panels: the agents, left to right
    :param env_id: the env id they walk on
    :param path: the GIF to write
    :param seed: the reset seed of every panel's episode
    :param seconds: simulated seconds of the clip, > 0
    :param every: control steps between frames, >= 1
    :param width: one panel's width in pixels, >= 32
    :return: what each panel showed, in ``panels``' order
    :raises ValueError: no panel, or a bad ``seconds``, ``every`` or ``width``
    """
    if not panels:
        raise ValueError("panels must name at least one agent, got none")
    if not seconds > 0:
        raise ValueError(f"seconds must be > 0, got {seconds}")
    if every < 1:
        raise ValueError(f"every must be >= 1 control step, got {every}")
    if width < 32:
        raise ValueError(f"width must be >= 32 pixels, got {width}")
    clips, filmed, dt = [], [], 0.0
    for panel in panels:
        frames, shown, dt = _play(panel, env_id, seed, seconds, every)
        clips.append([_panel_image(f, panel.label, width) for f in frames])
        filmed.append(shown)
    n = max(len(c) for c in clips)
    for clip in clips:
        if len(clip) < n:  # it fell: its last frame stays, marked, while the others walk on
            clip += [_mark_fell(clip[-1])] * (n - len(clip))
    frames = [np.concatenate([c[k] for c in clips], axis=1) for k in range(n)]
    write_frames(frames, pathlib.Path(path), every * dt)
    return filmed


def _play(
    panel: Panel, env_id: str, seed: int, seconds: float, every: int
) -> tuple[list[np.ndarray], Filmed, float]:
    """The panel's frames (one at the reset, then every ``every`` control steps up to ``seconds`` or a fall),
    what it showed, and the env's control step in seconds."""
    from humanoid_walk_cli.algos import get_algo
    from humanoid_walk_cli.enjoy import find_run, load_agent, normalized, read_config
    from humanoid_walk_cli.envs import make_env

    spec = get_algo(panel.algo)
    run_dir = find_run(panel.folder, panel.algo, env_id, panel.exp_id)
    config = read_config(run_dir, env_id)
    env = make_env(
        env_id, {**(config.get("env_kwargs") or {}), "render_size": RENDER_SIZE}, config.get("env_wrapper"), None,
        render_mode="rgb_array",
    )  # fmt: skip
    try:
        if spec.learner:
            env = normalized(env, run_dir, env_id, config)
        agent = load_agent(spec, run_dir, env_id, config, env)
        base = env.unwrapped
        steps_max = max(1, round(seconds / base.dt))
        obs, info = env.reset(seed=seed)
        x0 = float(info["x_position"])
        frames, state, start, fell, steps = [base.render()], None, np.ones(1, dtype=bool), False, 0
        while steps < steps_max:
            action, state = agent.predict(obs, state=state, episode_start=start, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            start = np.zeros(1, dtype=bool)
            steps += 1
            if terminated or truncated:
                fell = bool(terminated)
                frames.append(base.render())  # the fallen body (a reset would already have moved it)
                break
            if steps % every == 0:
                frames.append(base.render())
        x = float(info["x_position"])  # a plain env does not reset itself: this is where the torso ended
    finally:
        env.close()
    return frames, Filmed(panel.label, x - x0, steps, fell, steps_max * base.dt), float(base.dt)


def _panel_image(frame: np.ndarray, label: str, width: int) -> np.ndarray:
    """The frame cropped to the body (``gif.GIF_CROP``), resized to ``width`` and labelled at its top."""
    from PIL import Image, ImageDraw

    from humanoid_walk_cli.gif import GIF_CROP

    image = Image.fromarray(np.asarray(frame, dtype=np.uint8))
    w, h = image.size
    image = image.crop((round(GIF_CROP[0] * w), round(GIF_CROP[1] * h), round(GIF_CROP[2] * w), round(GIF_CROP[3] * h)))
    image = image.resize((width, round(image.height * width / image.width)), Image.Resampling.LANCZOS)
    draw = ImageDraw.Draw(image)
    for k, line in enumerate(label.split("\n")):
        draw.text((3, 2 + 11 * k), line, fill=(0, 0, 0))
    draw.line([(width - 1, 0), (width - 1, image.height)], fill=(255, 255, 255))  # a seam between the panels
    return np.asarray(image)


def _mark_fell(panel: np.ndarray) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(panel)
    ImageDraw.Draw(image).text((3, image.height - 14), "fell", fill=(200, 0, 0))
    return np.asarray(image)


def write_frames(frames: Sequence[np.ndarray], path: pathlib.Path, frame_seconds: float) -> pathlib.Path:
    """Write RGB frames as a looping GIF on one shared 32-colour palette (small enough to commit).

    :param frames: RGB arrays (height, width, 3), all of one size
    :param path: the GIF to write
    :param frame_seconds: seconds each frame shows
    :return: ``path``
    """
    from PIL import Image

    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames]
    palette = images[len(images) // 2].quantize(colors=32)
    quantized = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    path.parent.mkdir(parents=True, exist_ok=True)
    quantized[0].save(
        path, save_all=True, append_images=quantized[1:], duration=round(1000 * frame_seconds), loop=0, optimize=True
    )
    return path
