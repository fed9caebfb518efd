"""The goal-directed WALK: key-frames of a walk from steps, step length, height and cadence."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward
from aohm.model.pose import Pose, limit_mask
from aohm.motion.command import apply_command
from aohm.motion.library import load_library
from aohm.motion.walk import PHASES, WalkError, plan_walk, walk


def _feet(skeleton, film):
    posed = forward(skeleton, film.roots, film.angles)
    ankles = {s: posed.positions[:, skeleton.index[f"{s}ANKLE"]] for s in "RL"}
    toes = {s: posed.effectors[:, skeleton.effector_names.index(f"{s}ANKLE.end")] for s in "RL"}
    return ankles, toes


def _stance_spread(skeleton, plan, film=None, frames=None):
    """Largest movement of the planted ankle over each stance phase (contact → high point)."""
    film = film or plan.keys
    ankles, _ = _feet(skeleton, film)
    at = (plan.frames - 1) if frames is None else frames
    worst = 0.0
    for k in range(len(plan.footholds) - 1):
        rows = np.arange(at[4 * k], at[4 * k + 3] + 1) if film is not plan.keys else np.arange(4 * k, 4 * k + 4)
        a = ankles[plan.stance[4 * k]][rows]
        worst = max(worst, float(np.linalg.norm(a - plan.footholds[k], axis=1).max()))
    return worst


def test_four_steps_of_60_advance_240_plant_the_stance_ankle_and_stay_in_limits(skeleton):
    plan = plan_walk(skeleton, steps=4, step_length=60)
    keys = plan.keys
    advance = np.linalg.norm((keys.roots[-1] - keys.roots[0])[[0, 2]])
    assert advance == pytest.approx(240, rel=0.02)
    assert len(keys) == 17 and plan.phases[:5] == [*PHASES, "contact"]
    assert _stance_spread(skeleton, plan) <= 0.5
    assert limit_mask(skeleton, keys.angles).all()
    # the planted feet are step-length apart along the walk, alternating right and left
    assert np.allclose(np.diff(plan.footholds[:, 2]), 60)
    assert np.allclose(plan.footholds[::2, 0], -9) and np.allclose(plan.footholds[1::2, 0], 9)


def test_swing_foot_clears_the_ground_by_the_step_height_at_passing(skeleton):
    for h in (5.0, 10.0, 15.0):
        plan = plan_walk(skeleton, steps=2, step_height=h)
        _, toes = _feet(skeleton, plan.keys)
        ankles, _ = _feet(skeleton, plan.keys)
        for k, ph in enumerate(plan.phases):
            swing = "L" if plan.stance[k] == "R" else "R"
            lowest = min(toes[swing][k, 1], ankles[swing][k, 1])
            if ph == "passing":
                assert lowest == pytest.approx(h, abs=1e-3)
            assert lowest >= -1e-6  # never through the ground
            assert toes[plan.stance[k]][k, 1] == pytest.approx(0, abs=1e-6)  # stance foot flat


def test_swing_foot_rolls_on_its_planted_toe_at_contact_and_recoil(skeleton):
    plan = plan_walk(skeleton, steps=3)
    _, toes = _feet(skeleton, plan.keys)
    for k in range(1, 3):
        trailing = plan.stance[4 * (k - 1)]  # last step's stance foot
        toe = toes[trailing][[4 * k, 4 * k + 1]]
        assert np.allclose(toe, toes[trailing][4 * k - 1], atol=1e-6)  # the toe does not move


def test_key_times_come_from_the_cadence(skeleton):
    plan = plan_walk(skeleton, steps=4, cadence=100, fps=25)
    assert plan.seconds_per_step == pytest.approx(0.6)
    contacts = plan.frames[::4]
    assert np.array_equal(contacts, [1, 16, 31, 46, 61])  # 15 frames per step at 25 fps
    assert plan.times[-1] == pytest.approx(2.4)
    assert np.array_equal(plan.inbetweens, np.diff(plan.frames) - 1)
    slow = plan_walk(skeleton, steps=4, cadence=60, fps=30)
    assert np.array_equal(slow.frames[::4], [1, 31, 61, 91, 121])


def test_walk_film_plays_with_keys_at_their_times_and_feet_planted(skeleton):
    plan = plan_walk(skeleton)
    film = walk(skeleton)
    assert len(film) == plan.frames[-1]
    assert film.key_numbers == list(plan.frames)
    assert np.array_equal(film.angles[plan.frames - 1], plan.keys.angles)
    assert limit_mask(skeleton, film.angles).all()
    assert _stance_spread(skeleton, plan, film, plan.frames - 1) <= 0.5  # inbetweens too
    assert walk(skeleton, inbetween=False).key_numbers == list(range(1, 18))


def test_walk_starts_from_a_pose_place_and_facing(skeleton):
    lib, _ = load_library(user_path=False)
    start = apply_command(skeleton, Pose.initial(skeleton), lib.get("TURN-LEFT"), lib).pose
    start.root = start.root + [50.0, 0.0, -20.0]
    plan = plan_walk(skeleton, steps=2, step_length=50, start_pose=start)
    r = plan.keys.roots
    assert np.allclose(r[0, [0, 2]], [50, -20])
    assert np.allclose(r[-1] - r[0], [100, 0, 0], atol=1e-9)  # walks to its left: +X
    assert _stance_spread(skeleton, plan) <= 0.5


@pytest.mark.parametrize(
    "kw,msg",
    [
        ({"steps": 0}, "steps"),
        ({"steps": 2.5}, "steps"),
        ({"step_length": -1}, "step length"),
        ({"cadence": 0}, "cadence"),
        ({"step_height": float("nan")}, "step height"),
        ({"step_length": 150}, "leg"),
        ({"cadence": 2000}, "frame"),
    ],
)
def test_bad_walk_parameters_are_refused_with_a_message(skeleton, kw, msg):
    with pytest.raises(WalkError, match=msg):
        plan_walk(skeleton, **kw)


def test_walk_needs_a_human_figure(arm_skeleton):
    with pytest.raises(WalkError, match="human figure"):
        plan_walk(arm_skeleton)


@settings(max_examples=15, deadline=None)
@given(steps=st.integers(1, 5), length=st.floats(20, 90), height=st.floats(0, 20), cadence=st.floats(60, 140))
def test_any_walk_is_planted_advancing_and_in_limits_or_refused(skeleton, steps, length, height, cadence):
    try:
        plan = plan_walk(skeleton, steps, length, height, cadence)
    except WalkError:
        return
    keys = plan.keys
    assert np.linalg.norm(keys.roots[-1] - keys.roots[0]) == pytest.approx(steps * length, rel=1e-9)
    assert _stance_spread(skeleton, plan) <= 0.5
    assert limit_mask(skeleton, keys.angles).all()
    assert np.all(np.diff(plan.frames) >= 1)


def test_walk_films_carry_the_figure_reference_they_are_given(skeleton):
    plan = plan_walk(skeleton, 1, figure="/somewhere/joint.file")
    assert plan.keys.figure == "/somewhere/joint.file"
    assert walk(skeleton, 1, figure="embedded").figure == "embedded"
    assert walk(skeleton, 1, inbetween=False).figure == "default"


def test_a_figure_whose_ankle_has_no_tip_is_refused(skeleton):
    from dataclasses import replace

    from aohm.model.skeleton import Skeleton

    no_toe = Skeleton([replace(s, tip=None) if s.name == "LANKLE" else s for s in skeleton.specs])
    with pytest.raises(WalkError, match="LANKLE has no tip"):
        plan_walk(no_toe, 1)
