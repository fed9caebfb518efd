"""Pins held by reach after the inbetweens: property tests against forward kinematics and the
single-goal positioning (an independent solve), the file block, frames moving under pins."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.errors import FormatError
from aohm.interp import live
from aohm.interp.pins import PIN_TOLERANCE, misses, set_pins
from aohm.io.film import film_text, parse_film
from aohm.kinematics.fk import forward
from aohm.kinematics.positioning import position_joint
from aohm.model.pins import Pin, make, shifted
from aohm.model.pose import joint_limit_mask
from aohm.motion.walk import walk


@pytest.fixture(scope="module")
def walked():
    from aohm.io.figure import default_skeleton

    film = walk(default_skeleton(), steps=2)
    live.settle(film)
    return film


def place(film, joint, rows):
    sh = None if film.shifts is None else film.shifts[rows]
    return forward(film.skeleton, film.roots[rows], film.angles[rows], sh).positions[:, film.skeleton.index[joint]]


def pinned(film, *pins):
    out = film.copy()
    set_pins(out, pins)
    live.settle(out)
    return out


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    joint=st.sampled_from(["RWRIST", "LWRIST", "RANKLE", "LANKLE"]),
    first=st.integers(1, 25),
    length=st.integers(0, 12),
    blend=st.integers(0, 4),
    offset=st.tuples(*[st.floats(-15, 15)] * 3),
)
def test_over_its_range_the_pinned_joint_is_on_its_point_wherever_a_solve_can_put_it_there(
    walked, joint, first, length, blend, offset
):
    last = min(first + length, len(walked))
    point = place(walked, joint, [first - 1])[0] + np.array(offset)
    out = pinned(walked, make(walked.skeleton, len(walked), joint, first, last, point, blend))
    rows = np.arange(first - 1, last)
    d = np.linalg.norm(place(out, joint, rows) - point, axis=1)
    sk = walked.skeleton
    for r, dist in zip(rows, d):
        # the independent judge: the joint panel's single-goal solve from the frame as it was
        # (the keys inside the range hold the pin as the animator's edit does: from the key)
        got = position_joint(sk, walked.load_frame(int(r) + 1), joint, point)
        if got.reached:
            assert dist <= PIN_TOLERANCE, (int(r) + 1, dist)
    held = {int(r) + 1 for r, x in zip(rows, d) if x <= PIN_TOLERANCE}
    said = {f for m in misses(out) for f in range(m.first, m.last + 1)}
    assert said == {int(r) + 1 for r in rows} - held  # check names exactly the frames not held
    for j in range(len(sk)):  # inside the joint limits everywhere
        assert joint_limit_mask(sk, j, out.angles[:, j]).all()
    lo, hi = max(first - 1 - blend, 0), min(last + blend, len(walked))
    outside = np.r_[0:lo, hi : len(walked)]
    # frames the pin does not reach are the film's, to the bit, unless a key the pin moved
    # changes their gap's curve
    keys = np.flatnonzero(walked.keys)
    near = np.zeros(len(walked), bool)
    for k in keys[(keys >= lo) & (keys < hi)]:
        g = int(np.searchsorted(keys, k))
        near[keys[max(g - 2, 0)] : keys[min(g + 2, len(keys) - 1)] + 1] = True
    far = outside[~near[outside]]
    assert np.array_equal(out.angles[far], walked.angles[far])
    assert live.disagreement(out) is None  # frames agree with keys, layers and pins


def test_in_the_blend_the_joint_eases_from_where_it_was_to_the_point(walked):
    first, last, blend = 11, 16, 4
    point = place(walked, "RWRIST", [10])[0] + [0, 10, 10]
    out = pinned(walked, make(walked.skeleton, len(walked), "RWRIST", first, last, point, blend))
    rows = np.r_[first - 1 - blend : first - 1, last : last + blend]  # the blend, 0-based
    d = np.where(rows < first - 1, first - 1 - rows, rows - (last - 1))  # frames outside the range
    w = 0.5 * (1 + np.cos(np.pi * d / (blend + 1)))  # the cosine ease, C1 at both ends
    free = place(walked, "RWRIST", rows)
    goal = free + w[:, None] * (point - free)
    got = place(out, "RWRIST", rows)
    for r, g, x in zip(rows, goal, got):
        if position_joint(walked.skeleton, walked.load_frame(int(r) + 1), "RWRIST", g).reached:
            assert np.linalg.norm(x - g) <= PIN_TOLERANCE


def test_removing_a_pin_between_keys_gives_the_frames_back(walked):
    walked = walked.copy()  # evaluated inbetweens (the walk's are baked:
    walked.baked[:] = False  # a pin taken off leaves those as it left them)
    live.evaluate(walked)
    keys = np.flatnonzero(walked.keys)
    a, b = int(keys[2]) + 2, int(keys[3])  # 1-based frames strictly inside one gap
    point = place(walked, "LWRIST", [a - 1])[0] + [5, 5, 5]
    out = pinned(walked, make(walked.skeleton, len(walked), "LWRIST", a, b, point))
    assert not np.array_equal(out.angles, walked.angles)
    set_pins(out, ())
    live.settle(out)
    assert out.pins is None
    assert np.abs(out.angles - walked.angles).max() <= 1e-9 and np.abs(out.roots - walked.roots).max() <= 1e-9


def test_a_point_out_of_reach_is_approached_and_reported(walked):
    out = pinned(walked, make(walked.skeleton, len(walked), "RWRIST", 5, 10, (0, 400, 0)))
    [m] = misses(out)
    assert (m.first, m.last) == (5, 10) and m.worst > 100
    d_pinned = np.linalg.norm(place(out, "RWRIST", np.arange(4, 10)) - [0, 400, 0], axis=1)
    d_free = np.linalg.norm(place(walked, "RWRIST", np.arange(4, 10)) - [0, 400, 0], axis=1)
    assert (d_pinned < d_free).all()  # as far towards it as the arm goes


def test_pins_round_trip_through_the_file_to_the_bit(walked, tmp_path):
    pins = (
        make(walked.skeleton, len(walked), "RWRIST", 6, 14, place(walked, "RWRIST", [5])[0] + 3, 2),
        make(walked.skeleton, len(walked), "LANKLE", 1, 4, place(walked, "LANKLE", [0])[0]),
    )
    out = pinned(walked, *pins)
    path = tmp_path / "p.film"
    path.write_text(film_text(out))
    back = parse_film(path.read_text(), path=str(path))
    assert len(back.pins) == 2 and all(a.same(b) for a, b in zip(back.pins, out.pins))
    assert np.array_equal(back.angles, out.angles) and np.array_equal(back.roots, out.roots)
    live.check_agrees(back)


@pytest.mark.parametrize(
    "line, says",
    [
        ("RWRIST 6 14 at 1 2", "expected"),
        ("NOSE 6 14 at 1 2 3", "no joint"),
        ("RWRIST 6 99 at 1 2 3", "outside the film"),
        ("RWRIST 6 14 at 1 nan 3", "finite"),
        ("RWRIST six 14 at 1 2 3", "whole numbers"),
        ("RWRIST 6 14 at 1 2 3 blend -1", "blend"),
    ],
)
def test_a_bad_pin_line_is_refused_on_its_line(walked, tmp_path, line, says):
    text = film_text(walked).replace("\nframes ", f"\nbegin pins\n{line}\nend pins\nframes ", 1)
    n = text.splitlines().index(line) + 1
    with pytest.raises(FormatError) as e:
        parse_film(text, path="bad.film")
    assert e.value.line == n and says in str(e.value)


def test_pins_move_with_inserted_and_deleted_frames():
    pin = Pin("RWRIST", 10, 20, (0, 0, 0))
    [p] = shifted((pin,), 4, 3)
    assert (p.first, p.last) == (13, 23)
    [p] = shifted((pin,), 14, -3)  # frames 15-17 deleted
    assert (p.first, p.last) == (10, 17)
    assert shifted((pin,), 9, -11) is None  # every frame of it deleted
    [p] = shifted((pin,), 29, -5)
    assert (p.first, p.last) == (10, 20)


def test_inbetweening_again_keeps_the_pins_on_their_gaps(walked):
    keys = np.flatnonzero(walked.keys)
    a, b = int(keys[1]) + 1, int(keys[2]) + 1  # key to key, 1-based
    point = place(walked, "RWRIST", [a - 1])[0]
    out = pinned(walked, make(walked.skeleton, len(walked), "RWRIST", a, b, point))
    made, _ = live.interpolate(out, 2 * (np.diff(keys).max()))
    kf = np.flatnonzero(made.keys) + 1
    assert (made.pins[0].first, made.pins[0].last) == (kf[1], kf[2])
    assert not misses(made) or all(m.joint == "RWRIST" for m in misses(made))
    assert live.disagreement(made) is None


def test_retiming_a_key_moves_the_pins_and_layers_with_their_gaps(walked):
    from aohm.editor.commands import History, RetimeKeys
    from aohm.editor.session import Session
    from aohm.interp.layers import layer_of_edit, set_layers

    film = walked.copy()
    keys = np.flatnonzero(film.keys) + 1  # 1-based
    k1, k2, k3 = (int(x) for x in keys[2:5])
    point = place(film, "RWRIST", [k2 - 1])[0]
    set_pins(film, [make(film.skeleton, len(film), "RWRIST", k2, k3, point)])
    live.settle(film)
    before = film.load_frame(k2)
    after = before.copy()
    after.angles[film.skeleton.index["LSHOULDER"], 0] += 30
    set_layers(film, (layer_of_edit(film, "arm", before, after, k2, k2, k3, 2),))
    s = Session(film)
    History().push(RetimeKeys(s, [k2], 2))  # key k2 two frames later
    [pin], [lay] = s.film.pins, s.film.layers
    assert (pin.first, pin.last) == (k2 + 2, k3)
    assert (lay.first, lay.last) == (k2 + 2, k3) and list(lay.key_frames) == [k2 + 1]
    assert not misses(s.film) and live.disagreement(s.film) is None


def test_a_released_contact_is_not_held_and_holding_it_again_gives_the_frames_back(walked):
    from aohm.interp.pins import automatic_contacts
    from aohm.model.pins import make_release

    film = walked.copy()
    film.baked[:] = False  # evaluated gaps: stage 2's own
    live.evaluate(film)
    a, b, name, end = automatic_contacts(film)[1]
    joint = film.skeleton.names[end]
    out = film.copy()
    set_pins(out, [make_release(out.skeleton, len(out), joint, a, b)])
    live.settle(out)
    assert (a, b, name, end) not in automatic_contacts(out)
    # the independent judge: the same gaps inbetweened with that contact never held
    from aohm.interp.contacts import contacts
    from aohm.interp.pipeline import inbetween

    kf = np.flatnonzero(film.keys)
    rel = np.zeros((len(kf) - 1, len(contacts(film.skeleton))), bool)
    g = int(np.searchsorted(kf, a - 1))
    rel[g, [c.limb.end for c in contacts(film.skeleton)].index(end)] = True
    s = film.inbetweening
    from aohm.model.gaps import MODES

    assert (film.mode[kf[:-1]] == film.mode[kf[0]]).all()
    made, _ = inbetween(
        film,
        None,
        MODES[int(film.mode[kf[0]])],
        tension=film.tcb[kf, 0],
        continuity=film.tcb[kf, 1],
        bias=film.tcb[kf, 2],
        plant_tolerance=s.contact,
        floor=s.floor,
        clamp=s.clamp,
        released=rel,
    )
    p_made = forward(film.skeleton, made.roots, made.angles).positions
    p_out = forward(film.skeleton, out.roots, out.angles).positions
    assert np.abs(p_made - p_out).max() <= 1e-6
    assert live.disagreement(out) is None
    set_pins(out, ())
    live.settle(out)
    assert np.abs(out.angles - film.angles).max() <= 1e-9


def test_a_release_round_trips_through_the_file(walked, tmp_path):
    from aohm.model.pins import make_release

    out = pinned(walked, make_release(walked.skeleton, len(walked), "RANKLE", 1, 5))
    text = film_text(out)
    assert "RANKLE 1 5 release" in text
    back = parse_film(text, path="r.film")
    assert back.pins[0].release and back.pins[0].same(out.pins[0])
