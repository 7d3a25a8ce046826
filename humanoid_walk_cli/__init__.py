"""The ``humanoid-walk`` command line: train, enjoy and compare every agent (nothing imports this package)."""

import warnings

import gymnasium.logger  # noqa: F401  (first: its own "once" filter for DeprecationWarning goes in before ours)

# The v0 and v1 ids are frozen on purpose (the paper's comparison and every result so far run on them), and the
# command line runs them on request: Gymnasium's notice that a newer version exists would otherwise print once per
# env in every worker, through the progress bar. train and enjoy default to the newest id.
warnings.filterwarnings(
    "ignore", message=r".*The environment HumanoidWalk\w*-v[01] is out of date", category=DeprecationWarning
)
