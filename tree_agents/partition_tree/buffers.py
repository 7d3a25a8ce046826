"""Bounded example buffers, one per group (a leaf, or a (leaf, action) pair).

Each group keeps at most ``buffer_size`` examples in a ring: once full, a new example overwrites
the oldest, so memory stays bounded on long runs (n_groups * buffer_size * n_features floats)
and the examples a split is judged on are the most recent, i.e. made with the latest Q-values.
"""

from __future__ import annotations

import numpy as np


class ExampleBuffers:
    """Ring buffers of (x, y) examples indexed by an integer group id.

    :param n_features: the dimension of each example's input
    :param buffer_size: the most examples one group keeps
    :param capacity: groups to allocate up front; the arrays double when a larger id arrives
    """

    def __init__(self, n_features: int, buffer_size: int, capacity: int = 16) -> None:
        if buffer_size < 1:
            raise ValueError(f"buffer_size must be >= 1, got {buffer_size}")
        self.n_features = int(n_features)
        self.buffer_size = int(buffer_size)
        capacity = max(1, int(capacity))
        self.X = np.zeros((capacity, self.buffer_size, self.n_features), dtype=np.float64)
        self.y = np.zeros((capacity, self.buffer_size), dtype=np.float64)
        self.size = np.zeros(capacity, dtype=np.int64)
        self.next = np.zeros(capacity, dtype=np.int64)
        # Examples added since the last split attempt: retrying only after new data arrives
        # keeps a leaf that cannot split from re-running the same search on every step.
        self.fresh = np.zeros(capacity, dtype=np.int64)

    @property
    def capacity(self) -> int:
        """How many groups the arrays currently hold."""
        return int(self.size.shape[0])

    def add(self, group: int, x: np.ndarray, y: float) -> None:
        """Store one example in ``group``, overwriting its oldest when the group is full.

        :param group: the group id (>= 0)
        :param x: the example's input, shape (n_features,)
        :param y: the example's target
        """
        self.reserve(group + 1)
        slot = self.next[group]
        self.X[group, slot] = x
        self.y[group, slot] = y
        self.next[group] = (slot + 1) % self.buffer_size
        if self.size[group] < self.buffer_size:
            self.size[group] += 1
        self.fresh[group] += 1

    def get(self, group: int) -> tuple[np.ndarray, np.ndarray]:
        """The stored examples of ``group`` (views, in storage order).

        :param group: the group id
        :return: inputs (k, n_features) and targets (k,), k <= buffer_size
        """
        if group >= self.capacity:
            return self.X[:0, 0], self.y[:0, 0]
        k = int(self.size[group])
        return self.X[group, :k], self.y[group, :k]

    def get_ordered(self, group: int) -> tuple[np.ndarray, np.ndarray]:
        """The stored examples of ``group``, oldest first (copies).

        Pass these, not :meth:`get`'s storage order, to :meth:`replace`: once a ring has wrapped,
        storage order starts mid-history, and ``replace`` takes its input as oldest first.

        :param group: the group id
        :return: inputs (k, n_features) and targets (k,)
        """
        X, y = self.get(group)
        if len(y) < self.buffer_size or self.next[group] == 0:
            return X.copy(), y.copy()
        start = int(self.next[group])  # a full ring: the slot written next holds the oldest
        return np.roll(X, -start, axis=0), np.roll(y, -start)

    def set_targets(self, group: int, y: np.ndarray) -> None:
        """Overwrite the targets of ``group``'s examples, in :meth:`get`'s (storage) order.

        :param group: the group id
        :param y: the new targets, shape (count(group),)
        """
        k = self.count(group)
        if len(y) != k:
            raise ValueError(f"y must hold {k} targets (the group's examples), got {len(y)}")
        self.y[group, :k] = y

    def count(self, group: int) -> int:
        """How many examples ``group`` holds now.

        :param group: the group id
        """
        return int(self.size[group]) if group < self.capacity else 0

    def replace(self, group: int, X: np.ndarray, y: np.ndarray) -> None:
        """Make ``group`` hold exactly the given examples (the newest ``buffer_size`` if more).

        :param group: the group id
        :param X: inputs, shape (k, n_features), oldest first (see :meth:`get_ordered`): the ring
            goes on overwriting from the first of them
        :param y: targets, shape (k,), in the same order
        """
        self.reserve(group + 1)
        k = min(len(y), self.buffer_size)
        # Copies first: X and y may be views into this very buffer.
        X, y = np.array(X[len(y) - k :]), np.array(y[len(y) - k :])
        self.X[group, :k] = X
        self.y[group, :k] = y
        self.size[group] = k
        self.next[group] = k % self.buffer_size
        self.fresh[group] = k

    def clear(self, group: int) -> None:
        """Forget every example of ``group``.

        :param group: the group id
        """
        if group < self.capacity:
            self.size[group] = 0
            self.next[group] = 0
            self.fresh[group] = 0

    def reserve(self, n_groups: int) -> None:
        """Make room for group ids below ``n_groups``.

        :param n_groups: one past the largest group id needed
        """
        old = self.capacity
        if n_groups <= old:
            return
        new = max(n_groups, 2 * old)
        X = np.zeros((new, self.buffer_size, self.n_features), dtype=np.float64)
        X[:old] = self.X
        y = np.zeros((new, self.buffer_size), dtype=np.float64)
        y[:old] = self.y
        self.X, self.y = X, y
        for name in ("size", "next", "fresh"):
            grown = np.zeros(new, dtype=np.int64)
            grown[:old] = getattr(self, name)
            setattr(self, name, grown)

    @property
    def nbytes(self) -> int:
        """The memory the buffers occupy."""
        return int(self.X.nbytes + self.y.nbytes)
