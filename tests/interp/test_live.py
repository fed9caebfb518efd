"""Live inbetweens: after any edit of a key, the film is what inbetweening its own keys with its
own settings gives, frame for frame (aohm.interp.live); undo gives the film back to the bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm import DATA_DIR
from aohm.editor import commands as C
from aohm.editor.pose_clipboard import MirrorPose
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.model.gaps import MODES, TANGENTS
from aohm.interp import inbetween, live
from aohm.io.film import load_film
from aohm.kinematics.fk import forward_film
from aohm.model.film import Film
from aohm.motion.library import load_library

FILMS = DATA_DIR.parent / "films"
#: world positions of every frame within this of the film's own evaluation (cm)
CM = 1e-9


def pose_pool():
    """Poses inside their limits: every frame of the shipped films."""
    pool = []
    for name in ("march", "wave-both", "reach-envelope", "walk"):
        f = load_film(FILMS / f"{name}.film")
        pool += [f.load_frame(n) for n in range(1, len(f) + 1)]
    return pool


POOL = pose_pool()


def live_film(skeleton, rng, keys: int) -> Film:
    """A film of ``keys`` key poses from the pool at random spacing, evaluated (nothing baked)."""
    poses = [POOL[int(i)] for i in rng.choice(len(POOL), keys, replace=False)]
    gaps = rng.integers(0, 7, keys - 1)
    frames = []
    for k, p in enumerate(poses):
        frames.append((p, True))
        if k < keys - 1:
            frames += [(p, False)] * int(gaps[k])
    film = Film(
        skeleton,
        np.array([p.root for p, _ in frames]),
        np.array([p.angles for p, _ in frames]),
        np.array([k for _, k in frames]),
        baked=np.zeros(len(frames), bool),
    )
    return live.evaluate(film)


def world(film: Film) -> np.ndarray:
    return forward_film(film).positions


def assert_follows_its_keys(film: Film) -> None:
    """Every frame is where its keys and settings put it (within CM), and nothing is stale."""
    assert film.stale is None
    fresh = live.evaluated(film)
    assert np.abs(world(fresh) - world(film)).max(initial=0.0) <= CM


LIBRARY, _ = load_library()
EDITS = ("rotate", "paste", "mirror", "command", "position", "insert", "delete", "retime", "unkey", "save", "copy")


def edit(s: Session, kind: str, rng) -> C.Command:
    """One edit of the kind an animator makes, at a random frame (the frame is shown first)."""
    film = s.film
    n = len(film)
    s.go_to(int(rng.integers(1, n + 1)))
    keys = film.key_numbers
    if kind == "rotate":  # a slider, a spin box, a curve drag: one degree of freedom
        return C.RotateJoint(s, "RELBOW", "θ", float(rng.uniform(0, 140)), stop_at_limit=True)
    if kind == "paste":
        p = POOL[int(rng.integers(len(POOL)))]
        return C.PoseEdit(s, p.copy(), "paste pose")
    if kind == "mirror":
        return MirrorPose(s)
    if kind == "command":
        return C.ApplyMenuCommand(s, str(rng.choice(["RAISE-ARMS", "BOW", "WAVE-RIGHT", "STEP-RIGHT"])), LIBRARY)
    if kind == "position":  # a drag of the wrist in a view
        goal = s.posed().positions[s.skeleton.joint_index("RWRIST")] + rng.uniform(-15, 15, 3)
        return C.PositionJoint(s, "RWRIST", goal, best_effort=True)
    if kind == "insert":
        return C.InsertFrame(s, int(rng.integers(1, n + 2)))
    if kind == "delete":
        return C.DeleteFrames(s, int(rng.integers(1, n + 1)))
    if kind == "retime":
        return C.RetimeKeys(s, [int(rng.choice(keys))], int(rng.integers(-4, 5)) or 1)
    if kind == "unkey":
        return C.SetKey(s, int(rng.choice(keys)), False)
    if kind == "copy":
        return C.CopyFrame(s, int(rng.integers(1, n + 1)), int(rng.integers(1, n + 2)))
    return C.SaveFrame(s, s.current)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.lists(st.sampled_from(EDITS), min_size=1, max_size=5))
def test_after_any_edit_the_film_is_its_keys_inbetweened(skeleton, seed, kinds):
    rng = np.random.default_rng(seed)
    s = Session(live_film(skeleton, rng, int(rng.integers(3, 7))))
    h = C.History()
    states = [s.film.copy()]
    for kind in kinds:
        try:
            cmd = edit(s, kind, rng)
        except AohmError:
            continue  # refused (a key that cannot move there, ...): nothing changed
        if len(s.film.key_numbers) == 1 and kind == "unkey":
            continue
        h.push(cmd)
        if s.film.keys.any():
            assert_follows_its_keys(s.film)
        states.append(s.film.copy())
    # undo gives back every state to the bit, redo the same
    for want in reversed(states[:-1]):
        if h.undo() is None:
            break
        _same_bits(s.film, want)


def _same_bits(a: Film, b: Film) -> None:
    assert len(a) == len(b)
    for name in Film.PER_FRAME:
        x, y = getattr(a, name), getattr(b, name)
        assert x.tobytes() == y.tobytes(), name


def test_an_edit_of_a_key_reaches_two_gaps_either_side_and_no_further(skeleton):
    rng = np.random.default_rng(3)
    film = live_film(skeleton, rng, 8)
    s = Session(film)
    kf = np.flatnonzero(film.keys)
    k = 4
    before = s.film.copy()
    s.go_to(int(kf[k]) + 1)
    C.History().push(C.RotateJoint(s, "RELBOW", "θ", 120.0, stop_at_limit=True))
    changed = np.flatnonzero(np.abs(s.film.angles - before.angles).max(axis=(1, 2)) > 0)
    # gaps k-2 .. k+1: from key k-2 to key k+2, and the tangents reach no further
    assert changed.min() > kf[k - 2] and changed.max() < kf[k + 2]
    assert (changed < kf[k - 1]).any() and (changed > kf[k + 1]).any()


def test_editing_a_key_after_inter_pol_moves_its_neighbours(skeleton):
    """The reported defect: a key set from 40° to 140° left frame 17 at 42.2°."""
    rng = np.random.default_rng(5)
    s = Session(live_film(skeleton, rng, 4))
    h = C.History()
    h.push(C.Interpolate(s, 6))
    key = s.film.key_numbers[1]
    s.go_to(key)
    before = s.film.angles[key - 2].copy(), s.film.angles[key].copy()
    h.push(C.RotateJoint(s, "RELBOW", "θ", 140.0, stop_at_limit=True))
    j = skeleton.joint_index("RELBOW")
    assert s.film.angles[key - 1, j, 0] == 140.0
    assert s.film.angles[key - 2, j, 0] != before[0][j, 0] and s.film.angles[key, j, 0] != before[1][j, 0]
    assert_follows_its_keys(s.film)


def test_whole_film_evaluation_equals_the_inbetweener_on_its_keys(skeleton):
    """The evaluation is the two-stage inbetweener, not a copy of it: the same frames as
    ``inbetween`` on the key-frames alone at the film's spacing."""
    rng = np.random.default_rng(11)
    film = live_film(skeleton, rng, 6)
    idx = np.flatnonzero(film.keys)
    made, _ = inbetween(film.take(idx), np.diff(idx) - 1)
    assert np.abs(world(made) - world(film)).max() <= CM


