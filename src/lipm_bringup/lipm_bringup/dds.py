"""The ROS environment of a walk graph on one machine: a domain, discovery on this machine only,
and no Fast DDS shared-memory transport.

Why not ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` alone: under it rmw_fastrtps installs Fast
DDS's shared-memory transport, whose first send to another participant's port checks that port
and, on a healthy but idle one, sleeps 333 ms holding the participant's send mutex: any
``publish()`` of the process (walk_target, joint_states) waits that long, about 0.3-3 s after
another ROS process joins (``config/fastdds_localhost_udp.xml`` tells more). The profile keeps
discovery on 127.0.0.1 over UDP; it needs the ``SYSTEM_DEFAULT`` range, since under
``LOCALHOST`` rmw_fastrtps replaces a profile's transports with its own.
"""

from __future__ import annotations

import os
from pathlib import Path

from lipm_common.paths import share_dir

PROFILE = share_dir("lipm_bringup", __file__) / "config" / "fastdds_localhost_udp.xml"
PROFILE_VARIABLE = "FASTRTPS_DEFAULT_PROFILES_FILE"  # Fast DDS 2.14 reads this one, not FASTDDS_


def localhost_env(domain: int, profile: Path = PROFILE) -> dict[str, str]:
    """Variables for a process of domain ``domain`` on this machine only, over UDP. A profile
    the user chose (``FASTRTPS_DEFAULT_PROFILES_FILE`` already set) is kept, with
    ``LOCALHOST``."""
    if os.environ.get(PROFILE_VARIABLE):
        return {"ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    return {
        "ROS_DOMAIN_ID": str(domain),
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT",
        PROFILE_VARIABLE: str(profile),
    }
