"""A stabilizer IK that fails at chosen ticks, to inject faults into the core (and a node)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np


class FailingIK:
    """Wraps the stabilizer's ``WholeBodyIK``: its n-th ``solve`` (from 0) raises as the
    compiled kernels can ("singular base Jacobian") when n is in ``raise_on``, or answers a
    NaN posture when n is in ``nan_on``."""

    def __init__(self, ik: Any, raise_on: set[int], nan_on: set[int] = frozenset()) -> None:
        self._ik, self._raise, self._nan = ik, raise_on, nan_on
        self.calls = 0

    def solve(self, *args: Any) -> Any:
        n, self.calls = self.calls, self.calls + 1
        if n in self._raise:
            raise RuntimeError("singular base Jacobian")
        res = self._ik.solve(*args)
        return replace(res, q=np.full_like(res.q, np.nan)) if n in self._nan else res

    def hold(self, q: np.ndarray) -> None:
        self._ik.hold(q)
