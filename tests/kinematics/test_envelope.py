"""The reach envelope: its volume against a Monte-Carlo estimate, every in-limit end
inside it, every point inside reached by an in-limit state, points outside refused by
``aohm position``, the margin, and a joint that ends no limb refused."""

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.figure import default_skeleton
from aohm.kinematics.envelope import EnvelopeError, envelope_of, fibonacci_directions
from aohm.kinematics.fk import forward
from aohm.kinematics.reach import reach_batch
from aohm.model.pose import Pose, joint_limit_mask, limit_mask, random_in_limit_states

LIMBS = ["RWRIST", "LANKLE"]


@pytest.fixture(scope="module")
def sk():
    return default_skeleton()


def limb_states(sk, limb, body, count, rng):
    """``count`` poses of ``body`` whose upper and middle joints take random in-limit states,
    drawn uniformly over all angles (the whole patch, the whole twist range) and kept when the
    model's limit test passes them."""
    angles = np.broadcast_to(body.angles, (count, len(sk), 3)).copy()
    for j in (limb.upper, limb.middle):
        got = np.zeros((0, 3))
        while len(got) < count:
            trial = np.broadcast_to(sk.rest_state[j], (4 * count, 3)).copy()
            free = sk.free[j]
            lo, hi = np.array([-180.0, -180, -180]), np.array([180.0, 180, 180])
            lo[0] = 0.0 if not sk.flexion[j] else -180.0
            trial[:, free] = rng.uniform(lo[free], hi[free], (len(trial), int(free.sum())))
            got = np.concatenate([got, trial[joint_limit_mask(sk, j, trial)]])
        angles[:, j] = got[:count]
    return angles


@pytest.mark.parametrize("joint", LIMBS)
def test_volume_agrees_with_a_monte_carlo_estimate(sk, joint):
    env = envelope_of(sk, joint)
    far = env.reach[1]
    rng = np.random.default_rng(11)
    n = 100_000
    # uniform in the ball of the limb's full stretch (the envelope lies inside it)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    pts = d * (far * rng.uniform(0, 1, n) ** (1 / 3))[:, None]
    hit = env.contains_local(pts)
    estimate = hit.mean() * 4 / 3 * np.pi * far**3
    sigma = np.sqrt(hit.mean() * (1 - hit.mean()) / n) * 4 / 3 * np.pi * far**3
    assert sigma < 0.005 * estimate  # the estimate itself is good to well under the 2 %
    assert abs(env.volume - estimate) < 0.02 * estimate


@pytest.mark.parametrize("joint", LIMBS)
def test_every_sampled_in_limit_end_lies_inside(sk, joint):
    env = envelope_of(sk, joint)
    rng = np.random.default_rng(5)
    for body_seed in range(3):
        body = Pose(
            rng.uniform(-30, 30, 3) + [0, 100, 0], random_in_limit_states(sk, 1, np.random.default_rng(body_seed))[0]
        )
        angles = limb_states(sk, env.limb, body, 3000, rng)
        assert limit_mask(sk, angles).all()
        ends = forward(sk, np.broadcast_to(body.root, (len(angles), 3)), angles).positions[:, env.limb.end]
        assert env.contains(sk, body, ends).all()
        lo, hi = env.bounds(sk, body)
        assert (ends >= lo - 0.2).all() and (ends <= hi + 0.2).all()  # the box of the sampled shell


@pytest.mark.parametrize("joint", LIMBS)
def test_every_point_inside_is_reached_in_limits(sk, joint):
    env = envelope_of(sk, joint)
    body = Pose.initial(sk)
    rng = np.random.default_rng(8)
    far = env.reach[1]
    r, o = env.placement(sk, body)
    local = rng.uniform(-far, far, (3000, 3))
    inside = env.contains_local(local)
    goals = (local @ r.T + o)[inside][:400]
    angles, ok, _ = reach_batch(sk, body.root, body.angles, joint, goals)
    assert ok.all()
    got = forward(sk, np.broadcast_to(body.root, (len(goals), 3)), angles).positions[:, env.limb.end]
    assert np.abs(got - goals).max() < 1e-6
    assert limit_mask(sk, angles).all()
    # and outside: no in-limit state is found
    _, ok, _ = reach_batch(sk, body.root, body.angles, joint, (local @ r.T + o)[~inside][:400])
    assert not ok.any()


def test_points_outside_are_refused_by_position(sk, capsys):
    env = envelope_of(sk, "RWRIST")
    body = Pose.initial(sk)
    near, far = env.reach
    r, o = env.placement(sk, body)
    # within the limb's length range, so the joint limits are what refuse them
    rng = np.random.default_rng(2)
    dirs = fibonacci_directions(500)
    dist = rng.uniform(near + 1, far - 1, len(dirs))
    local = dirs * dist[:, None]
    inside = env.contains_local(local)
    outside = (local @ r.T + o)[~inside][:6]
    assert len(outside) == 6
    for goal in outside:
        code = main(["position", "--joint", "RWRIST", "--goal", *map(str, goal)])
        assert code == 3
    for goal in (local @ r.T + o)[inside][:3]:
        assert main(["position", "--joint", "RWRIST", "--goal", *map(str, goal)]) == 0
    capsys.readouterr()


def test_margin_is_the_distance_to_the_boundary(sk):
    env = envelope_of(sk, "RWRIST")
    pose = Pose.initial(sk)
    limb = env.limb
    pose.angles[limb.middle, 0] = 70.0  # the elbow bent: the wrist well inside
    pose.angles[limb.upper] = [80.0, 150.0, 10.0]
    m = env.margin(sk, pose)
    assert m > 1.0
    end = forward(sk, pose.root, pose.angles).positions[limb.end]
    rng = np.random.default_rng(4)
    d = rng.normal(size=(4000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    assert env.contains(sk, pose, end + d * (0.97 * m * rng.uniform(0, 1, 4000) ** (1 / 3))[:, None]).all()
    assert not env.contains(sk, pose, end + d * (1.05 * m + 0.3)).all()


def test_a_joint_that_ends_no_limb_is_refused(sk, capsys):
    with pytest.raises(EnvelopeError, match="not the end of a two-segment limb"):
        envelope_of(sk, "RELBOW")
    code = main(["envelope", "data/joint.file", "--joint", "NECK"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_cli_json_shape(sk, capsys):
    import json

    from aohm import DATA_DIR

    code = main(["envelope", str(DATA_DIR / "joint.file"), "--joint", "LANKLE", "--json"])
    rep = json.loads(capsys.readouterr().out)
    assert code == 0 and rep["joint"] == "LANKLE"
    env = envelope_of(sk, "LANKLE")
    assert rep["volume_cm3"] == pytest.approx(env.volume, abs=1e-3)
    lo, hi = np.array(rep["bounds"])
    assert (lo < hi).all() and rep["margin_cm"] >= 0 and rep["inside"]


@pytest.mark.parametrize("joint", LIMBS)
def test_the_quadrature_has_converged(sk, joint):
    from aohm.kinematics.envelope import envelope_volume

    env = envelope_of(sk, joint)
    finer = envelope_volume(env.limb, directions=2400, samples=20)
    assert abs(env.volume - finer) < 0.005 * finer
