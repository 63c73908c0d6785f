"""The one import of Exudyn for the vehicle package: the fast module (no range checks).

``sys.exudynFast`` must be set before the first ``import exudyn`` of the process; if another
module imported the standard module first, that one is used (same results, about 15 % slower).
"""
import sys

sys.exudynFast = True

import exudyn  # noqa: E402
from exudyn import itemInterface as items  # noqa: E402,F401
from exudyn.rigidBodyUtilities import RigidBodyInertia  # noqa: E402,F401

exu = exudyn
