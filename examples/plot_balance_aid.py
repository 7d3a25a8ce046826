"""docs/balance_aid_ladder.png: distance per episode against the aid level for the agents of
docs/balance_aid.md, from the ``ladder.json`` files ``humanoid-walk ladder`` wrote.

    python examples/plot_balance_aid.py OUT.png NAME=ladder.json[:algo] [NAME=...]

Each argument names a line (e.g. ``"tree Q, curriculum"``) and the ladder file (and, when it holds
several agents, which one).
"""

from __future__ import annotations

import json
import pathlib
import sys

from humanoid_walk_cli.ladder import Ladder
from humanoid_walk_cli.ladder.report import plot_ladders


def main() -> None:
    out, specs = pathlib.Path(sys.argv[1]), sys.argv[2:]
    ladders, labels = [], {}
    for spec in specs:
        name, _, where = spec.partition("=")
        path, _, algo = where.partition(":")
        data = json.loads(pathlib.Path(path).read_text())
        chosen = next(d for d in data if not algo or d["algo"] == algo)
        ladder = Ladder.from_dict(chosen)
        ladder.algo = name  # one line per name, even for the same algo trained two ways
        ladders.append(ladder)
        labels[name] = name
    plot_ladders(ladders, out, labels, subtitle="HumanoidWalk-v0, 3 episodes per level (seeds 0-2), greedy")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
