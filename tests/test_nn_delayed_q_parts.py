"""NNDelayedQ's parts on arrays: the per-joint nets, their trainer, the Q-table and the delayed update."""

import numpy as np
import pytest
import torch as th

from tree_agents.nn_delayed_q.delayed_q import (
    DelayedTransitions,
    decode_joint_actions,
    encode_joint_actions,
    q_update,
)
from tree_agents.nn_delayed_q.imitation_trainer import ImitationTrainer
from tree_agents.nn_delayed_q.nets import JointNets, n_phase_features, net_features


def test_nets_have_the_paper_topology_and_scaled_output():
    nets = JointNets(["a", "b"], n_inputs=9)
    nets.set_max_steps(np.array([0.05, 0.2]))
    assert [tuple(w.shape) for w in nets.weights] == [(2, 9, 9), (2, 9, 3), (2, 3, 1)]
    with th.no_grad():
        nets.weights[-1].mul_(100.0)  # saturate the tanh
    x = th.randn(500, 9)
    out = nets(x).detach().numpy()
    assert np.all(np.abs(out[:, 0]) <= 0.05 + 1e-7) and np.all(np.abs(out[:, 1]) <= 0.2 + 1e-7)
    assert np.abs(out[:, 1]).max() > 0.19  # the scale is reached, not only a bound
    np.testing.assert_allclose(nets.predict_steps(x.numpy()), out, atol=1e-6)


def test_nets_are_independent_per_joint():
    nets = JointNets(["a", "b"], n_inputs=3)
    x = th.randn(8, 3)
    before = nets(x).detach().clone()
    with th.no_grad():
        for w in nets.weights:
            w[1].add_(1.0)
    after = nets(x).detach()
    np.testing.assert_array_equal(after[:, 0].numpy(), before[:, 0].numpy())
    assert not np.allclose(after[:, 1].numpy(), before[:, 1].numpy())


def test_phase_encodings():
    assert n_phase_features("linear") == 1 and n_phase_features("sincos") == 2
    x = net_features(np.array([0.0, 0.25]), np.array([1, 0]), np.array([0, 1]), np.zeros((2, 6)), "sincos")
    assert x.shape == (2, 10)
    np.testing.assert_allclose(x[:, :4], [[0, 1, 1, 0], [1, 0, 0, 1]], atol=1e-6)
    # sin/cos has no jump where the cycle wraps; the linear phase does.
    near_end = net_features(np.array([0.999, 0.0]), np.ones(2), np.ones(2), np.zeros((2, 1)), "sincos")
    assert np.abs(near_end[0] - near_end[1]).max() < 0.01
    with pytest.raises(ValueError, match="phase_encoding"):
        n_phase_features("fourier")


def test_trainer_fits_a_gait_like_step_function_far_below_the_mean():
    th.set_num_threads(1)
    th.manual_seed(0)
    rng = np.random.default_rng(0)
    phase = rng.random(3000)
    # A knee-like command: flexion only in half of the cycle, so the step has a kink.
    angle = 2 * np.pi * phase
    knee_step = np.where(np.cos(angle) < 0, -0.9 * 2 * np.pi * np.sin(angle) / 60.0, 0.0)
    step = np.stack([knee_step, 0.03 * np.sin(angle)], axis=1)
    x = net_features(phase, np.zeros(3000), np.zeros(3000), np.zeros((3000, 2)), "sincos")
    nets = JointNets(["knee", "hip"], x.shape[1])
    nets.set_max_steps(np.abs(step).max(axis=0) * 1.1)
    trainer = ImitationTrainer(nets, learning_rate=1e-2, seed=0)
    trainer.add_examples(x, step)
    start = trainer.mse(x, step)
    trainer.train(800)
    end = trainer.mse(x, step)
    baseline = trainer.mean_predictor_mse()
    assert np.all(end < 0.1 * baseline), (end, baseline)
    assert np.all(end < start)


