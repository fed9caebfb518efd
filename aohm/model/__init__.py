"""Pure data and numpy: the figure, its joint limits, poses and films."""

from aohm.model.film import Film
from aohm.model.limits import JointLimits, RangeLimit, SphericalPolygon
from aohm.model.pose import Pose, check_state, limit_mask
from aohm.model.skeleton import JointSpec, SegmentShape, Skeleton

__all__ = [
    "Film",
    "JointLimits",
    "JointSpec",
    "Pose",
    "RangeLimit",
    "SegmentShape",
    "Skeleton",
    "SphericalPolygon",
    "check_state",
    "limit_mask",
]
