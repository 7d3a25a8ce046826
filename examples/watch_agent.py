"""Watch a saved PartitionTreeQ walk: one greedy episode, recorded headless to an mp4 (PyBullet's
rgb_array renderer, no GUI), with its distance and velocity.

    .venv/bin/python examples/train_tree_q.py        # writes logs/tree_q_example.zip
    .venv/bin/python examples/watch_agent.py --model logs/tree_q_example.zip --video-folder videos

Any run of ``humanoid-walk train`` can be watched the same way with ``humanoid-walk enjoy --video``.
"""

from __future__ import annotations

import argparse
import pathlib

import gymnasium as gym
from gymnasium.wrappers import RecordVideo

import humanoid_walk_env  # registers the env ids (and gives ENV_IDS)
from humanoid_walk_env.wrappers import PostureActions
from tree_agents import PartitionTreeQ


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", default="logs/tree_q_example.zip")
    parser.add_argument("--env", default="HumanoidWalk-v0", choices=humanoid_walk_env.ENV_IDS)
    parser.add_argument("--video-folder", default="videos", help="the mp4 goes here as tree-q-episode-0.mp4")
    args = parser.parse_args()

    env = gym.make(args.env, balance_assist=True, render_mode="rgb_array")
    # The recorder sits under the action wrapper so that it films every control step, not every decision.
    env = RecordVideo(env, args.video_folder, name_prefix="tree-q", episode_trigger=lambda k: k == 0)
    env = PostureActions(env, decision_interval=5)
    model = PartitionTreeQ.load(args.model, env=env)

    obs, info = env.reset(seed=0)
    start_x, steps, done = info["x_position"], 0, False
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        steps += info["control_steps"]
        done = terminated or truncated
    env.close()  # writes the video
    distance = info["x_position"] - start_x
    seconds = steps * env.unwrapped.dt
    print(f"{distance:.2f} m in {seconds:.1f} s ({distance / seconds:.2f} m/s), {'fell' if terminated else 'upright'}")
    print(f"video: {pathlib.Path(args.video_folder) / 'tree-q-episode-0.mp4'}")


if __name__ == "__main__":
    main()