def test_trainer_keeps_only_the_newest_examples():
    nets = JointNets(["a"], 2)
    trainer = ImitationTrainer(nets, max_examples=5)
    trainer.add_examples(np.zeros((4, 2)), np.zeros((4, 1)))
    trainer.add_examples(np.ones((3, 2)), np.ones((3, 1)))
    assert trainer.n_examples == 5
    np.testing.assert_allclose(trainer.mean_predictor_mse(np.zeros((1, 1))), [9 / 25])
    with pytest.raises(ValueError, match="x must be"):
        trainer.add_examples(np.zeros((2, 3)), np.zeros((2, 1)))


def test_coordinated_action_codes_roundtrip():
    codes = np.arange(3**6)
    digits = decode_joint_actions(codes, 6, 3)
    assert digits.shape == (729, 6) and digits.min() == 0 and digits.max() == 2
    assert len({tuple(d) for d in digits}) == 729
    np.testing.assert_array_equal(encode_joint_actions(digits, 3), codes)
    np.testing.assert_array_equal(decode_joint_actions(np.array([5]), 2, 3), [[1, 2]])


def test_delay_one_is_one_step_q_learning():
    q = np.zeros((3, 1, 2))
    q[1, 0] = [1.0, 4.0]
    buffer = DelayedTransitions(n_envs=1, n_heads=1, delay=1)
    batch = buffer.push(
        np.array([0]), np.array([[1]]), np.array([2.0]), np.array([1]), np.array([False]), np.array([False])
    )
    td = q_update(q, *batch, alpha=0.5, gamma=0.9)
    np.testing.assert_allclose(td, [[2.0 + 0.9 * 4.0]])
    np.testing.assert_allclose(q[0, 0], [0.0, 0.5 * 5.6])


def test_delayed_update_credits_the_reward_delay_steps_later():
    delay = 3
    buffer = DelayedTransitions(n_envs=2, n_heads=2, delay=delay)
    no = np.zeros(2, dtype=bool)
    released = []
    for t in range(6):
        states = np.array([t, 100 + t])
        actions = np.array([[t % 3, 0], [0, t % 3]])
        rewards = np.array([10.0 * (t + 1), -10.0 * (t + 1)])  # r_{t+1}
        released.append(buffer.push(states, actions, rewards, states + 1, no, no))
    # Nothing can be credited before the third step.
    assert len(released[0][0]) == 0 and len(released[1][0]) == 0
    for t in range(2, 6):
        s, a, r, s_next, boot = released[t]
        origin = t - (delay - 1)  # the step of the action being credited
        np.testing.assert_array_equal(s, [origin, 100 + origin])
        np.testing.assert_array_equal(a, [[origin % 3, 0], [0, origin % 3]])
        # r_{origin + delay} and s_{origin + delay}
        np.testing.assert_allclose(r, [10.0 * (origin + delay), -10.0 * (origin + delay)])
        np.testing.assert_array_equal(s_next, [origin + delay, 100 + origin + delay])
        assert boot.all()


@pytest.mark.parametrize(("terminated", "truncated", "bootstrap"), [(True, False, False), (False, True, True)])
def test_episode_end_flushes_and_bootstraps_only_on_truncation(terminated, truncated, bootstrap):
    buffer = DelayedTransitions(n_envs=1, n_heads=1, delay=4)
    no = np.array([False])
    for t in range(2):
        assert len(buffer.push(np.array([t]), np.array([[0]]), np.array([1.0]), np.array([t + 1]), no, no)[0]) == 0
    s, _, r, s_next, boot = buffer.push(
        np.array([2]), np.array([[0]]), np.array([7.0]), np.array([3]), np.array([terminated]), np.array([truncated])
    )
    np.testing.assert_array_equal(s, [0, 1, 2])
    np.testing.assert_allclose(r, [7.0, 7.0, 7.0])
    np.testing.assert_array_equal(s_next, [3, 3, 3])
    assert list(boot) == [bootstrap] * 3
    q = np.zeros((4, 1, 1))
    q[3] = 10.0
    q_update(q, s, np.zeros((3, 1), dtype=np.int64), r, s_next, boot, alpha=1.0, gamma=0.5)
    # The three updates of distinct states each land once.
    np.testing.assert_allclose(q[:3, 0, 0], [7.0 + 5.0 * bootstrap] * 3)
    # The next episode starts empty.
    assert len(buffer.push(np.array([0]), np.array([[0]]), np.array([1.0]), np.array([1]), no, no)[0]) == 0


