"""A stabilizer whole-body tick that fails at chosen ticks, to inject faults into the core (and
a node)."""

from __future__ import annotations

from typing import Any

import numpy as np

from lipm_stabilizer.stabilizer import WholeBody


class FailingTick:
    """Wraps the stabilizer's compiled ``WholeBodyTick``: its n-th ``tick`` (from 0) raises as
    the compiled kernels can ("singular base Jacobian") when n is in ``raise_on``, or answers a
    NaN posture (the IK's solution, hence the published joints, not finite) when n is in
    ``nan_on``."""

    def __init__(self, kernel: Any, raise_on: set[int], nan_on: set[int] = frozenset()) -> None:
        self._kernel, self._raise, self._nan = kernel, raise_on, nan_on
        self.calls = 0

    def tick(self, *args: Any) -> tuple[Any, ...]:
        n, self.calls = self.calls, self.calls + 1
        if n in self._raise:
            raise RuntimeError("singular base Jacobian")
        body = WholeBody(*self._kernel.tick(*args))
        if n in self._nan:
            body = body._replace(q=np.full_like(body.q, np.nan),
                                 joint_positions=np.full_like(body.joint_positions, np.nan),
                                 finite=False)
        return tuple(body)
