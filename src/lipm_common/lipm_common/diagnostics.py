"""The one way our nodes report on ``/diagnostics``: a status named after the node."""

from __future__ import annotations

from collections.abc import Mapping

from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from std_msgs.msg import Header

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR


def diagnostic_array(
    node: Node,
    what: str,
    level: bytes,
    message: str,
    values: Mapping[str, object],
    stamp: TimeMsg | None = None,
) -> DiagnosticArray:
    """One status ``"<node name>: <what>"`` with ``values`` as key/value strings."""
    status = DiagnosticStatus(
        level=level,
        name=f"{node.get_name()}: {what}",
        message=message,
        hardware_id=node.get_fully_qualified_name(),
        values=[KeyValue(key=str(k), value=str(v)) for k, v in values.items()],
    )
    header = Header(stamp=stamp if stamp is not None else node.get_clock().now().to_msg())
    return DiagnosticArray(header=header, status=[status])
