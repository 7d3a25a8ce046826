"""A GIF (and its middle frame as a PNG) of a shipped walker, headless: every ``--every``-th control step of one
episode, rendered by PyBullet's TinyRenderer.

    python examples/walker_gif.py --algo tree-q --env HumanoidWalk-v1 -f pretrained --out docs/walker_unaided.gif
"""

from __future__ import annotations

import argparse
import pathlib
from typing import Any

import gymnasium as gym
import imageio.v2 as imageio
import numpy as np

from humanoid_walk_cli.algos import get_algo
from humanoid_walk_cli.enjoy import find_run, load_agent, read_config
from humanoid_walk_cli.envs import make_env


class FrameGrabber(gym.Wrapper):
    """Keeps a rendered frame of every ``every``-th control step (it sits right on the env, under the
    action wrappers, so a learner's decision of 10 control steps gives 10 steps here)."""

    def __init__(self, env: gym.Env, every: int) -> None:
        super().__init__(env)
        self.every = every
        self.frames: list[np.ndarray] = []
        self._steps = 0

    def step(self, action: Any):
        out = self.env.step(action)
        self._steps += 1
        if self._steps % self.every == 0:
            self.frames.append(self.env.render())
        return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algo", required=True)
    parser.add_argument("--env", default="HumanoidWalk-v1")
    parser.add_argument("-f", "--folder", default="pretrained")
    parser.add_argument("--exp-id", type=int, default=0)
    parser.add_argument("--seconds", type=float, default=8.0, help="simulated seconds to record")
    parser.add_argument("--every", type=int, default=4, help="control steps per frame (60 / 4 = 15 fps)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="docs/walker_unaided.gif")
    args = parser.parse_args()

    spec = get_algo(args.algo)
    run_dir = find_run(args.folder, args.algo, args.env, args.exp_id)
    config = read_config(run_dir, args.env)
    grabber: list[FrameGrabber] = []

    def grab(env: gym.Env) -> gym.Env:
        grabber.append(FrameGrabber(env, args.every))
        return grabber[0]

    env = make_env(args.env, config.get("env_kwargs", {}), config.get("env_wrapper"), render_mode="rgb_array",
                   inner_wrapper=grab)  # fmt: skip
    agent = load_agent(spec, run_dir, args.env, config, env)
    obs, _ = env.reset(seed=args.seed)
    state, start = None, np.ones(1, dtype=bool)
    dt = float(env.get_wrapper_attr("dt"))
    steps = 0
    while steps * dt < args.seconds:
        action, state = agent.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        steps += int(info.get("control_steps", 1))
        if terminated or truncated:
            break
    frames = grabber[0].frames
    out = pathlib.Path(args.out)
    imageio.mimsave(out, frames, duration=args.every * dt, loop=0)
    imageio.imwrite(out.with_suffix(".png"), frames[len(frames) // 2])
    end = "fell" if terminated else "still up"
    print(f"{len(frames)} frames, {info['x_position']:.2f} m in {steps * dt:.1f} s ({end}): {out}")
    env.close()


if __name__ == "__main__":
    main()