# --- keys per joint --------------------------------------------------------------------------
def test_an_arm_on_its_own_timing_passes_its_keys_and_leaves_the_legs_alone(skeleton):
    rng = np.random.default_rng(7)
    a, b = POOL[10], POOL[40]
    film = Film(
        skeleton,
        np.array([a.root] * 30),
        np.array([a.angles] * 30),
        np.r_[True, [False] * 28, True],
        baked=np.zeros(30, bool),
    )
    film.save_frame(b, 30)
    live.evaluate(film)
    plain = film.copy()
    arm = [skeleton.joint_index(n) for n in ("RSHOULDER", "RELBOW", "RWRIST")]
    targets = {}
    for f in (12, 18, 24):
        p = film.load_frame(f)
        p.angles[skeleton.joint_index("RELBOW"), 0] = float(rng.uniform(20, 130))
        film.key_joints(f, arm, p)
        targets[f] = p.angles[arm].copy()
    live.settle(film)
    for f, want in targets.items():
        assert np.array_equal(film.angles[f - 1, arm], want)
    legs = [skeleton.joint_index(n) for n in ("LHIP", "LKNEE", "LANKLE", "RHIP", "RKNEE", "RANKLE")]
    assert np.abs(film.angles[:, legs] - plain.angles[:, legs]).max() <= 1e-9
    assert np.abs(film.roots - plain.roots).max() <= 1e-9
    # the arm between its keys follows a curve through them, not the whole keys' curve
    assert np.abs(film.angles[14, arm] - plain.angles[14, arm]).max() > 1e-3
    assert film.joint_key_numbers() == {n: [12, 18, 24] for n in ("RSHOULDER", "RELBOW", "RWRIST")}
    assert_follows_its_keys(film)


