"""Make the demo films of the animator's staples in films/, each with key-frames
and inbetweens from the default interpolator:

- wave-left.film      the demo wave mirrored: the left hand waves (aohm mirror)
- wave-both.film      the right arm's wave mirrored onto the left: both hands wave
- march.film          a march in place; every left step is the right step mirrored
- pasted-pose.film    POINT-FORWARD's arm copied, pasted later in the film and pasted flipped
- reach-envelope.film the right hand reaching near the edge of its reach envelope

Run from the project folder: ``python scripts/staple_films.py``; then ``aohm check`` each film.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aohm.editor.commands import History, PositionJoint  # noqa: E402
from aohm.editor.pose_clipboard import PastePose, copied_joints, pose_text  # noqa: E402
from aohm.editor.session import Session  # noqa: E402
from aohm.interp import inbetween  # noqa: E402
from aohm.io.figure import default_skeleton  # noqa: E402
from aohm.io.film import load_film, save_film  # noqa: E402
from aohm.kinematics.envelope import envelope_of  # noqa: E402
from aohm.kinematics.fk import forward_pose  # noqa: E402
from aohm.model.film import Film  # noqa: E402
from aohm.model.mirror import mirror_arrays, mirror_pose  # noqa: E402
from aohm.model.pose import Pose  # noqa: E402
from aohm.motion.command import apply_command  # noqa: E402
from aohm.motion.library import SYSTEM_FILE, load_library  # noqa: E402

FILMS = ROOT / "films"


def keyed(sk, poses) -> Film:
    return Film(sk, [p.root for p in poses], [p.angles for p in poses])


def finish(film: Film, name: str, inbetweens) -> Path:
    out, _ = inbetween(film, inbetweens)
    path = FILMS / name
    save_film(out, path)
    print(f"{path.relative_to(ROOT)}: {len(film)} keys, {len(out)} frames")
    return path


def positioned(sk, pose: Pose, goals: dict, poles: dict | None = None) -> Pose:
    """The pose with each joint put on its goal (the elbow or knee towards its pole, if given)."""
    s = Session(Film.single(sk, pose))
    h = History()
    for joint, goal in goals.items():
        h.push(PositionJoint(s, joint, goal, swivel=(poles or {}).get(joint, "closest")))
    return s.pose.copy()


def level_foot(sk, pose: Pose, ankle: str) -> Pose:
    """The pose with the foot turned at the ankle to point as it does standing (the sole level),
    so a lifted foot comes down flat instead of toe first."""
    from aohm.model.pose import into_limits
    from aohm.model.rotation import polar_angles

    a = sk.index[ankle]
    posed = forward_pose(sk, pose)
    knee = posed.rotations[sk.parents[a]]
    rest_dir = sk.segment_vectors[a] / np.linalg.norm(sk.segment_vectors[a])
    theta, phi = polar_angles(sk.limit_frames[a].T @ (knee.T @ rest_dir))
    out = pose.copy()
    state = np.array([np.degrees(theta), np.degrees(phi), 0.0])
    out.angles[a] = into_limits(sk, a, state[None], pose.angles[a][None])[0]
    return out


def wave_films(sk) -> None:
    wave = load_film(FILMS / "wave.film")
    keys = wave.frames(wave.key_numbers)
    r, a = mirror_arrays(sk, keys.roots, keys.angles, "both")
    finish(Film(sk, r, a), "wave-left.film", 6)
    r, a = mirror_arrays(sk, keys.roots, keys.angles, "right")
    finish(Film(sk, r, a), "wave-both.film", 6)


def march(sk) -> None:
    stand = Pose.initial(sk)
    # right knee up, the arms swinging against it; the left step is its mirror image
    right = positioned(
        sk,
        stand,
        {"RANKLE": (-9.0, 52.0, 30.0), "LWRIST": (20.0, 92.0, 22.0), "RWRIST": (-20.0, 90.0, -14.0)},
        poles={"RANKLE": (-9.0, 90.0, 120.0)},
    )  # the knee straight ahead
    right = level_foot(sk, right, "RANKLE")
    left = mirror_pose(sk, right, "both")
    keys = [stand, right, stand, left, stand, right, stand, left, stand]
    finish(keyed(sk, keys), "march.film", 10)


def pasted_pose(sk) -> None:
    library, _ = load_library(SYSTEM_FILE, None, sk)
    stand = Pose.initial(sk)
    point = apply_command(sk, stand, library.get("POINT-FORWARD"), library).pose
    s = Session(keyed(sk, [stand, point, stand, stand, stand, stand]))
    h = History()
    s.go_to(2)
    arm = copied_joints(sk, sk.index["RSHOULDER"])
    text = pose_text(s.film, s.pose, arm)  # Copy pose of the pointing arm (RSHOULDER selected)
    s.go_to(4)
    h.push(PastePose(s, text))  # Paste pose: it points again
    s.go_to(5)
    h.push(PastePose(s, text, flipped=True))  # Paste flipped: the left arm points the same way
    finish(s.film, "pasted-pose.film", 10)


def reach_envelope(sk) -> None:
    stand = Pose.initial(sk)
    env = envelope_of(sk, "RWRIST")
    r, o = env.placement(sk, stand)
    shoulder = forward_pose(sk, stand).positions[env.limb.upper]
    keys = [stand]
    # forward, up, out to the side and across: each goal just inside the envelope's boundary
    for direction in ((0, 0.2, 1), (0, 1, 0.15), (-1, 0.1, 0.2), (0.6, -0.2, 1)):
        d = np.asarray(direction, float)
        d /= np.linalg.norm(d)
        ts = np.linspace(0, env.reach[1], 400)
        inside = env.contains(sk, stand, shoulder + ts[:, None] * d)
        last = ts[inside][-1] if inside.any() else env.reach[1] / 2
        keys.append(positioned(sk, stand, {"RWRIST": shoulder + 0.97 * last * d}))
    keys.append(stand)
    finish(keyed(sk, keys), "reach-envelope.film", 12)


def main() -> int:
    sk = default_skeleton()
    wave_films(sk)
    march(sk)
    pasted_pose(sk)
    reach_envelope(sk)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