def test_duplicate_entries_of_a_batch_move_as_sequential_steps():
    """An episode's end releases up to ``delay`` pairs at once, here 6 in one state with the same actions:
    they move the entry 1 - (1 - alpha)^6 of the way to their mean target; summed steps (6 alpha = 3 times
    the TD error) went past it. Distinct entries and single ones move by alpha, as before."""
    q = np.zeros((3, 2, 2))
    states = np.array([0, 0, 0, 0, 0, 0, 1])
    actions = np.array([[1, 0]] * 6 + [[1, 1]])
    rewards = np.array([1.0, 1.0, 1.0, 3.0, 3.0, 3.0, 2.0])
    boot = np.zeros(7, dtype=bool)
    td = q_update(q, states, actions, rewards, np.full(7, 2), boot, alpha=0.5, gamma=0.9)
    np.testing.assert_allclose(td[:, 0], rewards)
    moved = 1.0 - 0.5**6
    np.testing.assert_allclose(q[0, 0], [0.0, 2.0 * moved])  # head 0, action 1: mean target 2
    np.testing.assert_allclose(q[0, 1], [2.0 * moved, 0.0])  # head 1, action 0
    assert q[1, 0, 1] == 0.5 * 2.0 and q[1, 1, 1] == 0.5 * 2.0
    assert np.all(q <= 3.0)  # never past the largest target


def test_bad_delay_is_refused():
    for bad in (0, -2, 1.5):
        with pytest.raises(ValueError, match="delay"):
            DelayedTransitions(1, 1, bad)


def test_output_range_sets_offset_and_scale():
    nets = JointNets(["a", "b"], n_inputs=2)
    nets.set_output_range(np.array([-0.1, -1.5]), np.array([0.1, -0.5]), margin=1.0)
    np.testing.assert_allclose(nets.offsets, [0.0, -1.0])
    np.testing.assert_allclose(nets.max_steps, [0.1, 0.5])
    x = np.zeros((1, 2))
    with th.no_grad():
        nets.weights[-1].zero_()
        for bias, low, high in ((20.0, None, -0.5), (-20.0, -1.5, None)):
            nets.biases[-1].fill_(bias)  # saturate the tanh at either end
            out = nets.predict_steps(x)[0, 1]
            np.testing.assert_allclose(out, high if high is not None else low, atol=1e-6)


def test_q_state_crosses_the_papers_state_with_extra_bins():
    from tree_agents.nn_delayed_q.q_state import QStateEncoder

    names = ["torso_pitch", "torso_wy", "left_foot_contact", "right_foot_contact", "head_forward", "head_lateral",
             "cycle_phase"]  # fmt: skip
    paper = QStateEncoder(names, cycle_steps=60, phase_bin_steps=10)
    richer = QStateEncoder(names, 60, 10, state_bins={"torso_pitch": (-0.1, 0.1), "torso_wy": (0.0,)})
    assert richer.n_states == paper.n_states * 3 * 2
    obs = np.array(
        [
            [0.0, -1.0, 1.0, 0.0, 0.1, -0.1, 0.55],  # upright, pitching back
            [0.2, 1.0, 1.0, 0.0, 0.1, -0.1, 0.55],  # same gait state, leaning forward and pitching forward
        ]
    )
    gait = paper.encode(obs)
    assert gait[0] == gait[1]
    np.testing.assert_array_equal(richer.encode(obs), gait * 6 + np.array([1 * 2 + 0, 2 * 2 + 1]))
    # The older lean_thresholds spelling is the torso_pitch entry.
    lean = QStateEncoder(names, 60, 10, lean_thresholds=(-0.1, 0.1))
    np.testing.assert_array_equal(lean.encode(obs), gait * 3 + np.array([1, 2]))