def test_key_changed_joints_keys_only_what_the_edit_touched(skeleton):
    s = Session(live_film(skeleton, np.random.default_rng(2), 3))
    s.key_changed_only = True
    inb = int(np.flatnonzero(~s.film.keys)[0]) + 1
    s.go_to(inb)
    C.History().push(C.RotateJoint(s, "LELBOW", "θ", 90.0, stop_at_limit=True))
    assert not s.film.is_key(inb)
    assert s.film.joint_key_numbers() == {"LELBOW": [inb]}
    assert s.film.angles[inb - 1, skeleton.joint_index("LELBOW"), 0] == 90.0
    assert_follows_its_keys(s.film)


# --- baked frames: films saved before keys were live ------------------------------------------
@pytest.mark.parametrize("name", sorted(p.stem for p in FILMS.glob("*.film")))
def test_every_shipped_film_opens_with_every_frame_as_saved(name):
    path = FILMS / f"{name}.film"
    film = load_film(path)
    # the numbers of the file, read independently of the film reader
    rows = [line.split() for line in path.read_text().splitlines() if line[:2] in ("K ", "I ")]
    raw = np.array([[float(x) for x in r[1:]] for r in rows])
    j = len(film.skeleton)
    want = forward_film(Film(film.skeleton, raw[:, :3], raw[:, 3 : 3 + 3 * j].reshape(-1, j, 3))).positions
    assert np.abs(world(film) - want).max() <= CM
    # a film saved before keys were live keeps its inbetweens baked; a live one (format 3) has
    # them evaluated from its keys
    live_file = path.read_text().startswith("AOHM-FILM 3")
    assert film.baked.tolist() == [r[0] == "I" and not live_file for r in rows]
    assert live.disagreement(film) is None


def test_a_key_edited_beside_baked_frames_evaluates_only_its_own_gaps(skeleton):
    film = load_film(FILMS / "march.film")
    s = Session(film)
    kf = np.flatnonzero(film.keys)
    s.go_to(int(kf[3]) + 1)
    C.History().push(C.RotateJoint(s, "RELBOW", "θ", 100.0, stop_at_limit=True))
    baked_gaps = [bool(s.film.baked[kf[g] + 1 : kf[g + 1]].all()) for g in range(len(kf) - 1)]
    assert baked_gaps == [g not in (2, 3) for g in range(len(kf) - 1)]
    assert not s.film.baked[kf[2] + 1 : kf[4]].any()
    assert_follows_its_keys(s.film)


