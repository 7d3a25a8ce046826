"""Copy a trained run (``train`` or ``compare`` output) into ``pretrained/<algo>/<env>_<n>/`` in the rl-zoo
layout (``<env>.zip``, ``<env>/config.yml``), without training buffers, and check it is at most 1 MB.

    python examples/ship_pretrained.py results/compare/logs/tree-q/HumanoidWalk-v1_1 --exp-id 1

What is left out: PartitionTreeQ's per-leaf example buffers (what it splits on while it learns: the leaves,
tests and Q-values stay, so it acts the same; further training refills them), and any replay buffer (SB3
keeps DQN's out of the zip already). NNDelayedQ's imitation examples are never saved.
"""

from __future__ import annotations

import argparse
import pathlib
import shutil

import yaml

from humanoid_walk_cli.algos import get_algo
from tree_agents.partition_tree.buffers import ExampleBuffers

MAX_BYTES = 1_000_000


def strip_buffers(model) -> None:
    """Drop a PartitionTreeQ's example buffers in place (others have none in their zip).

    :param model: a loaded model
    """
    table = getattr(model, "table", None)
    if table is None or not hasattr(table, "buffers"):
        return
    table.buffers = ExampleBuffers(table.buffers.n_features, table.buffers.buffer_size, capacity=1)
    if getattr(table, "returns", None) is not None:
        table.returns = ExampleBuffers(table.returns.n_features, table.returns.buffer_size, capacity=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="the run folder <log_folder>/<algo>/<env>_<id>")
    parser.add_argument("--out", default="pretrained")
    parser.add_argument("--exp-id", type=int, default=1)
    args = parser.parse_args()
    run = pathlib.Path(args.run)
    algo, env_id = run.parent.name, run.name.rpartition("_")[0]
    config = yaml.safe_load((run / env_id / "config.yml").read_text())
    if config["algo"] != algo or config["env_id"] != env_id:
        raise SystemExit(f"{run}: its config.yml is for {config['algo']} on {config['env_id']}")
    spec = get_algo(algo)
    if spec.algo_class is None:
        raise SystemExit(f"{algo} is a fixed policy: nothing to ship")
    module_name, _, class_name = spec.algo_class.rpartition(".")
    cls = getattr(__import__(module_name, fromlist=[class_name]), class_name)
    model = cls.load(str(run / f"{env_id}.zip"), device="cpu")
    strip_buffers(model)
    target = pathlib.Path(args.out) / algo / f"{env_id}_{args.exp_id}"
    (target / env_id).mkdir(parents=True, exist_ok=True)
    model.save(str(target / f"{env_id}.zip"))
    shutil.copyfile(run / env_id / "config.yml", target / env_id / "config.yml")
    size = (target / f"{env_id}.zip").stat().st_size
    if size > MAX_BYTES:
        raise SystemExit(f"{target}: {size} bytes, more than {MAX_BYTES}")
    print(f"{target}: {size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
