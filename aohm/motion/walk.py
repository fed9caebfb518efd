"""The goal-directed WALK: the thesis's fourth level of motion specification (section 3.2.1,
"Goal Directed Approach"; after Bruderlin and Calvert 1989, its reference [7]), which the
thesis describes and leaves unbuilt.

Given steps, step length, step height and cadence, :func:`plan_walk` plans the key-frames of a
walk — contact, recoil, passing and high point for each step, and a closing contact — with the
key times set from the cadence; :func:`walk` then inbetweens them so the film plays.

The plan, in the walking direction's frame (forward +Z, up +Y):

* feet land on a line of foot-holds Z_j = Z_0 + j·L; in step k the lead leg stands on Z_k
  (its ankle fixed, the foot flat: the stance phase) while the other leg swings from Z_{k-1}
  to Z_{k+1};
* the root advances L/4 per key, so n steps move it exactly n·L; its height follows from the
  stance leg: hip-to-ankle distance for a chosen knee flexion per phase (STANCE_KNEE), minus
  the horizontal reach to the planted ankle. Because the stance ankle stays planted (no heel
  rise), the body is lowest at contact, where the legs are spread, and highest near passing,
  over the stance foot — as the centre of mass moves in a real walk — rather than at the
  cartoon "up" position;
* the swing foot: at contact and recoil it rolls on its planted toe (heel off, toe still, as in
  push-off); at passing it is beside the stance foot with its lowest point (ankle or toe)
  ``step_height`` above the ground; at the high point it reaches forward; at the next contact it
  lands flat;
* the arms swing opposite to the legs, the trunk leans a little forward.

Every leg is solved with two-segment trigonometry in its sagittal plane (law of cosines, the
knee in front), all keys at once; the segment rotations become joint states through
:func:`aohm.motion.frames.state_for_rotation`. Every key-frame is checked against the joint
limits; a walk the figure cannot do (steps too long for its legs, a foot that would need more
than its ankle allows) is refused with a message, never stored outside the limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.interp import inbetween as fill
from aohm.kinematics.fk import forward
from aohm.kinematics.triangle import span, triangle
from aohm.model.film import DEFAULT_FPS, Film
from aohm.model.pose import Pose, limit_mask
from aohm.model.skeleton import Skeleton
from aohm.motion.frames import local_rotation, rot_x, rot_y, state_for_rotation

PHASES = ("contact", "recoil", "passing", "high")
#: stance-knee flexion (degrees) at each phase: the body's rise and fall
STANCE_KNEE = (4.0, 20.0, 10.0, 3.0)
#: swing foot pitch (degrees, toe down) while it rolls on its toe at contact and recoil
TOE_ROLL = (22.0, 38.0)
#: swing ankle relative to the shank (degrees, + points the toe) at passing and high point
SWING_ANKLE = (-12.0, -6.0)
#: swing ankle ahead of the stance ankle at passing and high point, in step lengths
SWING_AHEAD = (0.0, 0.55)
#: lowest point of the swing foot above the ground at passing and high point, in step heights
SWING_CLEARANCE = (1.0, 0.6)
#: the swing leg never stretches beyond this fraction of its length
SWING_REACH = 0.97
#: the trailing foot rolls further onto its toe (in steps of ROLL_STEP degrees) while its ankle
#: would bend back more than this or its leg would over-stretch
MAX_DORSIFLEXION = 15.0
ROLL_STEP = 2.0
ROLL_ITERATIONS = 20
TRUNK_LEAN = 4.0  # degrees forward
ARM_SWING = 18.0  # degrees forward/back at contact, for a 60 cm step
ELBOW_BEND = 15.0  # degrees, plus half of the forward swing
MAX_STEPS = 10_000

LEGS = {"R": ("RHIP", "RKNEE", "RANKLE"), "L": ("LHIP", "LKNEE", "LANKLE")}
ARMS = {"R": ("RSHOULDER", "RELBOW"), "L": ("LSHOULDER", "LELBOW")}


class WalkError(AohmError):
    """Walk parameters the figure cannot walk, or a figure without the legs WALK needs."""


@dataclass
class WalkPlan:
    keys: Film  # the key-frames only
    phases: list  # phase name of each key
    stance: np.ndarray  # (K,) "R"/"L": the leg standing on its foot-hold at each key
    frames: np.ndarray  # (K,) 1-based frame number of each key in the timed film
    inbetweens: np.ndarray  # (K-1,) inbetweens in each gap (from cadence and fps)
    footholds: np.ndarray  # (steps+1, 3) world ankle positions of the planted feet
    seconds_per_step: float
    heading: float = 0.0  # walking direction about the vertical, degrees (0 = +Z)

    @property
    def times(self) -> np.ndarray:
        """Key times in seconds from the first key."""
        return (self.frames - 1) / self.keys.fps


def _positive(name, value, *, allow_zero=False):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise WalkError(f"{name} must be a number, not {value!r}") from None
    if not np.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise WalkError(f"{name} must be a {'non-negative' if allow_zero else 'positive'} number, not {value!r}")
    return v


def _leg_angles(hip, ankle, l1, l2, what):
    """Sagittal two-segment reach: thigh angle α and knee flexion κ (degrees), knee in front.

    hip, ankle: (K, 2) (z, y). α is the thigh's swing forward from hanging down; the shank
    then points α − κ forward.
    """
    v = ankle - hip
    d = np.hypot(v[:, 0], v[:, 1])
    if np.any(d > (l1 + l2) * (1 - 1e-9)):
        worst = float(np.max(d - (l1 + l2)))
        raise WalkError(
            f"{what}: the leg would have to reach {worst:.3g} cm beyond its full length; "
            "take shorter steps or a lower step height"
        )
    if np.any(d < abs(l1 - l2) + 1e-6):
        raise WalkError(f"{what}: the foot would have to come closer to the hip than the knee can bend")
    kappa, beta = triangle(l1, l2, d)  # the half-angle forms: exact near a straight knee
    gamma = np.arctan2(v[:, 0], -v[:, 1])
    return np.degrees(gamma + beta), np.degrees(kappa)


def _pitched(foot_zy, p):
    """(z, y) of the ankle → toe vector after pitching the foot by p radians (toe down): rot_x(p)."""
    z, y = foot_zy
    p = np.asarray(p, float)
    return np.stack([y * np.sin(p) + z * np.cos(p), y * np.cos(p) - z * np.sin(p)], axis=-1)


def _heading(skeleton: Skeleton, pose: Pose) -> float:
    """Facing of ``pose`` about the vertical, degrees (0 = +Z, the initial orientation)."""
    w = local_rotation(skeleton, 0, pose.angles[0])
    fwd = w @ np.array([0.0, 0.0, 1.0])
    if np.hypot(fwd[0], fwd[2]) < 1e-6:
        return 0.0
    return float(np.degrees(np.arctan2(fwd[0], fwd[2])))


def _figure(skeleton: Skeleton):
    names = set(skeleton.names)
    needed = {*LEGS["R"], *LEGS["L"], *ARMS["R"], *ARMS["L"], "UPPERTORSO"}
    missing = sorted(needed - names)
    if missing:
        raise WalkError(f"WALK needs a human figure; this one has no {', '.join(missing)}")
    idx = skeleton.index
    for side in "RL":
        h, k, a = (idx[n] for n in LEGS[side])
        if skeleton.parents[h] != 0 or skeleton.parents[k] != h or skeleton.parents[a] != k:
            raise WalkError("WALK needs legs hanging from the root: hip → knee → ankle")
        for seg in (skeleton.offsets[k], skeleton.offsets[a]):
            if abs(seg[0]) > 1e-6 or abs(seg[2]) > 1e-6 or seg[1] >= 0:
                raise WalkError("WALK needs legs that hang straight down in the initial orientation")
        if a not in skeleton.effector_joints:
            raise WalkError(f"WALK needs feet: {LEGS[side][2]} has no tip (the toe) in this figure")


def plan_walk(
    skeleton: Skeleton,
    steps: int = 4,
    step_length: float = 60.0,
    step_height: float = 10.0,
    cadence: float = 100.0,
    fps: float = DEFAULT_FPS,
    start_pose: Pose | None = None,
    *,
    figure: str = "default",
) -> WalkPlan:
    """The key-frames of a walk and their times; see the module doc.

    ``start_pose`` gives where the walk starts (its root's x and z) and which way it goes (the
    facing of its WAIST about the vertical); its head, clavicles and wrists are kept. The legs,
    the trunk lean, the arms and the root height are the walk's own. ``figure`` is the films'
    figure reference (Film.figure: 'default', a joint.file path, 'embedded').
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or not 1 <= steps <= MAX_STEPS:
        raise WalkError(f"steps must be a whole number from 1 to {MAX_STEPS}, not {steps!r}")
    L = _positive("step length", step_length)
    h = _positive("step height", step_height, allow_zero=True)
    cadence = _positive("cadence", cadence)
    fps = _positive("frames per second", fps)
    _figure(skeleton)
    sk = skeleton
    idx = sk.index
    start = start_pose.copy() if start_pose is not None else Pose.initial(sk)
    heading = _heading(sk, start)

    n_keys = 4 * steps + 1
    i = np.arange(n_keys)
    step = i // 4
    phase = i % 4
    lead = np.where(step % 2 == 0, "R", "L")  # the leg on its foot-hold this step

    hip_off = {s: sk.offsets[idx[LEGS[s][0]]] for s in "RL"}
    l1 = float(np.linalg.norm(sk.offsets[idx[LEGS["R"][1]]]))
    l2 = float(np.linalg.norm(sk.offsets[idx[LEGS["R"][2]]]))
    rest_ankle = sk.rest_positions[idx[LEGS["R"][2]]] - sk.rest_positions[0]  # from the root
    foot = sk.effector_offsets[list(sk.effector_joints).index(idx[LEGS["R"][2]])]  # ankle → toe
    ground = float(sk.rest_positions[0, 1] + rest_ankle[1] + min(0.0, foot[1]))
    ankle_h = float(sk.rest_positions[0, 1] + rest_ankle[1])  # planted ankle height
    foot_zy = np.array([foot[2], foot[1]])

    # foot-holds (ankle z along the walk): the lead foot at contact of step k stands on Z[k]
    z0 = L / 2
    hold = z0 + L * np.arange(-1, steps + 2)  # hold[k + 1] = Z_k
    Zk = hold[step + 1]
    root_z = Zk - L / 2 + phase * (L / 4)

    # body height from the stance leg (thesis: stance keeps the foot; the hip rides over it)
    knee = np.radians(np.asarray(STANCE_KNEE)[phase])
    reach = span(l1, l2, knee)
    dz = Zk - root_z
    if np.any(np.abs(dz) >= reach):
        raise WalkError(f"a step of {L:g} cm is too long for legs of {l1 + l2:.3g} cm")
    hip_y = ankle_h + np.sqrt(reach**2 - dz**2)
    root_y = hip_y - hip_off["R"][1]

    # --- legs ---------------------------------------------------------------------------
    states = {}
    for side in "RL":
        on = lead == side
        hip = np.stack([root_z + hip_off[side][2], root_y + hip_off[side][1]], axis=1)
        target = np.stack([Zk, np.full(n_keys, ankle_h)], axis=1)  # stance: flat on Z_k
        pitch = np.zeros(n_keys)
        rel = np.full(n_keys, np.nan)
        swing = ~on
        # toe roll at contact and recoil: the toe stays where it was planted (foot-hold Z_{k-1})
        for ph, p in zip((0, 1), TOE_ROLL):
            m = swing & (phase == ph)
            toe = np.stack([hold[step[m]] + foot_zy[0], np.full(m.sum(), ground)], axis=1)
            roll = np.full(int(m.sum()), p)
            for _ in range(ROLL_ITERATIONS):
                # a longer step leaves the trailing leg further back: roll further onto the toe
                # until the leg reaches without stretching and the ankle bends within its range
                ankle = toe - _pitched(foot_zy, np.radians(roll))
                v = ankle - hip[m]
                far = np.hypot(v[:, 0], v[:, 1]) > SWING_REACH * (l1 + l2)
                a, k = _leg_angles(hip[m], ankle, l1, l2, "the trailing leg") if not far.any() else (None, None)
                bent = np.zeros_like(far) if a is None else (roll + a - k) < -MAX_DORSIFLEXION
                grow = far | bent
                if not grow.any():
                    break
                roll = np.where(grow, roll + ROLL_STEP, roll)
            target[m] = toe - _pitched(foot_zy, np.radians(roll))
            pitch[m] = roll
        # passing and high point: ankle ahead of the stance foot, lowest foot point at clearance
        for ph, ahead, clear, r in zip((2, 3), SWING_AHEAD, SWING_CLEARANCE, SWING_ANKLE):
            m = swing & (phase == ph)
            target[m, 0] = Zk[m] + ahead * L
            target[m, 1] = ground + clear * h + 10.0
            rel[m] = r
        air = ~np.isnan(rel)
        for _ in range(12):  # the foot's lowest point depends on the shank, which depends on the ankle
            alpha, kappa = _leg_angles(hip, target, l1, l2, f"{LEGS[side][0]} in the walk")
            p = np.radians(kappa[air] - alpha[air] + rel[air])  # foot pitch = shank's + ankle's
            lowest = np.minimum(0.0, _pitched(foot_zy, p)[..., 1])
            clear = np.where(phase[air] == 2, SWING_CLEARANCE[0], SWING_CLEARANCE[1]) * h
            # a low step: the reaching leg stays a little bent rather than over-stretch
            dz_air = target[air, 0] - hip[air, 0]
            highest_reach = hip[air, 1] - np.sqrt(np.maximum((SWING_REACH * (l1 + l2)) ** 2 - dz_air**2, 0.0))
            target[air, 1] = np.maximum(ground + clear - lowest, highest_reach)
        alpha, kappa = _leg_angles(hip, target, l1, l2, f"{LEGS[side][0]} in the walk")
        pitch[air] = kappa[air] - alpha[air] + rel[air]
        hj, kj, aj = (idx[n] for n in LEGS[side])
        states[hj] = state_for_rotation(sk, hj, rot_x(-alpha))
        states[kj] = state_for_rotation(sk, kj, rot_x(kappa))
        # ankle: the foot's pitch relative to the shank, whose world rotation is rot_x(κ − α)
        states[aj] = state_for_rotation(sk, aj, rot_x(pitch + alpha - kappa))

    # --- trunk and arms -----------------------------------------------------------------
    angles = np.broadcast_to(start.angles, (n_keys, len(sk), 3)).copy()
    angles[:, 0] = state_for_rotation(sk, 0, rot_y(heading))
    ut = idx["UPPERTORSO"]
    angles[:, ut] = state_for_rotation(sk, ut, rot_x(TRUNK_LEAN))
    for j, s in states.items():
        angles[:, j] = s
    swing = ARM_SWING * min(L / 60.0, 2.0)
    sign = np.where(lead == "R", 1.0, -1.0)
    c = np.cos(np.pi * phase / 4) * sign  # +1: left arm forward, right arm back
    # the arms hang from the clavicles: undo the trunk above the shoulder, then swing
    rest = Pose(np.zeros(3), angles[0])
    for side, forward_amount in (("L", c * swing), ("R", -c * swing)):
        sj, ej = idx[ARMS[side][0]], idx[ARMS[side][1]]
        parent = sk.parents[sj]
        chain = [j for j in sk.chain(sk.names[parent]) if j != 0]
        w = np.eye(3)
        for j in chain:
            w = w @ local_rotation(sk, j, rest.angles[j])
        angles[:, sj] = state_for_rotation(sk, sj, w.T @ rot_x(-forward_amount))
        angles[:, ej] = state_for_rotation(sk, ej, rot_x(-(ELBOW_BEND + 0.5 * np.maximum(forward_amount, 0))))

    # --- into the world: the start's place and facing -----------------------------------
    turn = rot_y(heading)
    local = np.stack([np.zeros(n_keys), root_y, root_z - root_z[0]], axis=1)
    roots = local @ turn.T
    roots[:, 0] += start.root[0]
    roots[:, 2] += start.root[2]
    keys = Film(sk, roots, angles, np.ones(n_keys, bool), fps, figure=figure)
    _check_limits(sk, keys, [PHASES[p] for p in phase], step)

    seconds = 60.0 / cadence
    t = (step * 4 + phase) * seconds / 4
    frames = np.round(t * fps).astype(int) + 1
    if np.any(np.diff(frames) < 1):
        raise WalkError(
            f"at {fps:g} frames per second a cadence of {cadence:g} steps per minute leaves "
            "less than one frame between key-frames; lower the cadence or raise the frame rate"
        )
    holds = np.stack([np.full(steps + 1, 0.0), np.full(steps + 1, ankle_h), hold[1 : steps + 2] - root_z[0]], axis=1)
    holds[:, 0] = hip_off["R"][0]  # x of the first (right) foot; the left alternates below
    holds[1::2, 0] = hip_off["L"][0]
    holds = holds @ turn.T
    holds[:, 0] += start.root[0]
    holds[:, 2] += start.root[2]
    return WalkPlan(keys, [PHASES[p] for p in phase], lead, frames, np.diff(frames) - 1, holds, seconds, heading)