@pytest.mark.parametrize("name", ["march-v2", "capture-v2", "wave-both-v1"])
def test_films_of_the_last_two_versions_open_as_saved_and_save_as_the_current(tmp_path, name):
    from aohm.io.film import FILM_VERSION, save_film

    path = Path(__file__).resolve().parents[1] / "data" / "film-versions" / f"{name}.film"
    film = load_film(path)
    rows = [line.split() for line in path.read_text().splitlines() if line[:2] in ("K ", "I ")]
    raw = np.array([[float(x) for x in r[1:]] for r in rows])
    j = len(film.skeleton)
    shifts = None
    if film.shifts is not None:  # the sliding joints' columns, in the file's 'shifts' order
        moving = np.flatnonzero(film.skeleton.translating)
        shifts = np.zeros((len(raw), j, 3))
        shifts[:, moving] = raw[:, 3 + 3 * j :].reshape(len(raw), len(moving), 3)
    want = forward_film(
        Film(film.skeleton, raw[:, :3], raw[:, 3 : 3 + 3 * j].reshape(-1, j, 3), shifts=shifts)
    ).positions
    assert np.abs(world(film) - want).max() <= CM
    save_film(film, tmp_path / "again.film")
    again = load_film(tmp_path / "again.film")
    assert (tmp_path / "again.film").read_text().startswith(f"AOHM-FILM {FILM_VERSION}\n")
    _same_bits(again, film)


def test_an_edit_of_a_frame_holding_joints_own_keys_keeps_them_own(skeleton):
    """A curve drag (or a spin box) on a joint's own key moves that key; the frame does not
    become a whole key."""
    s = Session(live_film(skeleton, np.random.default_rng(4), 3))
    inb = int(np.flatnonzero(~s.film.keys)[0]) + 1
    s.film.key_joints(inb, [skeleton.joint_index("RELBOW")])
    live.settle(s.film)
    s.go_to(inb)
    C.History().push(C.RotateJoint(s, "RELBOW", "θ", 100.0, stop_at_limit=True))
    C.History().push(C.RotateJoint(s, "RKNEE", "θ", 20.0, stop_at_limit=True))
    assert not s.film.is_key(inb)
    assert s.film.joint_key_numbers() == {"RELBOW": [inb], "RKNEE": [inb]}
    assert_follows_its_keys(s.film)


def _spans(monkeypatch):
    """Record how ``settle`` evaluates every window: True for the whole inbetweener, False for
    stage 1 alone, or the names of the only joints whose stage 1 it computes."""
    calls = []
    real, alone = live.span, live.stage_one

    def span(part, whole, stage2=True, wanted=None):
        calls.append(stage2)
        return real(part, whole, stage2, wanted)

    def stage_one(part, whole, joints):
        calls.append(tuple(part.skeleton.names[j] for j in joints))
        return alone(part, whole, joints)

    monkeypatch.setattr(live, "span", span)
    monkeypatch.setattr(live, "stage_one", stage_one)
    return calls


def test_an_arm_edit_at_a_key_runs_stage_1_of_the_arm_alone_and_gives_the_same_frames(skeleton, monkeypatch):
    s = Session(live_film(skeleton, np.random.default_rng(8), 6))
    key = s.film.key_numbers[2]
    s.go_to(key)
    calls = _spans(monkeypatch)
    C.History().push(C.RotateJoint(s, "RELBOW", "θ", 95.0, stop_at_limit=True))
    assert calls == [("RELBOW",)]
    assert_follows_its_keys(s.film)
    # a leg is seen by stage 2: the whole inbetweener runs
    calls.clear()
    C.History().push(C.RotateJoint(s, "RKNEE", "θ", 25.0, stop_at_limit=True))
    assert calls == [True]
    assert_follows_its_keys(s.film)


