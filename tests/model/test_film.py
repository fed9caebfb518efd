import numpy as np
import pytest

from aohm.errors import FrameNumberError
from aohm.model import Film, Pose


def posed(skeleton, x):
    p = Pose.initial(skeleton)
    p.root[0] = x
    return p


@pytest.fixture
def film(skeleton):
    f = Film.single(skeleton, posed(skeleton, 0.0))
    for x in (1.0, 2.0, 3.0):
        f.save_frame(posed(skeleton, x))
    return f


def xs(f):
    return f.roots[:, 0].tolist()


def test_save_load_replace_and_append(film, skeleton):
    assert len(film) == 4 and xs(film) == [0, 1, 2, 3]
    film.save_frame(posed(skeleton, 9.0), 2)
    assert xs(film) == [0, 9, 2, 3]
    assert film.load_frame(2).root[0] == 9.0
    loaded = film.load_frame(2)
    loaded.root[0] = -1  # a loaded pose is a copy: editing it leaves the film alone
    assert film.roots[1, 0] == 9.0


def test_insert_copy_delete(film, skeleton):
    film.insert_frame(posed(skeleton, 7.0), 1, key=False)
    assert xs(film) == [7, 0, 1, 2, 3] and film.key_numbers == [2, 3, 4, 5]
    film.copy_frame(5, 1)
    assert xs(film) == [3, 0, 1, 2, 3] and film.is_key(1)
    film.copy_frame(2, 6)  # one past the end appends
    assert xs(film) == [3, 0, 1, 2, 3, 0]
    film.delete_frames(2, 4)
    assert xs(film) == [3, 3, 0]
    film.delete_frames(3)
    assert xs(film) == [3, 3]


@pytest.mark.parametrize(
    "op",
    [
        lambda f, p: f.load_frame(0),
        lambda f, p: f.load_frame(5),
        lambda f, p: f.save_frame(p, 6),
        lambda f, p: f.insert_frame(p, 6),
        lambda f, p: f.copy_frame(9, 1),
        lambda f, p: f.copy_frame(1, 7),
        lambda f, p: f.delete_frames(3, 2),
        lambda f, p: f.delete_frames(2, 8),
        lambda f, p: f.set_key(-1),
        lambda f, p: f.load_frame(1.5),
    ],
)
def test_bad_frame_numbers_are_refused_with_1_based_messages(film, skeleton, op):
    before = (film.roots.copy(), film.angles.copy(), film.keys.copy())
    with pytest.raises(FrameNumberError) as e:
        op(film, posed(skeleton, 5.0))
    msg = str(e.value)
    assert "frame" in msg
    if "the film has frames" in msg:
        assert "1 to 4" in msg or "1 to 5" in msg
    assert np.array_equal(film.roots, before[0]) and np.array_equal(film.keys, before[2])


def test_a_frame_costs_at_most_half_a_kilobyte(film):
    per_frame = (film.roots.nbytes + film.angles.nbytes + film.keys.nbytes) / len(film)
    assert per_frame <= 512


def test_a_single_frame_film_does_not_share_the_callers_pose(skeleton):
    from aohm.model.film import Film
    from aohm.model.pose import Pose

    pose = Pose.initial(skeleton)
    film = Film.single(skeleton, pose)
    film.angles[0, 3, 0] += 5.0
    film.roots[0, 1] += 1.0
    assert pose == Pose.initial(skeleton)