def _check_limits(sk: Skeleton, keys: Film, phases, step) -> None:

    ok = limit_mask(sk, keys.angles)
    if not ok.all():
        k, j = np.argwhere(~ok)[0]
        raise WalkError(
            f"this walk would take {sk.names[j]} outside its joint limits at the {phases[k]} "
            f"of step {step[k] + 1} (key-frame {k + 1}); take shorter or lower steps"
        )


def walk(
    skeleton: Skeleton,
    steps: int = 4,
    step_length: float = 60.0,
    step_height: float = 10.0,
    cadence: float = 100.0,
    fps: float = DEFAULT_FPS,
    start_pose: Pose | None = None,
    *,
    inbetween: bool = True,
    mode: str = "linear",
    figure: str = "default",
) -> Film:
    """A walk film. With ``inbetween`` the key-frames sit at their times and aohm.interp fills
    the frames between them (stage 1 and the planted-foot stage 2); without, the key-frames only."""
    plan = plan_walk(skeleton, steps, step_length, step_height, cadence, fps, start_pose, figure=figure)
    return inbetween_walk(plan, mode) if inbetween else plan.keys


def inbetween_walk(plan: WalkPlan, mode: str = "linear") -> Film:
    """The planned walk as a film that plays: its keys at their times, the frames between them
    inbetweened (``mode`` linear, slerp or spline), the stance feet kept planted."""
    film, _report = fill(plan.keys, [int(n) for n in plan.inbetweens], mode)
    plant_stance(plan, film)
    # WALK's inbetweens hold each stance foot on its foot-hold beyond what the inbetweener does,
    # so they are kept as made (baked); a gap whose key the animator edits is evaluated again
    film.baked = ~film.keys
    return film


