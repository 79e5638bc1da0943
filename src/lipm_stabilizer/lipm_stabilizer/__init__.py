"""lipm_stabilizer: body-inclination and ZMP feedback, whole-body IK and feed-forward torques.

OpenBLAS's worker threads cost more than they save on the stabilizer's small matrices (18 x 38
Jacobians, 38 x 38 systems): waking them every 5 ms tick took the core tick at 200 Hz from about
370 to 800 us median here. One thread, unless the user set it: this runs before the node's
imports load numpy (an explicit OPENBLAS_NUM_THREADS wins; once numpy is loaded it has no
effect).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