def test_an_arm_whose_hand_stage_2_holds_is_evaluated_with_stage_2(skeleton, monkeypatch):
    """A bent knee moves no hand: the hands are held between the two keys. An elbow edit then
    lets the right hand go, which stage 2 must see."""
    a = POOL[12].copy()
    b = a.copy()
    b.angles[skeleton.joint_index("RKNEE"), 0] = 30.0
    film = Film(
        skeleton,
        np.array([a.root] * 7 + [b.root] * 7 + [a.root]),
        np.array([a.angles] * 7 + [b.angles] * 7 + [a.angles]),
        np.r_[True, [False] * 6, True, [False] * 6, True],
        baked=np.zeros(15, bool),
    )
    live.evaluate(film)
    s = Session(film)
    s.go_to(8)
    calls = _spans(monkeypatch)
    C.History().push(
        C.RotateJoint(s, "RELBOW", "θ", float(a.angles[skeleton.joint_index("RELBOW"), 0]) + 40.0, stop_at_limit=True)
    )
    assert calls == [True]
    assert_follows_its_keys(s.film)


def test_inter_pol_of_a_film_with_joints_own_keys_moves_them_with_their_gap(skeleton):
    film = live_film(skeleton, np.random.default_rng(9), 3)
    kf = np.flatnonzero(film.keys)
    f = int(kf[0]) + max(1, (int(kf[1]) - int(kf[0])) // 2)  # inside the first gap
    assert f < kf[1], "the drawn film has an inbetween in its first gap"
    j = skeleton.joint_index("LELBOW")
    film.key_joints(f + 1, [j], film.load_frame(f + 1))
    film.angles[f, j, 0] = 77.0
    live.settle(film)
    out, _ = live.interpolate(film, 9)
    new_kf = np.flatnonzero(out.keys)
    assert list(np.diff(new_kf)) == [10, 10]
    (frame,) = out.joint_key_numbers()["LELBOW"]
    # a third of the way through stays a third of the way through (rounded)
    want = new_kf[0] + round((f - kf[0]) * 10 / (kf[1] - kf[0]))
    assert frame - 1 == want and out.angles[frame - 1, j, 0] == 77.0
    assert_follows_its_keys(out)


def test_each_gap_is_evaluated_in_its_own_mode(skeleton):
    film = live_film(skeleton, np.random.default_rng(10), 4)
    kf = np.flatnonzero(film.keys)
    film.mode[kf[1]] = 0  # the middle gap linear (eq. 5), the others spline
    film.mark(int(kf[1]))
    live.settle(film)
    linear, _ = inbetween(film.take(kf), np.diff(kf) - 1, "linear")
    spline, _ = inbetween(film.take(kf), np.diff(kf) - 1, "spline")
    middle = slice(kf[1] + 1 - kf[0], kf[2] - kf[0])
    first = slice(1, kf[1] - kf[0])
    ours = world(film.take(slice(kf[0], kf[-1] + 1)))
    assert np.abs(ours[middle] - world(linear)[middle]).max() <= CM
    assert np.abs(ours[first] - world(spline)[first]).max() <= CM


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.lists(st.integers(1, 17), min_size=1, max_size=4, unique=True), st.booleans())
def test_one_joints_stage_1_alone_equals_its_columns_of_the_whole_stage_1(skeleton, seed, joints, mixed):
    """The slider path (``settle`` told an arm that stage 2 cannot see) computes the told joints'
    stage 1 and joint-limit correction alone; those columns equal the whole inbetweener's with
    stage 2 off, in every mode, with ease and every tangent type — each joint's stage 1 is its own."""
    rng = np.random.default_rng(seed)
    film = live_film(skeleton, rng, 5)
    kf = np.flatnonzero(film.keys)
    if mixed:  # gaps in different modes, eased, with tension
        film.mode[kf[:-1]] = rng.integers(0, len(MODES), len(kf) - 1)
        film.ease[kf[:-1]] = rng.uniform(0, 0.5, (len(kf) - 1, 2))
        film.tcb[kf] = rng.uniform(-0.5, 0.5, (len(kf), 3))
        film.tangent[kf] = rng.integers(0, len(TANGENTS), len(kf))  # auto, linear, flat, free, stepped
    part = film.take(slice(int(kf[0]), int(kf[-1]) + 1))
    cols = np.array(joints)
    _, whole, _ = live.span(part, film, stage2=False)
    alone = live.stage_one(part, film, cols)
    assert np.abs(alone[:, cols] - whole[:, cols]).max() <= 1e-9
    others = np.setdiff1d(np.arange(len(skeleton)), cols)
    assert np.array_equal(alone[:, others], part.angles[:, others])


