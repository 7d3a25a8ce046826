"""Shared test set-up: headless plotting; the tests never open PyBullet's GUI."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
