"""docs/env_contract.md matches the code: every constructor parameter, flat keyword and registered id is there."""

import inspect
from pathlib import Path

import humanoid_walk_env
from humanoid_walk_env import HumanoidWalkEnv
from humanoid_walk_env.arguments import ARGUMENT_NAMES, FLAT_KEYWORDS

PAGE = (Path(__file__).resolve().parent.parent / "docs" / "env_contract.md").read_text()


def test_the_contract_names_every_parameter_flat_keyword_and_id():
    params = [p for p in inspect.signature(HumanoidWalkEnv.__init__).parameters if p not in ("self", "flat")]
    assert len(params) <= 12  # a few grouped arguments; the flat keywords of v0/v1 go through **flat
    signature = PAGE[PAGE.index("humanoid_walk_env.HumanoidWalkEnv(") : PAGE.index("**flat_keywords")]
    for name in params:
        assert f"{name}=" in signature, name
    missing = [k for k in FLAT_KEYWORDS if f"`{k}" not in PAGE and f" {k}," not in PAGE and f" {k}`" not in PAGE]
    assert not missing, missing
    assert set(ARGUMENT_NAMES) == set(params) | set(FLAT_KEYWORDS)
    for env_id in humanoid_walk_env.ENV_IDS:
        assert f"`{env_id}`" in PAGE, env_id
