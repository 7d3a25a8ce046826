"""Copy a trained run (``train``, ``compare`` or ``examples/residual_learning_curve.py`` output) into
``pretrained/<algo>/<env>_<n>/`` in the rl-zoo layout (``<env>.zip``, ``<env>/config.yml`` and, for a run
trained with ``normalize``, ``<env>/vecnormalize.pkl``), without training buffers, and check it is at most 1 MB.

    python examples/ship_pretrained.py results/compare/logs/tree-q/HumanoidWalk-v1_1 --exp-id 1
    python examples/ship_pretrained.py /work/runs/out/ppo/HumanoidWalk-v1_1 --best --exp-id 1

``--best`` ships ``best_model.zip`` (the model an evaluation kept) with its statistics ``best_vecnormalize.pkl``
instead of the last model. ``shipped.yml`` says where it came from; a ``curve.csv`` of the run is copied beside it.

What is left out: PartitionTreeQ's per-leaf example buffers (what it splits on while it learns: the leaves,
tests and Q-values stay, so it acts the same; further training refills them), and any replay buffer (SB3
keeps DQN's out of the zip already). NNDelayedQ's imitation examples are never saved.
"""

from __future__ import annotations

import argparse
import csv
import pathlib
import shutil
from typing import Any

import yaml

from humanoid_walk_cli.algos import get_algo
from humanoid_walk_cli.enjoy import model_files
from humanoid_walk_cli.normalize import stats_path, used_normalize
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


def best_row(curve: pathlib.Path) -> dict[str, Any] | None:
    """The evaluation ``best_model.zip`` was kept at: the farthest mean distance among the rows whose episodes
    all ran full (``examples/residual_learning_curve.py``'s rule), or None if none did after step 0.

    :param curve: a ``curve.csv`` (steps, mean_distance, full_episodes, distances, ...)
    """
    with curve.open() as stream:
        rows = [r for r in csv.DictReader(stream) if int(r["steps"]) > 0]
    full = [r for r in rows if int(r["full_episodes"]) == len(r["distances"].split())]
    if not full:
        return None
    row = max(full, key=lambda r: float(r["mean_distance"]))
    return {"steps": int(row["steps"]), "mean_distance": float(row["mean_distance"]), "distances": row["distances"]}


def ship(run: pathlib.Path, out: pathlib.Path, exp_id: int, best: bool = False) -> pathlib.Path:
    """Copy ``run`` into ``<out>/<algo>/<env>_<exp_id>/``.

    :param run: the run folder ``<log_folder>/<algo>/<env>_<id>``
    :param out: the folder of shipped runs (``pretrained``)
    :param exp_id: the shipped run's number
    :param best: ship ``best_model.zip`` and ``best_vecnormalize.pkl`` instead of the last model
    :return: the shipped folder
    :raises SystemExit: a run that is not one, a fixed policy, missing files, or a model over 1 MB
    """
    algo, env_id = run.parent.name, run.name.rpartition("_")[0]
    config = yaml.safe_load((run / env_id / "config.yml").read_text())
    if config["algo"] != algo or config["env_id"] != env_id:
        raise SystemExit(f"{run}: its config.yml is for {config['algo']} on {config['env_id']}")
    spec = get_algo(algo)
    if spec.algo_class is None:
        raise SystemExit(f"{algo} is a fixed policy: nothing to ship")
    model_file, stats_file = model_files(run, env_id, best)
    if not model_file.exists():
        raise SystemExit(f"{run}: no {model_file.name}")
    if used_normalize(config) and not stats_file.exists():
        raise SystemExit(f"{run}: trained with normalize but has no statistics {stats_file}")
    module_name, _, class_name = spec.algo_class.rpartition(".")
    cls = getattr(__import__(module_name, fromlist=[class_name]), class_name)
    model = cls.load(str(model_file), device="cpu", **dict(spec.load_kwargs))
    strip_buffers(model)
    target = out / algo / f"{env_id}_{exp_id}"
    (target / env_id).mkdir(parents=True, exist_ok=True)
    model.save(str(target / f"{env_id}.zip"))
    shutil.copyfile(run / env_id / "config.yml", target / env_id / "config.yml")
    if used_normalize(config):
        # The statistics the shipped model was trained (or kept) with, where enjoy reads them.
        shutil.copyfile(stats_file, stats_path(target, env_id))
    if (run / "curve.csv").exists():
        shutil.copyfile(run / "curve.csv", target / "curve.csv")
    origin = {
        "source": str(run),
        "model": model_file.name,
        "statistics": stats_file.name if used_normalize(config) else None,
    }
    if best and (run / "curve.csv").exists():
        origin["kept_at"] = best_row(run / "curve.csv")
    (target / "shipped.yml").write_text(yaml.safe_dump(origin, sort_keys=False))
    size = (target / f"{env_id}.zip").stat().st_size
    if size > MAX_BYTES:
        raise SystemExit(f"{target}: {size} bytes, more than {MAX_BYTES}")
    return target


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="the run folder <log_folder>/<algo>/<env>_<id>")
    parser.add_argument("--out", default="pretrained")
    parser.add_argument("--exp-id", type=int, default=1)
    parser.add_argument("--best", action="store_true", help="ship best_model.zip with best_vecnormalize.pkl")
    args = parser.parse_args()
    target = ship(pathlib.Path(args.run), pathlib.Path(args.out), args.exp_id, args.best)
    print(f"{target}: {(target / (target.name.rpartition('_')[0] + '.zip')).stat().st_size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
