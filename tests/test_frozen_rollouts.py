"""v0, v1 and v2 stay bit for bit: rollouts over seeds, control modes, the aid on and off, pushes, ice and slopes,
against records taken before the env was split into body, task and arena (``tests/frozen_rollouts.py``)."""

import json

import pytest

from tests.frozen_rollouts import CASES, DATA, record

with open(DATA) as _f:
    _RECORDED = json.load(_f)


def test_every_case_has_a_record():
    assert sorted(_RECORDED) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_frozen_ids_replay_bit_for_bit(name):
    now, then = record(name), _RECORDED[name]
    # The sums first: when a hash moves they say which stream moved and by how much.
    for key in ("episodes", "info_keys", "obs_sum", "reward_sum", "info_sum"):
        assert now[key] == then[key], f"{name}: {key} {now[key]!r} != recorded {then[key]!r}"
    for key in ("obs_sha256", "reward_sha256", "terminated_sha256", "info_sha256"):
        assert now[key] == then[key], f"{name}: {key} moved"
