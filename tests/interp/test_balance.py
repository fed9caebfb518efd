"""The centre of mass and balance: de Leva's table, computed here on its own from the
default figure's named points, against ``aohm.interp.balance``; reaching moves it; a lean past
the toes is flagged; ``aohm com`` and ``aohm pose --json``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.cli import main
from aohm.interp.balance import centre_of_mass, convex_hull, signed_distance
from aohm.interp.check import check_film, summary
from aohm.kinematics.fk import forward, forward_pose, named_positions
from aohm.kinematics.support import on_supports
from aohm.model.film import Film
from aohm.model.pose import Pose, limit_mask
from aohm.motion.command import MenuCommand, apply_command
from aohm.motion.library import load_library
from aohm.motion.operations import Rotation

LIB, _ = load_library(user_path=False)

# de Leva (1996), male: (mass fraction, centre of mass from the first named end)
TABLE = {
    "head": (0.0694, 0.5002),
    "upper arm": (0.0271, 0.5772),
    "forearm": (0.0162, 0.4574),
    "hand": (0.0061, 0.7900),
    "thigh": (0.1416, 0.4095),
    "shank": (0.0433, 0.4395),
    "foot": (0.0137, 0.4415),
}
TRUNK = [(0.1596, 0.2999, 170.7), (0.1633, 0.4502, 215.5), (0.1117, 0.6115, 145.7)]  # upper, middle, lower


def _independent_com(p: dict) -> np.ndarray:
    """The default figure's centre of mass in an upright trunk pose, by hand from the table."""
    total = np.zeros(3)
    head = p["NECK.end"] + TABLE["head"][1] * (p["THROAT"] - p["NECK.end"])  # vertex → C7
    total += TABLE["head"][0] * head
    # the trunk: suprasternale (THROAT) down a straight line to the mid-hip
    top, mid_hip = p["THROAT"], 0.5 * (p["LHIP"] + p["RHIP"])
    length = (
        np.linalg.norm(p["THROAT"] - p["UPPERTORSO"])
        + np.linalg.norm(p["UPPERTORSO"] - p["WAIST"])
        + np.linalg.norm(p["WAIST"] - mid_hip)
    )
    down = (mid_hip - top) / np.linalg.norm(mid_hip - top)
    start = 0.0
    for mass, at, mm in TRUNK:
        part = length * mm / 531.9
        total += mass * (top + down * (start + at * part))
        start += part
    for s in "LR":
        for name, a, b in (
            ("upper arm", "SHOULDER", "ELBOW"),
            ("forearm", "ELBOW", "WRIST"),
            ("hand", "WRIST", "WRIST.end"),
            ("thigh", "HIP", "KNEE"),
            ("shank", "KNEE", "ANKLE"),
            ("foot", "ANKLE", "ANKLE.end"),
        ):
            mass, at = TABLE[name]
            total += mass * (p[s + a] + at * (p[s + b] - p[s + a]))
    return total


def test_the_table_sums_to_the_whole_body():
    assert sum(m for m, _ in TABLE.values()) * 2 - TABLE["head"][0] + sum(m for m, _, _ in TRUNK) == pytest.approx(
        1.0, abs=2e-4
    )


def test_the_rest_pose_centre_of_mass_agrees_with_the_table_within_a_millimetre(skeleton):
    pose = Pose.initial(skeleton)
    posed = forward_pose(skeleton, pose)
    mine = centre_of_mass(skeleton, posed)
    theirs = _independent_com(named_positions(skeleton, posed))
    assert np.linalg.norm(mine - theirs) <= 0.1
    assert 95 < mine[1] < 102 and abs(mine[0]) < 1e-9  # at the hips' height, on the midline


@pytest.mark.parametrize("turn", [0.0, 37.0, -90.0])
def test_anywhere_on_the_floor_the_centre_of_mass_moves_with_the_body(skeleton, turn):
    """The weights are fixed: turning and moving the whole body turns and moves the centre of mass."""
    pose = Pose.initial(skeleton)
    moved = pose.copy()
    moved.root = pose.root + np.array([12.0, 0.0, -7.0])
    moved.angles[0, 2] = turn
    c0 = centre_of_mass(skeleton, forward_pose(skeleton, pose)) - pose.root
    c1 = centre_of_mass(skeleton, forward_pose(skeleton, moved)) - moved.root
    # ψ turns about the vertical: compare horizontal distances and heights
    assert np.linalg.norm(c1[[0, 2]]) == pytest.approx(np.linalg.norm(c0[[0, 2]]), abs=1e-9)
    assert c1[1] == pytest.approx(c0[1], abs=1e-9)


