"""The WalkTarget layout table is the message's, and Target and the raw reader derive from it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lipm_msgs.msg import WalkTarget

from lipm_common.sides import Support
from lipm_stabilizer.walk_target import FIELDS, SIZE, SPANS, VECTOR_FIELDS, Target

pytestmark = pytest.mark.unit


def _values() -> list[float]:
    """A valid target's numbers: CoM 0.85 m above the ZMP, identity quaternions."""
    x = [0.0] * SIZE
    x[SPANS["com"].start + 2] = 0.85
    for span in SPANS.values():
        if span.stop - span.start in (4, 7):
            x[span.stop - 1] = 1.0
    return x


def test_the_table_is_the_message() -> None:
    """The first edit of lipm_msgs/WalkTarget fails here, before any raw byte is misread."""
    assert list(FIELDS) == list(WalkTarget.get_fields_and_field_types().items())


def test_target_holds_the_vector_fields_in_message_order() -> None:
    names = list(Target._fields)
    assert names == ["stamp", "support", *VECTOR_FIELDS]


def test_of_values_places_every_number_and_normalises_quaternions() -> None:
    x = _values()
    x[SPANS["zmp"].start] = 0.125
    left = SPANS["left_foot"]
    x[left.start] = 0.3
    x[left.stop - 4 : left.stop] = [0.0, 0.0, 0.6, 0.8 * 1.05]  # 5 % off unit norm
    t = Target.of_values(1.5, 1, x)
    assert t.support is Support.LEFT and t.stamp == 1.5
    assert t.zmp[0] == 0.125 and t.com[2] == 0.85
    assert t.left_foot[0][0] == 0.3
    assert np.linalg.norm(t.left_foot[1]) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        ({"com": math.nan}, "com must be finite"),
        ({"base_orientation": 0.0}, "unit quaternion"),
        ({"zmp_z": 0.83}, "above the zmp"),
    ],
)
def test_bad_targets_are_refused(change: dict, reason: str) -> None:
    x = _values()
    if "com" in change:
        x[SPANS["com"].start] = change["com"]
    if "base_orientation" in change:
        x[SPANS["base_orientation"]] = [0.0] * 4
    if "zmp_z" in change:
        x[SPANS["zmp"].start + 2] = change["zmp_z"]
    with pytest.raises(ValueError, match=reason):
        Target.of_values(0.0, 0, x)


def test_bad_support_stamp_and_size_are_refused() -> None:
    with pytest.raises(ValueError, match="support"):
        Target.of_values(0.0, 5, _values())
    with pytest.raises(ValueError, match="stamp"):
        Target.of_values(math.inf, 0, _values())
    with pytest.raises(ValueError, match=f"{SIZE} numbers"):
        Target.of_values(0.0, 0, _values()[:-1])
