"""The robustness lab's protocol (``protocol``), its episodes (``runner``), its tables and plot (``report``)
and the ``robustness`` subcommand (``cmd``); ``docs/robustness.md``."""
