"""A layer that would push a joint past its limits stops it there (a joint never leaves its
limits), and says where it was stopped: which joint, which frames."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.interp.layers import layer_of_edit, past_limits, set_layers
from aohm.motion.walk import walk


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(push=st.floats(-60.0, 60.0), weight=st.floats(0.0, 1.0))
def test_the_frames_named_are_those_where_the_layer_takes_the_elbow_out_of_its_range(skeleton, push, weight):
    film = walk(skeleton, steps=2)
    j = skeleton.index["RELBOW"]
    before = film.load_frame(12)
    after = before.copy()
    after.angles[j, 0] += push
    lay = layer_of_edit(film, "arm", before, after, 12, 8, 16, 2).with_(weight=weight)
    set_layers(film, (lay,))
    lim = skeleton.limits[j].theta
    # the independent judge: an elbow is a hinge, so the layer's offset adds to its flexion,
    # scaled by the layer's envelope; that sum against the θ range, frame by frame
    base = film.base_angles[:, j, 0]
    pushed = base + lay.envelope(np.arange(len(film))) * push
    out = (pushed < lim.lo - 1e-9) | (pushed > lim.hi + 1e-9)
    inside_before = (base >= lim.lo) & (base <= lim.hi)
    expected = set(np.flatnonzero(out & inside_before) + 1)
    named = {f for r in past_limits(film) if r["joint"] == "RELBOW" for f in range(r["first"], r["last"] + 1)}
    assert named == expected
    assert all(r["layer"] == "arm" for r in past_limits(film))
    shown = film.angles[:, j, 0]  # what is shown stops at the limits
    assert ((shown >= lim.lo - 1e-9) & (shown <= lim.hi + 1e-9)).all()


def test_a_full_push_is_named_and_weight_zero_is_not(skeleton):
    film = walk(skeleton, steps=2)
    j = skeleton.index["RELBOW"]
    before = film.load_frame(12)
    after = before.copy()
    after.angles[j, 0] = -40.0  # the elbow bent backwards: below its 0° limit
    lay = layer_of_edit(film, "arm", before, after, 12, 8, 16, 2)
    set_layers(film, (lay,))
    [row] = [r for r in past_limits(film) if r["joint"] == "RELBOW"]
    assert row["first"] <= 8 and row["last"] >= 16
    set_layers(film, (lay.with_(weight=0.0),))
    assert past_limits(film) == []
