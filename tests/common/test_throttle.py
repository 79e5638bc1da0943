"""lipm_common.throttle: one message per period and key, decided on the monotonic clock."""

from __future__ import annotations

import pytest

from lipm_common import throttle
from lipm_common.throttle import Throttle

pytestmark = pytest.mark.unit


def test_one_per_period_and_key(monkeypatch: pytest.MonkeyPatch) -> None:
    now = [100.0]
    monkeypatch.setattr(throttle.time, "monotonic", lambda: now[0])
    t = Throttle(5.0)
    assert t.ready("imu") and t.ready("wrench")
    now[0] = 104.9
    assert not t.ready("imu") and not t.ready("wrench")
    now[0] = 105.0
    assert t.ready("imu") and not t.ready("imu")
