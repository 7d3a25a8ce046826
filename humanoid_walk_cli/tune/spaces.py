"""Optuna search spaces, one sampler per algo: each draws a trial's hyperparameters and returns them as
keyword arguments of the algorithm, in the form the package's YAML files hold (lists, not tuples), so
the best trial can be written straight into a hyperparameter file.

The ranges start from what the prototype before the project measured (alpha 0.1, gamma 0.8-0.9, n 3-4,
epsilon 0.3 -> 0.02, one decision every 5 control steps) and from rl-baselines3-zoo's samplers for DQN and PPO."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from humanoid_walk_cli.parsing import UsageError

if TYPE_CHECKING:  # only the trial's interface is used: the command line starts without optuna
    import optuna

Sampler = Callable[["optuna.Trial"], dict[str, Any]]

# Categorical choices must be plain scalars in Optuna's storage: the scale sets and network shapes
# are stored under a short name and turned into lists here.
NN_SCALE_SETS: dict[str, list[float]] = {
    "0.8-1.2": [0.8, 1.0, 1.2],  # the paper's
    "0.9-1.1": [0.9, 1.0, 1.1],
    "0.7-1.3": [0.7, 1.0, 1.3],
    "0.6-1.4x5": [0.6, 0.8, 1.0, 1.2, 1.4],
}
NET_ARCHS: dict[str, list[int]] = {"tiny": [32], "small": [64, 64], "medium": [128, 128]}


def _epsilon_schedule(trial: optuna.Trial) -> dict[str, Any]:
    """Epsilon-greedy exploration: a start, an end and the fraction of training it falls over."""
    initial = trial.suggest_float("exploration_initial_eps", 0.05, 1.0)
    return {
        "exploration_initial_eps": initial,
        # A fraction of the start, so the end is never above it.
        "exploration_final_eps": initial * trial.suggest_float("exploration_final_ratio", 0.0, 0.5),
        "exploration_fraction": trial.suggest_float("exploration_fraction", 0.1, 1.0),
    }


def sample_tree_q(trial: optuna.Trial) -> dict[str, Any]:
    """PartitionTreeQ: the split rule (threshold, least gain, leaf size), the return horizon, the
    epsilon schedule and the Q step size.

    :param trial: the Optuna trial
    """
    min_samples_split = trial.suggest_int("min_samples_split", 4, 100, log=True)
    return {
        "learning_rate": trial.suggest_float("learning_rate", 0.01, 0.5, log=True),
        "gamma": trial.suggest_categorical("gamma", [0.8, 0.9, 0.95, 0.99]),
        "n_step": trial.suggest_int("n_step", 1, 8),
        **_epsilon_schedule(trial),
        "min_samples_split": min_samples_split,
        "min_gain": trial.suggest_float("min_gain", 1e-6, 1.0, log=True),
        # GrowthRule requires 2 * min_samples_leaf <= min_samples_split: a fraction keeps it valid.
        "min_samples_leaf": max(1, int(min_samples_split * trial.suggest_float("min_samples_leaf_ratio", 0.05, 0.5))),
        "max_leaves": trial.suggest_categorical("max_leaves", [64, 128, 256, 512]),
        "inherit_q": trial.suggest_categorical("inherit_q", [True, False]),
    }


def sample_nn_delayed_q(trial: optuna.Trial) -> dict[str, Any]:
    """NNDelayedQ: the reward delay, the scale set a Q action picks from, the Q step size, the
    discount and the epsilon schedule (the imitation phase keeps its defaults).

    :param trial: the Optuna trial
    """
    return {
        "delay": trial.suggest_int("delay", 1, 30),
        "scales": list(NN_SCALE_SETS[trial.suggest_categorical("scales", list(NN_SCALE_SETS))]),
        "learning_rate": trial.suggest_float("learning_rate", 0.01, 0.5, log=True),
        "gamma": trial.suggest_categorical("gamma", [0.8, 0.9, 0.95, 0.99]),
        **_epsilon_schedule(trial),
    }


def sample_dqn(trial: optuna.Trial) -> dict[str, Any]:
    """SB3 DQN, after rl-baselines3-zoo's ``sample_dqn_params``.

    :param trial: the Optuna trial
    """
    train_freq = trial.suggest_categorical("train_freq", [1, 4, 8, 16])
    return {
        "learning_rate": trial.suggest_float("learning_rate", 1e-5, 1e-2, log=True),
        "gamma": trial.suggest_categorical("gamma", [0.8, 0.9, 0.95, 0.99]),
        "batch_size": trial.suggest_categorical("batch_size", [32, 64, 128, 256]),
        "buffer_size": trial.suggest_categorical("buffer_size", [10_000, 50_000, 100_000]),
        "learning_starts": trial.suggest_categorical("learning_starts", [0, 100, 1000]),
        "train_freq": train_freq,
        # Fewer gradient steps than collected steps, as the zoo does: the ratio is the knob.
        "gradient_steps": max(1, train_freq // trial.suggest_categorical("subsample_steps", [1, 2, 4])),
        "target_update_interval": trial.suggest_categorical("target_update_interval", [1, 100, 500, 2000]),
        **_epsilon_schedule(trial),
        "policy_kwargs": {"net_arch": list(NET_ARCHS[trial.suggest_categorical("net_arch", list(NET_ARCHS))])},
    }


def sample_ppo(trial: optuna.Trial) -> dict[str, Any]:
    """SB3 PPO, after rl-baselines3-zoo's ``sample_ppo_params``.

    :param trial: the Optuna trial
    """
    n_steps = trial.suggest_categorical("n_steps", [128, 256, 512, 1024, 2048])
    arch = list(NET_ARCHS[trial.suggest_categorical("net_arch", list(NET_ARCHS))])
    return {
        "n_steps": n_steps,
        # A minibatch larger than the rollout is truncated by SB3 with a warning: keep it inside.
        "batch_size": min(n_steps, trial.suggest_categorical("batch_size", [32, 64, 128, 256])),
        "n_epochs": trial.suggest_categorical("n_epochs", [1, 5, 10, 20]),
        "learning_rate": trial.suggest_float("learning_rate", 1e-5, 1e-2, log=True),
        "gamma": trial.suggest_categorical("gamma", [0.9, 0.95, 0.98, 0.99, 0.999]),
        "gae_lambda": trial.suggest_categorical("gae_lambda", [0.8, 0.9, 0.95, 0.99]),
        "clip_range": trial.suggest_categorical("clip_range", [0.1, 0.2, 0.3]),
        "ent_coef": trial.suggest_float("ent_coef", 1e-8, 0.1, log=True),
        "vf_coef": trial.suggest_float("vf_coef", 0.1, 1.0),
        "max_grad_norm": trial.suggest_categorical("max_grad_norm", [0.3, 0.5, 1.0, 2.0]),
        "policy_kwargs": {
            "net_arch": {"pi": arch, "vf": list(arch)},
            "log_std_init": trial.suggest_float("log_std_init", -3.0, 0.0),
        },
    }


SEARCH_SPACES: dict[str, Sampler] = {
    "tree-q": sample_tree_q,
    "nn-delayed-q": sample_nn_delayed_q,
    "dqn": sample_dqn,
    "ppo": sample_ppo,
}


def search_space(algo: str) -> Sampler:
    """The sampler of ``algo``.

    :param algo: an algo name with a search space
    :raises UsageError: an algo without one (the fixed policies have nothing to tune)
    """
    if algo not in SEARCH_SPACES:
        raise UsageError(f"--algo: {algo!r} has no search space; allowed: {', '.join(SEARCH_SPACES)}")
    return SEARCH_SPACES[algo]
