"""Copy / paste pose without the window: the clipboard text is a one-frame film,
paste applies the copied joints, paste flipped the mirror, refusals change nothing."""

import numpy as np
import pytest

from aohm.editor.commands import History
from aohm.editor.pose_clipboard import ClipboardError, MirrorPose, PastePose, copied_joints, pose_text, read_pose_text
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.io.film import parse_film
from aohm.io.registry import load_any
from aohm.model.film import Film
from aohm.model.mirror import symmetry_of
from aohm.model.pose import random_in_limit_states


@pytest.fixture
def session(skeleton):
    rng = np.random.default_rng(9)
    film = Film(skeleton, rng.uniform(-10, 10, (3, 3)) + [0, 100, 0], random_in_limit_states(skeleton, 3, rng))
    return Session(film)


def test_the_clipboard_text_is_a_one_frame_film(session):
    text = pose_text(session.film, session.pose)
    film = parse_film(text, "clip")
    assert len(film) == 1 and film.load_frame(1) == session.pose
    assert text.rstrip().endswith("# pose-joints all")


def test_copy_of_a_selected_joint_takes_the_joints_below(skeleton):
    names = [skeleton.names[j] for j in copied_joints(skeleton, skeleton.index["LHIP"])]
    assert sorted(names) == ["LANKLE", "LHIP", "LKNEE"]
    assert copied_joints(skeleton, skeleton.index["WAIST"]) is None and copied_joints(skeleton, None) is None


def test_paste_sets_only_the_copied_joints(session, skeleton):
    joints = copied_joints(skeleton, skeleton.index["RSHOULDER"])
    text = pose_text(session.film, session.film.load_frame(3), joints)
    session.go_to(1)
    before = session.pose.copy()
    History().push(PastePose(session, text))
    src = session.film.angles[2]
    assert np.array_equal(session.pose.angles[joints], src[joints])
    rest = [j for j in range(len(skeleton)) if j not in joints]
    assert np.array_equal(session.pose.angles[rest], before.angles[rest])
    assert np.array_equal(session.pose.root, before.root)


def test_paste_flipped_of_a_whole_pose_is_the_mirror(session, skeleton):
    text = pose_text(session.film, session.film.load_frame(2))
    session.go_to(1)
    History().push(PastePose(session, text, flipped=True))
    from aohm.kinematics.fk import forward

    a = forward(skeleton, session.film.roots[1], session.film.angles[1]).positions
    b = forward(skeleton, session.pose.root, session.pose.angles).positions
    assert np.abs(b[symmetry_of(skeleton).partner] - a * [-1, 1, 1]).max() < 1e-9


def test_a_capture_pose_pastes_within_its_own_embedded_figure(bvh_dir):
    film = load_any(bvh_dir / "mocapbank_19joints.bvh")
    s = Session(film.frames([1, 2, 3]))
    text = pose_text(s.film, s.film.load_frame(3))
    pose, joints = read_pose_text(text, s.skeleton)  # an embedded copy of the same figure
    assert joints is None and np.allclose(pose.angles, s.film.angles[2]) and np.allclose(pose.root, s.film.roots[2])


def test_refusals_change_nothing(session, skeleton, arm_skeleton):
    before = session.film.angles.copy()
    with pytest.raises(ClipboardError, match="no pose"):
        PastePose(session, "not a pose")
    two = Film(skeleton, np.zeros((2, 3)), np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)))
    from aohm.io.film import film_text

    with pytest.raises(ClipboardError, match="2 frames"):
        PastePose(session, film_text(two))
    with pytest.raises(ClipboardError, match="another figure"):
        PastePose(
            session, pose_text(Film.single(arm_skeleton, figure="embedded"), Film.single(arm_skeleton).load_frame(1))
        )
    with pytest.raises(AohmError, match="no left/right pairs"):
        MirrorPose(Session(Film.single(arm_skeleton)))
    assert np.array_equal(session.film.angles, before)


def test_a_figure_file_in_a_folder_with_a_space_is_embedded(tmp_path, data_dir, skeleton):
    folder = tmp_path / "my figures"
    folder.mkdir()
    (folder / "joint.file").write_text((data_dir / "joint.file").read_text())
    film = load_any(folder / "joint.file")
    text = pose_text(film, film.load_frame(1))
    assert "figure embedded" in text
    pose, joints = read_pose_text(text, film.skeleton)
    assert joints is None and pose == film.load_frame(1)
