"""The playback clock: the frame due is the film's own time, so a late tick drops frames
instead of slowing the film, and playing loops at the end."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from aohm.ui.playback import due_frame, tick_interval


@given(
    st.integers(1, 500),
    st.floats(0.0, 600.0),
    st.sampled_from([12.0, 24.0, 25.0, 30.0, 60.0, 120.0]),
    st.integers(2, 500),
)
def test_the_frame_due_is_the_start_plus_the_frames_elapsed_looping(start, seconds, fps, frames):
    start = min(start, frames)
    due = due_frame(start, seconds, fps, frames)
    assert 1 <= due <= frames
    assert (due - start - int(seconds * fps)) % frames == 0


def test_a_tick_per_frame_at_least():
    for fps in (12.0, 25.0, 60.0, 120.0, 1000.0):
        assert 1000.0 / tick_interval(fps) >= fps - 1e-9
