"""The headline figures on the held-out reset seeds: each walker, greedy, one 1,000-control-step episode (16.7 s)
per seed of ``humanoid_walk_env.seeds.HELD_OUT_SEEDS``, no aid; per walker the IQM of the distance and the speed
with its interval (the seeds' range below 5 seeds, a 95% stratified bootstrap interval from 5), the full
episodes, the falls and the gait lab's words (walk, limp, run ...).

    python examples/held_out_figures.py --seeds 10 --out held_out.jsonl          # every walker below
    python examples/held_out_figures.py --seeds 50 --walkers balanced-gait ppo-v1_2
    python examples/held_out_figures.py --summary held_out.jsonl                 # the table again, no new runs

Walkers are loaded as ``humanoid-walk robustness`` and ``ladder`` load them (``ladder.command.agent_source``):
BalancedGait from its YAML entry with the settings given here, the learners from ``pretrained/``. Each episode
is ``humanoid-walk enjoy``'s loop (``enjoy._episode``), one JSON line each, so a long run can be read as it goes.
"""

from __future__ import annotations

import argparse
import collections
import json
import pathlib

import numpy as np

#: name -> (algo, env id, folder, run number, a fixed policy's settings)
WALKERS = {
    "balanced-gait": ("balanced-gait", "HumanoidWalk-v1", "logs", 0, {}),
    "balanced-gait-told": ("balanced-gait", "HumanoidWalk-v1", "logs", 0, {"gains": "default"}),
    "balanced-gait-slippery": ("balanced-gait", "HumanoidWalkSlippery-v1", "logs", 0, {}),
    "balanced-gait-slippery-told": ("balanced-gait", "HumanoidWalkSlippery-v1", "logs", 0, {"gains": "slippery"}),
    "balanced-gait-human-stride": (
        "balanced-gait",
        "HumanoidWalk-v1",
        "logs",
        0,
        {"gains": "human_stride", "target_speed": 1.4},
    ),
    "ppo-v1_2": ("ppo", "HumanoidWalk-v1", "pretrained", 2, {}),
    "ppo-v1_1": ("ppo", "HumanoidWalk-v1", "pretrained", 1, {}),
    "ppo-slippery-v1_1": ("ppo", "HumanoidWalkSlippery-v1", "pretrained", 1, {}),
    "tree-q-v1_1": ("tree-q", "HumanoidWalk-v1", "pretrained", 1, {}),
    "dqn-v1_1": ("dqn", "HumanoidWalk-v1", "pretrained", 1, {}),
    "nn-delayed-q-v1_1": ("nn-delayed-q", "HumanoidWalk-v1", "pretrained", 1, {}),
}


def measure(names: list[str], n: int, out: pathlib.Path, folder: pathlib.Path) -> None:
    """Append one JSON line per episode to ``out``."""
    from humanoid_walk_cli.enjoy import _episode
    from humanoid_walk_cli.envs import make_env
    from humanoid_walk_cli.ladder.command import agent_source
    from humanoid_walk_env.seeds import held_out_seeds

    with out.open("a") as stream:
        for name in names:
            algo, env_id, where, exp_id, settings = WALKERS[name]
            where = str(folder) if where == "pretrained" else where
            source = agent_source(algo, env_id, where, exp_id, {}, 0, False, settings or None)
            env = source.play_env(make_env(env_id, source.env_kwargs, source.env_wrapper))
            try:
                agent = source.build(env)
                for seed in held_out_seeds(n):
                    r = _episode(agent, env, True, seed)
                    row = {"walker": name, "env": env_id, "seed": seed, "distance": r.distance, "length": r.length,
                           "fell": r.fell, "gait": None if r.gait is None else r.gait.as_dict()}  # fmt: skip
                    stream.write(json.dumps(row) + "\n")
                    stream.flush()
            finally:
                env.close()


def summary(path: pathlib.Path) -> str:
    """The table of a measurement file (one row per walker; a seed measured twice counts once)."""
    from humanoid_walk_cli.stats import format_interval, interval_kind, seed_interval

    runs: dict[str, dict[int, dict]] = collections.defaultdict(dict)
    for line in path.read_text().splitlines():
        r = json.loads(line)
        runs[r["walker"]].setdefault(r["seed"], r)
    lines = [
        "| walker (no aid) | env | seeds | distance (m) | m/s | full episodes | gait words |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, by_seed in runs.items():
        rs = list(by_seed.values())
        kind = interval_kind(len(rs))
        distance = [r["distance"] for r in rs]
        speed = [r["distance"] / (r["length"] / 60.0) for r in rs]
        words = collections.Counter((r["gait"] or {}).get("gait", "n/a") for r in rs)
        seeds = f"{min(by_seed)}-{max(by_seed)}"
        d = format_interval(*map(float, seed_interval(distance)), kind, 1)
        v = format_interval(*map(float, seed_interval(speed)), kind, 2)
        full = sum(r["length"] == 1000 for r in rs)
        gait = ", ".join(f"{w} {k}" for w, k in words.most_common())
        lines.append(f"| {name} | {rs[0]['env']} | {seeds} | {d} | {v} | {full}/{len(rs)} | {gait} |")
    si = {name: np.median([abs((r["gait"] or {}).get("gait_step_length_si") or 0.0) for r in v.values()])
          for name, v in runs.items()}  # fmt: skip
    lines.append("")
    lines.append("Median step-length symmetry index: " + ", ".join(f"{k} {v:.0f}%" for k, v in si.items()))
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="the first N held-out seeds (default 10)")
    parser.add_argument("--walkers", nargs="+", default=list(WALKERS), choices=list(WALKERS))
    parser.add_argument("--out", default="held_out.jsonl", help="JSON lines, appended to")
    parser.add_argument("--pretrained", default=str(pathlib.Path(__file__).parents[1] / "pretrained"))
    parser.add_argument("--summary", default=None, metavar="FILE", help="print the table of FILE and stop")
    args = parser.parse_args()
    if args.summary is None:
        measure(args.walkers, args.seeds, pathlib.Path(args.out), pathlib.Path(args.pretrained))
    print(summary(pathlib.Path(args.summary or args.out)))


if __name__ == "__main__":
    main()
