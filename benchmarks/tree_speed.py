"""How fast the partition tree and PartitionTreeQ are.

1. Split search time against the number of examples: the sorted-prefix-sum search (n log n)
   beside the brute-force recount (n^2), on 48 dimensions (the humanoid's observation).
2. ``apply`` time against the tree's depth, for one observation (the per-step case) and a batch.
3. Training decisions per second on HumanoidWalk-v0 (aid on) + PostureActions: the env alone
   (random actions), SB3's DQN at its dqn.yml settings (one env), and PartitionTreeQ with 1, 2 and
   4 envs (SubprocVecEnv beyond one), each as a ratio to DQN; then the agent's own cost per
   decision apart from the env's.

    python benchmarks/tree_speed.py            # all three
    python benchmarks/tree_speed.py --skip-env # 1 and 2 only (no PyBullet)
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable

import numpy as np

from tree_agents.partition_tree import PartitionTree, best_split, brute_force_split


def best_time(fn: Callable[[], object], repeat: int = 5, min_seconds: float = 0.05) -> float:
    """The best per-call time over ``repeat`` rounds of enough calls to last ``min_seconds``."""
    calls, elapsed = 1, 0.0
    while True:
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        elapsed = time.perf_counter() - t
        if elapsed >= min_seconds:
            break
        calls *= 2
    best = elapsed / calls
    for _ in range(repeat - 1):
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t) / calls)
    return best


def bench_split(n_features: int = 48) -> None:
    print(f"\n1. split search, {n_features} dimensions (ms per search)")
    print(f"{'examples':>9} {'prefix sums':>12} {'brute force':>12} {'speed-up':>9} {'fast / (n log n)':>17}")
    rng = np.random.default_rng(0)
    for n in (20, 40, 80, 160, 320, 640, 1280):
        X = rng.normal(size=(n, n_features))
        y = X[:, 3] * 2 + rng.normal(size=n)
        fast = best_time(lambda X=X, y=y: best_split(X, y))
        slow = best_time(lambda X=X, y=y: brute_force_split(X, y), repeat=1) if n <= 320 else float("nan")
        ratio = "" if np.isnan(slow) else f"{slow / fast:8.0f}x"
        slow_txt = "(skipped)" if np.isnan(slow) else f"{slow * 1e3:12.2f}"
        print(f"{n:>9} {fast * 1e3:>12.3f} {slow_txt:>12} {ratio:>9} {fast / (n * np.log2(n)) * 1e9:>14.1f} ns")


def balanced_tree(depth: int, n_features: int, rng: np.random.Generator) -> PartitionTree:
    tree = PartitionTree(n_features)
    for _ in range(depth):
        for leaf in range(tree.n_leaves):
            tree.split(leaf, int(rng.integers(n_features)), float(rng.normal()))
    return tree


def bench_apply(n_features: int = 48) -> None:
    print(f"\n2. apply, balanced trees, {n_features} dimensions")
    print(f"{'depth':>6} {'leaves':>7} {'1 obs (us)':>11} {'1000 obs (us)':>14} {'per obs (ns)':>13}")
    rng = np.random.default_rng(1)
    for depth in (0, 2, 4, 6, 8, 10, 12):
        tree = balanced_tree(depth, n_features, rng)
        one = rng.normal(size=(1, n_features))
        batch = rng.normal(size=(1000, n_features))
        t1 = best_time(lambda t=tree, o=one: t.apply(o))
        tb = best_time(lambda t=tree, b=batch: t.apply(b))
        print(f"{depth:>6} {tree.n_leaves:>7} {t1 * 1e6:>11.1f} {tb * 1e6:>14.0f} {tb / 1000 * 1e9:>13.0f}")


def bench_training(decisions: int, n_envs_list: tuple[int, ...] = (1, 2, 4)) -> None:
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from baselines import sb3
    from tree_agents import PartitionTreeQ
    from tree_agents.tree_q.hyperparams import tree_q_hyperparams

    print(
        f"\n3. training on HumanoidWalk-v0 (balance aid on, kp 1500) + PostureActions (decision_interval=5), "
        f"{decisions} decisions per run; episodes end at the env's limit or a fall"
    )
    env = make_posture_env()
    env.reset(seed=0)
    t = time.perf_counter()
    for _ in range(decisions):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    env_time = (time.perf_counter() - t) / decisions
    env.close()
    rows: list[tuple[str, float]] = [("env alone (1 env, random actions)", env_time)]

    # DQN as its YAML entry (baselines/hyperparams/dqn.yml) trains it: one env, the same actions.
    dqn = sb3.build_model("dqn", "HumanoidWalk-v0", env=DummyVecEnv([make_posture_env]), seed=0)
    t = time.perf_counter()
    dqn.learn(decisions)
    dqn_time = (time.perf_counter() - t) / decisions
    rows.append(("SB3 DQN (dqn.yml, 1 env)", dqn_time))

    tree_kwargs = tree_q_hyperparams("HumanoidWalk-v0")
    leaves = {}
    for n_envs in n_envs_list:
        # Several envs step in worker processes at once: the env, not the agent, is the cost.
        venv = DummyVecEnv([make_posture_env]) if n_envs == 1 else SubprocVecEnv([make_posture_env] * n_envs)
        tree_q = PartitionTreeQ("TreeQPolicy", venv, seed=0, **tree_kwargs)
        t = time.perf_counter()
        tree_q.learn(decisions)
        per = (time.perf_counter() - t) / decisions
        rows.append((f"PartitionTreeQ ({n_envs} env{'s' if n_envs > 1 else ''})", per))
        assert tree_q.table is not None
        leaves[n_envs] = tree_q.table.n_leaves
        venv.close()

    print(f"{'':<36} {'decisions/s':>12} {'ms/decision':>12} {'vs DQN':>8}")
    for name, per in rows:
        print(f"{name:<36} {1 / per:>12.1f} {per * 1e3:>12.2f} {dqn_time / per:>7.2f}x")
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    # Several envs only help when there are free cores to step them on: say how busy the machine was.
    print(f"(tree leaves after each run: {leaves}; {os.cpu_count()} CPUs, load average {load})")
    bench_agent_cost(make_posture_env, decisions)


def make_posture_env() -> object:
    """HumanoidWalk-v0 with the aid and the posture actions, as tree_q.yml and dqn.yml describe it."""
    import gymnasium as gym

    import humanoid_walk_env  # noqa: F401  (registers the env ids)
    from humanoid_walk_env.wrappers import PostureActions

    return PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True), decision_interval=5)


def bench_agent_cost(make: Callable[[], object], decisions: int, passes: int = 4) -> None:
    """The agent's own cost per decision once its tree has grown, apart from the env's: replay
    recorded transitions through the acting and learning path, several passes so the tree grows."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from tree_agents import PartitionTreeQ
    from tree_agents.tree_q.hyperparams import tree_q_hyperparams

    venv = DummyVecEnv([make])  # type: ignore[list-item]
    venv.seed(0)
    obs = venv.reset()
    rng = np.random.default_rng(0)
    recorded = []
    t = time.perf_counter()
    for _ in range(decisions):
        actions = rng.integers(venv.action_space.n, size=1)  # type: ignore[attr-defined]
        new_obs, rewards, dones, infos = venv.step(actions)
        recorded.append((obs, actions, rewards, new_obs, dones, infos))
        obs = new_obs
    env_time = (time.perf_counter() - t) / decisions
    model = PartitionTreeQ("TreeQPolicy", venv, seed=0, **tree_q_hyperparams("HumanoidWalk-v0"))
    assert model.table is not None
    print(f"\n   the agent's own cost (replaying {decisions} recorded decisions; env: {env_time * 1e3:.2f} ms each)")
    print(f"   {'pass':>4} {'leaves':>7} {'depth':>6} {'us/decision':>12} {'vs env step':>12}")
    for k in range(passes):
        t = time.perf_counter()
        for o, a, r, n, d, i in recorded:
            flat = o.reshape(len(o), -1)
            model._explore(flat)
            model._learn_from_step(flat, a, r, n.reshape(len(n), -1), d, i)
        per = (time.perf_counter() - t) / decisions
        tree = model.table.tree
        print(f"   {k + 1:>4} {tree.n_leaves:>7} {tree.depth:>6} {per * 1e6:>12.0f} {per / env_time:>12.1%}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--skip-env", action="store_true", help="skip the PyBullet training benchmark")
    parser.add_argument("--decisions", type=int, default=1000, help="decisions per agent in part 3")
    parser.add_argument(
        "--n-envs", type=int, nargs="+", default=[1, 2, 4], help="PartitionTreeQ's env counts in part 3"
    )
    args = parser.parse_args(argv)
    bench_split()
    bench_apply()
    if not args.skip_env:
        bench_training(args.decisions, tuple(args.n_envs))


if __name__ == "__main__":
    main(sys.argv[1:])
