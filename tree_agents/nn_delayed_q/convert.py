"""Re-save an NNDelayedQ zip of the old format (its spaces were its training wrapper's: the decisions and the
wrapped observation) in the current one (the plain env's observation and joint action; the decisions and the
nets' view kept as ``decision_space`` and ``view_space``). The nets, the Q-table and the history are unchanged.

    python -m tree_agents.nn_delayed_q.convert OLD.zip NEW.zip --env HumanoidWalk-v1 \\
        --env-kwargs-from pretrained/nn-delayed-q/HumanoidWalk-v1_1/HumanoidWalk-v1/config.yml --teacher balanced
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
from stable_baselines3.common.save_util import load_from_zip_file, save_to_zip_file


def convert(old: str, new: str, env: gym.Env, teacher_name: str | None, decision_interval: int) -> dict[str, Any]:
    """Write ``new`` from ``old``.

    :param old: the old zip
    :param new: the new zip's path
    :param env: the plain env the model acts on (its spaces become the model's)
    :param teacher_name: ``"balanced"`` / ``"hand-coded"`` (a command action set), None (the paper's)
    :param decision_interval: control steps per decision of the old wrapper
    :return: the new data
    """
    data, params, variables = load_from_zip_file(old, device="cpu")
    assert data is not None
    if "decision_space" in data:
        raise ValueError(f"old: {old} is already in the current format")
    commanded = data.get("commands") is not None
    data["view_space"] = data["observation_space"]
    data["decision_space"] = data["action_space"]
    data["observation_space"] = env.observation_space
    data["action_space"] = env.action_space
    data["action_set"] = "commands" if commanded else "scales"
    data["teacher_name"] = teacher_name if commanded else None
    data.setdefault("controller_kwargs", None)
    data["decision_interval"] = int(decision_interval)
    if not commanded:
        base = env.unwrapped
        data["joint_lower"], data["joint_upper"] = base.joint_lower, base.joint_upper
    data.setdefault("imitation", "plain")
    save_to_zip_file(new, data=data, params=params, pytorch_variables=variables)
    return data


def _config(path: str) -> Mapping[str, Any]:
    import yaml

    with open(path) as stream:
        return yaml.safe_load(stream)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--env", required=True)
    parser.add_argument("--env-kwargs-from", default=None, help="a config.yml whose env_kwargs to build the env with")
    parser.add_argument("--teacher", default=None, choices=("balanced", "hand-coded"))
    parser.add_argument("--decision-interval", type=int, default=None)
    args = parser.parse_args()
    import humanoid_walk_env  # noqa: F401  (registers the ids)

    config = _config(args.env_kwargs_from) if args.env_kwargs_from else {}
    interval = args.decision_interval
    if interval is None:
        wrappers = config.get("env_wrapper") or [{}]
        interval = (
            next(iter(wrappers[0].values()), {}).get("decision_interval", 1) if isinstance(wrappers[0], dict) else 1
        )
    env = gym.make(args.env, **dict(config.get("env_kwargs", {})))
    convert(args.old, args.new, env, args.teacher, int(interval))
    env.close()


if __name__ == "__main__":
    main()
