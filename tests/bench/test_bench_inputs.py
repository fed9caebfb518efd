"""The benchmarks' own inputs are what their names say (the timings themselves are not tested)."""

from aohm.bench.motion import twenty_joints, twenty_operations
from aohm.motion.library import load_library


def test_the_command_benchmarks_apply_twenty_operations():
    lib, errors = load_library(user_path=False)
    assert not errors
    assert len(twenty_operations(lib).operations) == 20
    assert len(twenty_joints().operations) == 20
