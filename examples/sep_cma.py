"""A small separable CMA-ES (Ros and Hansen, "A simple modification in CMA-ES achieving linear time and space
complexity", PPSN 2008): a diagonal covariance, which learns faster than the full one when there are few
evaluations per dimension, as in examples/stride_search.py (about 20 s of simulation per candidate).

It minimises: ``ask()`` gives ``popsize`` points, ``tell(points, costs)`` updates the mean, the step size and
the per-coordinate scales. Coordinates are in the caller's units; scale them so one unit is a sensible step.
"""

from __future__ import annotations

import math

import numpy as np


class SepCMA:
    """Separable CMA-ES, minimising.

    :param mean: the starting point
    :param sigma: the starting step size (in the coordinates' units)
    :param popsize: candidates per generation (default 4 + 3 ln n)
    :param seed: the random generator's seed
    """

    def __init__(self, mean: np.ndarray, sigma: float, popsize: int | None = None, seed: int = 0) -> None:
        self.mean = np.asarray(mean, dtype=np.float64).copy()
        n = self.n = self.mean.size
        if n < 1 or not np.all(np.isfinite(self.mean)):
            raise ValueError(f"mean must be a non-empty finite vector, got {mean!r}")
        if not (math.isfinite(sigma) and sigma > 0):
            raise ValueError(f"sigma must be > 0, got {sigma!r}")
        self.sigma = float(sigma)
        self.popsize = int(popsize) if popsize is not None else 4 + int(3 * math.log(n))
        if self.popsize < 2:
            raise ValueError(f"popsize must be >= 2, got {popsize!r}")
        self.mu = self.popsize // 2
        w = math.log(self.mu + 0.5) - np.log(np.arange(1, self.mu + 1))
        self.weights = w / w.sum()
        self.mueff = 1.0 / float(np.sum(self.weights**2))
        self.cc = (4 + self.mueff / n) / (n + 4 + 2 * self.mueff / n)
        self.cs = (self.mueff + 2) / (n + self.mueff + 5)
        c1 = 2 / ((n + 1.3) ** 2 + self.mueff)
        cmu = min(1 - c1, 2 * (self.mueff - 2 + 1 / self.mueff) / ((n + 2) ** 2 + self.mueff))
        # The separable variant's faster learning rates (the diagonal has n, not n^2, entries).
        self.c1, self.cmu = min(1.0, c1 * (n + 2) / 3), min(1.0, cmu * (n + 2) / 3)
        if self.c1 + self.cmu > 1.0:
            self.cmu = 1.0 - self.c1
        self.damps = 1 + 2 * max(0.0, math.sqrt((self.mueff - 1) / (n + 1)) - 1) + self.cs
        self.chi_n = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n**2))
        self.diag = np.ones(n)  # the covariance's diagonal
        self.pc, self.ps = np.zeros(n), np.zeros(n)
        self.generation = 0
        self.rng = np.random.default_rng(seed)

    def ask(self) -> np.ndarray:
        """``popsize`` candidates, one per row."""
        z = self.rng.standard_normal((self.popsize, self.n))
        return self.mean + self.sigma * np.sqrt(self.diag) * z

    def tell(self, points: np.ndarray, costs: np.ndarray) -> None:
        """Update from the candidates of one generation and their costs (lower is better).

        :param points: the candidates ``ask`` gave (rows), possibly clipped by the caller
        :param costs: one finite cost per row
        """
        points, costs = np.asarray(points, dtype=np.float64), np.asarray(costs, dtype=np.float64)
        if points.shape != (self.popsize, self.n) or costs.shape != (self.popsize,):
            raise ValueError(f"tell needs {self.popsize} points of size {self.n} and as many costs")
        if not np.all(np.isfinite(costs)):
            raise ValueError("costs must be finite")
        best = points[np.argsort(costs, kind="stable")[: self.mu]]
        old = self.mean
        self.mean = self.weights @ best
        y = (self.mean - old) / self.sigma
        self.ps = (1 - self.cs) * self.ps + math.sqrt(self.cs * (2 - self.cs) * self.mueff) * y / np.sqrt(self.diag)
        self.generation += 1
        norm = float(np.linalg.norm(self.ps))
        hsig = norm / math.sqrt(1 - (1 - self.cs) ** (2 * self.generation)) / self.chi_n < 1.4 + 2 / (self.n + 1)
        self.pc = (1 - self.cc) * self.pc + hsig * math.sqrt(self.cc * (2 - self.cc) * self.mueff) * y
        steps = (best - old) / self.sigma
        rank_mu = self.weights @ (steps**2)
        self.diag = (1 - self.c1 - self.cmu) * self.diag + self.c1 * self.pc**2 + self.cmu * rank_mu
        self.sigma *= math.exp((self.cs / self.damps) * (norm / self.chi_n - 1))