def _both_arms_forward():
    return MenuCommand(
        "ARMS-FORWARD",
        False,
        [
            Rotation("RSHOULDER", 1, 26.57, False),
            Rotation("RSHOULDER", 2, -90.0, False),
            Rotation("RSHOULDER", 3, 26.57, False),
            Rotation("LSHOULDER", 1, 26.57, False),
            Rotation("LSHOULDER", 2, 90.0, False),
            Rotation("LSHOULDER", 3, -26.57, False),
        ],
    )


def test_reaching_both_arms_forward_moves_it_forward(skeleton):
    rest = Pose.initial(skeleton)
    r = apply_command(skeleton, rest, _both_arms_forward(), LIB)
    assert r.refused == []
    p = named_positions(skeleton, forward_pose(skeleton, r.pose))
    assert p["LWRIST"][2] > 40 and p["RWRIST"][2] > 40  # both arms forward
    before = centre_of_mass(skeleton, forward_pose(skeleton, rest))
    after = centre_of_mass(skeleton, forward_pose(skeleton, r.pose))
    assert after[2] > before[2] + 1.0 and abs(after[0]) < 1e-6
    # by as much as the arms' own mass moved forward: (upper arm + forearm + hand) × their shift
    arm = named_positions(skeleton, forward_pose(skeleton, rest))
    shift = sum(
        m * ((p[s + b] - p[s + a]) * at + p[s + a] - ((arm[s + b] - arm[s + a]) * at + arm[s + a]))[2]
        for s in "LR"
        for (m, at), a, b in (
            (TABLE["upper arm"], "SHOULDER", "ELBOW"),
            (TABLE["forearm"], "ELBOW", "WRIST"),
            (TABLE["hand"], "WRIST", "WRIST.end"),
        )
    )
    assert after[2] - before[2] == pytest.approx(shift, abs=1e-6)


def _lean_60(skeleton):
    """The trunk leaning 60° forward from the hips, the legs vertical and the feet planted where
    they stood, the arms hanging: the pelvis (WAIST) turned 60° forward, the hips turned back
    under it, the shoulders turned so the upper arms hang straight down."""
    rest = Pose.initial(skeleton)
    lean = rest.copy()
    lean.angles[skeleton.joint_index("WAIST")] = [60.0, 0.0, 0.0]
    lean.angles[skeleton.joint_index("LHIP")] = [22.5, 16.0, -5.0]
    lean.angles[skeleton.joint_index("RHIP")] = [22.5, -16.0, 5.0]
    lean.angles[skeleton.joint_index("LSHOULDER")] = [39.0, 142.0, 0.0]
    lean.angles[skeleton.joint_index("RSHOULDER")] = [39.0, -142.0, 0.0]
    return on_supports(skeleton, rest, lean, ("LANKLE", "RANKLE"))


def test_a_trunk_leaning_60_degrees_forward_with_the_feet_planted_is_flagged(skeleton):
    rest = Pose.initial(skeleton)
    lean = _lean_60(skeleton)
    assert limit_mask(skeleton, lean.angles).all()
    p = named_positions(skeleton, forward_pose(skeleton, lean))
    r = named_positions(skeleton, forward_pose(skeleton, rest))
    trunk = p["THROAT"] - p["WAIST"]
    assert np.degrees(np.arctan2(trunk[2], trunk[1])) == pytest.approx(60.0, abs=0.5)
    for s in "LR":
        thigh = p[s + "KNEE"] - p[s + "HIP"]
        assert np.degrees(np.arccos(-thigh[1] / np.linalg.norm(thigh))) < 1.0  # legs vertical
        assert np.allclose(p[s + "ANKLE.end"][[0, 2]], r[s + "ANKLE.end"][[0, 2]], atol=0.5)  # planted
        assert abs(p[s + "ANKLE.end"][1]) < 1e-6
        arm = p[s + "ELBOW"] - p[s + "SHOULDER"]
        assert np.degrees(np.arccos(-arm[1] / np.linalg.norm(arm))) < 1.0  # arms hanging
    held = Film(skeleton, np.stack([lean.root, lean.root]), np.stack([lean.angles, lean.angles]))
    report = check_film(held)
    kinds = {f.kind for k in report.keys for f in k.flags}
    assert kinds == {"balance"}
    assert any("out of balance" in line for line in summary(report))
    # and the upright stand, held, is in balance
    assert check_film(Film(skeleton, np.stack([rest.root, rest.root]), np.stack([rest.angles, rest.angles]))).clean


