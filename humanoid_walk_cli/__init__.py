"""The ``humanoid-walk`` command line: train, enjoy and compare every agent (nothing imports this package)."""