def plant_stance(plan: WalkPlan, film: Film) -> int:
    """Keep each stance foot flat on its foot-hold in the inbetweens too; returns frames fixed.

    Inbetweening interpolates joint angles, and a planted ankle drifts a little between keys
    (thesis section 3.2.3 on why interpolated parameters give poor foot paths). From each
    contact to its high point the stance leg of every inbetween is solved again, with the same
    sagittal two-segment reach, for the inbetween's own hip position. A frame the leg cannot
    solve inside its limits keeps its interpolated state.
    """

    sk = film.skeleton
    idx = sk.index
    # the walk is straight: no root leaves the walking line sideways (stage 2 may have moved
    # one to keep some other point still)
    sideways = np.array([np.cos(np.radians(plan.heading)), 0.0, -np.sin(np.radians(plan.heading))])
    start = plan.keys.roots[0]
    film.roots -= np.outer((film.roots - start) @ sideways, sideways)
    key_at = plan.frames - 1
    row_parts: list[np.ndarray] = []
    leg_list: list[str] = []
    hold_parts: list[np.ndarray] = []
    for k in range(len(plan.footholds) - 1):
        a, b = key_at[4 * k], key_at[4 * k + 3]
        between = np.arange(a + 1, b)
        between = between[~film.keys[between]]
        row_parts.append(between)
        leg_list += [plan.stance[4 * k]] * len(between)
        hold_parts.append(np.repeat(plan.footholds[k][None], len(between), axis=0))
    if not row_parts or not sum(map(len, row_parts)):
        return 0
    rows = np.concatenate(row_parts)
    legs = np.array(leg_list)
    holds = np.concatenate(hold_parts)
    posed = forward(sk, film.roots[rows], film.angles[rows])
    fwd = np.array([np.sin(np.radians(plan.heading)), 0.0, np.cos(np.radians(plan.heading))])
    fixed = 0
    for side in "RL":
        m = legs == side
        if not m.any():
            continue
        hj, kj, aj = (idx[n] for n in LEGS[side])
        l1 = float(np.linalg.norm(sk.offsets[kj]))
        l2 = float(np.linalg.norm(sk.offsets[aj]))
        hip = posed.positions[m, hj]
        rel = hip - holds[m]
        hip_zy = np.stack([rel @ fwd, rel[:, 1]], axis=1)
        d = np.hypot(hip_zy[:, 0], hip_zy[:, 1])
        ok = (d < (l1 + l2) * (1 - 1e-9)) & (d > abs(l1 - l2) + 1e-6)
        if not ok.any():
            continue
        alpha, kappa = _leg_angles(hip_zy[ok], np.zeros((int(ok.sum()), 2)), l1, l2, "stance leg")
        trial = film.angles[rows[m][ok]].copy()
        trial[:, hj] = state_for_rotation(sk, hj, rot_x(-alpha))
        trial[:, kj] = state_for_rotation(sk, kj, rot_x(kappa))
        trial[:, aj] = state_for_rotation(sk, aj, rot_x(alpha - kappa))
        good = limit_mask(sk, trial).all(axis=1)
        film.angles[rows[m][ok][good]] = trial[good]
        fixed += int(good.sum())
    return fixed
