"""``humanoid-walk tune``: Optuna studies over an algo's hyperparameters.

``command`` parses and runs the command, ``objective`` is one trial, ``spaces`` the search spaces,
``pruning`` the evaluation callback that prunes, ``best`` writes the best trial as package YAML."""