# --- the polygon -------------------------------------------------------------------------------


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31))
def test_signed_distance_of_random_points_from_random_hulls(seed):
    """Inside: negative, no further than the nearest edge; outside: positive, the distance to the
    nearest hull point, found here by dense sampling of the edges."""
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(int(rng.integers(3, 12)), 2)) * 20
    hull = convex_hull(pts)
    q = rng.normal(size=2) * 30
    d = signed_distance(q, hull)
    t = np.linspace(0, 1, 2001)[:, None]
    edges = np.concatenate([hull[i] + t * (hull[(i + 1) % len(hull)] - hull[i]) for i in range(len(hull))])
    nearest = np.min(np.linalg.norm(edges - q, axis=1))
    assert abs(abs(d) - nearest) < 0.05
    # inside by the winding of a counter-clockwise hull
    cross = [
        (hull[(i + 1) % len(hull)] - hull[i])[0] * (q - hull[i])[1]
        - (hull[(i + 1) % len(hull)] - hull[i])[1] * (q - hull[i])[0]
        for i in range(len(hull))
    ]
    assert (d < 0) == all(c >= 0 for c in cross)


# --- the commands ---------------------------------------------------------------------------------


def test_aohm_com_and_pose_give_the_centre_of_mass(skeleton, tmp_path, capsys, data_dir):
    assert main(["pose", str(data_dir / "joint.file"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    mine = centre_of_mass(skeleton, forward_pose(skeleton, Pose.initial(skeleton)))
    assert d["com"] == pytest.approx(list(mine))
    film = tmp_path / "kneel.film"
    assert main(["apply", str(data_dir / "joint.file"), "--command", "KNEEL", "--append", "-o", str(film)]) == 0
    capsys.readouterr()
    assert main(["com", str(film), "--json"]) == 0
    frames = json.loads(capsys.readouterr().out)["frames"]
    assert [f["frame"] for f in frames] == [1, 2]
    assert frames[0]["distance"] < 0 and len(frames[0]["support"]) >= 4  # standing: inside two feet
    kneel = frames[1]
    assert kneel["distance"] < 0  # on the knee and the foot
    xs = [p[1] for p in kneel["support"]]
    assert min(xs) < -40  # the knee and shin, behind
    assert main(["com", str(film)]) == 0
    assert "inside" in capsys.readouterr().out


def test_a_body_in_the_air_has_no_support(skeleton):
    p = Pose.initial(skeleton)
    p.root = p.root + np.array([0.0, 50.0, 0.0])
    posed = forward(skeleton, p.root[None], p.angles[None])
    from aohm.interp.balance import balance

    b = balance(skeleton, posed)
    assert len(b.polygons[0]) == 0 and np.isnan(b.distance[0])


CAPTURES = sorted((Path(__file__).resolve().parents[1] / "data" / "bvh").glob("*.bvh"))


@pytest.mark.parametrize("path", CAPTURES, ids=lambda p: p.name)
def test_a_captures_figure_is_mapped_by_structure(path):
    """Whatever its joints are called, a capture's figure gets every part of de Leva's table, two
    of each limb part, the whole mass, and a centre of mass about halfway up the body."""
    from aohm.interp.balance import DE_LEVA, mass_model
    from aohm.io.registry import load_any

    film = load_any(path)
    model = mass_model(film.skeleton)
    parts = [p[0] for p in model.parts]
    assert set(parts) == set(DE_LEVA)
    for limb in ("upper arm", "forearm", "hand", "thigh", "shin", "foot"):
        assert parts.count(limb) == 2
    assert sum(p[1] for p in model.parts) == pytest.approx(1.0, abs=2e-4)
    assert model.weights.sum() == pytest.approx(1.0)
    posed = forward(film.skeleton, film.roots[:1], film.angles[:1], None if film.shifts is None else film.shifts[:1])
    ys = np.concatenate([posed.positions[0, :, 1], posed.effectors[0, :, 1]])
    from aohm.interp.balance import centre_of_mass

    c = centre_of_mass(film.skeleton, posed)[0]
    assert 0.4 < (c[1] - ys.min()) / (ys.max() - ys.min()) < 0.62