@pytest.mark.parametrize("delta", [-6, 5])
def test_retiming_a_key_keeps_the_joints_own_keys_in_its_gaps_in_proportion(skeleton, delta):
    """A joint keyed on its own timing inside a retimed gap keeps its key: at the same fraction
    of the gap (rounded), holding the same value, and the film follows its keys."""
    a, b, c = POOL[10], POOL[40], POOL[25]
    film = Film(
        skeleton,
        np.array([a.root] * 41),
        np.array([a.angles] * 41),
        np.r_[True, [False] * 19, True, [False] * 19, True],
        baked=np.zeros(41, bool),
    )
    film.save_frame(b, 21)
    film.save_frame(c, 41)
    live.evaluate(film)
    elbow = skeleton.joint_index("RELBOW")
    for f, value in ((8, 30.0), (31, 110.0)):  # one own key in each gap of key 21
        p = film.load_frame(f)
        p.angles[elbow, 0] = value
        film.key_joints(f, [elbow], p)
    live.settle(film)
    s = Session(film)
    C.History().push(C.RetimeKeys(s, [21], delta))
    new = 21 + delta
    want = [1 + round(7 * (new - 1) / 20), new + round(10 * (41 - new) / 20)]
    assert s.film.joint_key_numbers() == {"RELBOW": want}
    assert [float(s.film.angles[f - 1, elbow, 0]) for f in want] == [30.0, 110.0]
    assert_follows_its_keys(s.film)


@pytest.mark.parametrize("side", ["lead", "tail"])
def test_a_joints_own_keys_before_the_first_or_after_the_last_whole_key_do_not_pop(skeleton, side):
    """Frames before the first whole key (after the last) hold it; a joint keyed on its own
    there goes smoothly from its own keys to the whole key and holds beyond its outermost one,
    where held frames with a lone own key among them would jump to it and back."""
    a, b = POOL[10], POOL[40]
    film = Film(
        skeleton,
        np.array([a.root] * 40),
        np.array([a.angles] * 40),
        np.r_[[False] * 10, True, [False] * 18, True, [False] * 10],
        baked=np.zeros(40, bool),
    )
    film.save_frame(b, 30)
    live.evaluate(film)
    elbow = skeleton.joint_index("RELBOW")
    own = (3, 6) if side == "lead" else (34, 38)
    for f, value in zip(own, (40.0, 100.0)):
        p = film.load_frame(f)
        p.angles[elbow, 0] = value
        film.key_joints(f, [elbow], p)
    live.settle(film)
    curve = film.angles[:, elbow, 0]
    key = 10 if side == "lead" else 29  # 0-based whole key beside them
    lo, hi = (own[0] - 1, key) if side == "lead" else (key, own[-1] - 1)
    steps = np.abs(np.diff(curve[lo : hi + 1]))
    # the 60° between the own keys is spread over their three frames, never taken in one
    assert steps.max() < 0.5 * abs(100.0 - 40.0)
    outside = np.arange(0, lo) if side == "lead" else np.arange(hi + 1, 40)
    assert np.all(curve[outside] == curve[lo if side == "lead" else hi])
    assert_follows_its_keys(film)
