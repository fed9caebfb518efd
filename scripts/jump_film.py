"""Make films/jump.film: stand, crouch, take-off, flight, landing, absorb, stand.

The keys are the system commands (each on the pose the last one left, so every key stands on
the floor: ``support``) and one flight key the script places in the air; the inbetweens are the
default mode's, and ``aohm fly`` then puts the body on its ballistic path between the take-off and
the landing (the flight key moves to where gravity puts it). Run from the repository root:
``python scripts/jump_film.py``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.interp import inbetween
from aohm.interp.flight import fly
from aohm.io.figure import default_skeleton
from aohm.io.film import save_film
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.motion.command import apply_command
from aohm.motion.library import load_library

FORWARD = 60.0  # cm from take-off to landing
RISE = 25.0  # cm the flight key is above the take-off
INBETWEENS = [8, 6, 5, 5, 6, 8]


def jump_film() -> tuple[Film, list[str]]:
    sk = default_skeleton()
    lib, _ = load_library(user_path=False, skeleton=sk)

    def do(name, pose):
        return apply_command(sk, pose, lib.get(name), lib).pose

    stand = Pose.initial(sk)
    crouch = do("CROUCH", stand)
    takeoff = do("JUMP-TAKEOFF", crouch)
    # in the air: knees and hips a little bent, the body up and forward
    air = takeoff.copy()
    for side in "LR":
        air.angles[sk.joint_index(f"{side}KNEE"), 0] = 40.0
    air.root = takeoff.root + np.array([0.0, RISE, FORWARD / 2])
    landing = takeoff.copy()
    landing.root = takeoff.root + np.array([0.0, 0.0, FORWARD])
    absorb = do("CROUCH", landing)
    end = do("STAND", absorb)
    keys = [stand, crouch, takeoff, air, landing, absorb, end]
    film = Film(sk, np.stack([p.root for p in keys]), np.stack([p.angles for p in keys]), fps=25)
    out, _ = inbetween(film, INBETWEENS)
    flown, report = fly(out)
    return flown, report.lines()


if __name__ == "__main__":
    film, lines = jump_film()
    path = Path(__file__).resolve().parents[1] / "films" / "jump.film"
    save_film(film, path)
    print(f"wrote {path} ({len(film)} frames)")
    for line in lines:
        print(f"  {line}")
