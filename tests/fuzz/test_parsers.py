"""Fuzzing every parser with mutated real files: whatever the bytes, a reader either
gives a figure / film / command / path whose every number is finite, or refuses with a typed
error (a FormatError naming the file) — never another exception, never a hang.

Seeds: the shipped figure, menu commands and films, the BVH test files, films saved from them,
and the real captures in tests/data/bvh/.
A short run is part of every test run; ``pytest --fuzz`` runs 10 000 cases per parser.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from aohm import DATA_DIR
from aohm.errors import AohmError
from aohm.io import bounds
from aohm.io.atomic import SaveError
from aohm.io.bvh import capture_film, read_bvh
from aohm.io.bvh_export import save_bvh
from aohm.io.bvh_parse import parse_bvh
from aohm.io.figure import build_skeleton, default_skeleton, parse_names, parse_segments
from aohm.io.film import film_text, load_film, parse_film, save_film
from aohm.io.text import decode_text
from aohm.kinematics.fk import forward_pose
from aohm.model.pose import Pose
from aohm.motion.library import load_library
from aohm.io.path_file import parse_paths
from .mutations import count, mutated

ROOT = DATA_DIR.parent
BVH_TESTS = ROOT / "tests" / "io" / "data" / "bvh"
FRAME_LINES = 40  # captures are cut to this many frames: the edits matter, not the length


def _cut_capture(data: bytes) -> bytes:
    head, sep, motion = data.partition(b"MOTION")
    lines = motion.split(b"\n")
    body = [ln for ln in lines[3:] if ln.strip()][:FRAME_LINES]
    frames = re.sub(rb"Frames:\s*\d+", b"Frames: %d" % len(body), b"\n".join(lines[:3]))
    return head + sep + frames + b"\n" + b"\n".join(body) + b"\n"


def _finite_pose(skeleton, pose) -> None:
    posed = forward_pose(skeleton, pose)
    assert np.isfinite(posed.positions).all(), "a pose reached a NaN or infinite position"


def _check_skeleton(sk) -> None:
    for a in (sk.rest_positions, sk.offsets, sk.limit_frames, sk.rest_state):
        assert np.isfinite(a).all()
    _finite_pose(sk, Pose.initial(sk))


def _check_film(film, folder=None) -> None:
    _check_skeleton(film.skeleton)
    assert np.isfinite(film.roots).all() and np.isfinite(film.angles).all()
    assert bounds.film_problem(film) is None, "a reader let a number beyond the one limit through"
    if len(film):
        _finite_pose(film.skeleton, film.load_frame(1))
        _finite_pose(film.skeleton, film.load_frame(len(film)))
    if folder is not None:
        _round_trip(film, folder)


def _round_trip(film, folder) -> None:
    """every accepted input is saved as a film and as BVH, and both reopen. A film
    always saves; the BVH writer may refuse (SaveError) only what its reader would refuse."""
    path = folder / "round-trip.film"
    try:  # a refusal here is a failure, not a "refused" case: the input was accepted
        save_film(film, path)
        back = load_film(path)
    except AohmError as e:
        raise AssertionError(f"an accepted film does not save and reopen as a film: {e}") from None
    assert np.array_equal(back.roots, film.roots) and np.array_equal(back.angles, film.angles)
    bvh = folder / "round-trip.bvh"
    bvh.unlink(missing_ok=True)
    try:
        save_bvh(film, bvh)
    except SaveError as e:
        assert "would refuse" in str(e), str(e)
        return
    try:
        again = read_bvh(bvh).film
    except AohmError as e:
        raise AssertionError(f"an accepted film saved as BVH does not reopen: {e}") from None
    assert np.isfinite(again.roots).all() and np.isfinite(again.angles).all()


# --- the parsers, each: seeds and a run(seed index, bytes, folder) ------------------------------
def _film_seeds():
    seeds = [(ROOT / "films" / n).read_bytes() for n in ("wave.film", "walk.film")]
    from aohm.io.bvh import read_bvh  # films with an embedded figure, from captures
    from aohm.io.figure_writer import figure_text, names_text, segment_text

    for name in ("branching.bvh", "two_roots.bvh"):
        film = read_bvh(BVH_TESTS / name).film
        sk = film.skeleton
        seeds.append(film_text(film, figure_text(sk), segment_text(sk), name_text=names_text(sk)).encode())
    seeds.append(_layered_seed())
    return seeds


def _layered_seed() -> bytes:
    """walk.film with an additive and an override layer: 'layer' and 'layer-base' blocks."""
    from aohm.interp.layers import layer_of_edit, set_layers
    from aohm.io.film import load_film

    film = load_film(ROOT / "films" / "walk.film")
    sk = film.skeleton
    before = film.load_frame(20)
    after = before.copy()
    after.angles[sk.index["RSHOULDER"], 0] += 30
    after.angles[sk.index["RELBOW"], 0] += 10
    after.root = after.root + 2.0
    a = layer_of_edit(film, "arm", before, after, 20, 15, 30, 4, 0.5)
    b = layer_of_edit(film, "hold", before, after, 20, 18, 22, 2, 1.0, "override")
    set_layers(film, (a, b))
    # and pins: one held (with a blend), one released contact: the 'pins' block
    from aohm.interp import live
    from aohm.interp.pins import set_pins
    from aohm.model.pins import make, make_release

    set_pins(
        film,
        (make(sk, len(film), "RWRIST", 24, 28, (-20.0, 90.0, 30.0), 2), make_release(sk, len(film), "LANKLE", 1, 5)),
    )
    live.settle(film)
    return film_text(film).encode()


def _run_film(k, data, folder):
    path = folder / "fuzz.film"
    _check_film(parse_film(decode_text(data, path), path), folder)


FIGURE_FILES = [
    DATA_DIR / "joint.file",
    ROOT / "tests" / "data" / "arm" / "joint.file",
    DATA_DIR / "seg.file",
    DATA_DIR / "joint.name",
]


def _run_figure(k, data, folder):
    kind = FIGURE_FILES[k].name
    text = decode_text(data, kind)
    if kind == "joint.file":
        _check_skeleton(build_skeleton(text, kind))
        return
    names = set(default_skeleton().names)
    parsed = parse_segments(text, kind, names) if kind == "seg.file" else parse_names(text, kind, names)
    if kind == "seg.file":
        assert all(np.isfinite([s.width, s.depth]).all() for s in parsed.values())
    sk = build_skeleton(
        (DATA_DIR / "joint.file").read_text(),
        "joint.file",
        text if kind == "seg.file" else None,
        "seg.file",
        text if kind == "joint.name" else None,
        "joint.name",
    )
    _check_skeleton(sk)


def _run_bvh(k, data, folder):
    path = "fuzz.bvh"
    capture = parse_bvh(decode_text(data, path), path)
    assert np.isfinite(capture.motion).all()
    _check_film(capture_film(capture, path).film, folder)


def _run_mcom(k, data, folder):
    path = folder / "m-com.file"
    path.write_bytes(data)
    lib, errors = load_library(path, user_path=False)
    assert all(isinstance(e, AohmError) for e in errors)
    for name in lib.names():
        for op in lib.get(name).operations:
            assert np.isfinite(op.parameters).all()
    if errors:  # the broken commands were skipped, each with its message
        raise errors[0]


PATH_SEED = b"""AOHM-PATH 1
# the left ankle steps between key-frame 1 and the next key-frame
path LANKLE from 1
    start  tangent   0 40 60
    point  9 14 25   tangent 0 0 60
    point  9.5 12 35 tangent 0 -3 60
    end    tangent   0 -40 60
path RWRIST from 11 to 21
    start  tangent 0 0 0
    end    tangent 1e-3 -0 7.25
"""


def _run_path(k, data, folder):
    paths = parse_paths(decode_text(data, "fuzz.path"), "fuzz.path", default_skeleton())
    for items in paths.values():
        for jp in items:
            assert np.isfinite(jp.points).all() and np.isfinite(jp.tangents).all() and jp.start >= 1


def _bvh_test_seeds():
    return [_cut_capture(p.read_bytes()) for p in sorted(BVH_TESTS.glob("*.bvh"))]


PARSERS = {
    "film": (_film_seeds, _run_film),
    "figure": (lambda: [p.read_bytes() for p in FIGURE_FILES], _run_figure),
    "bvh": (_bvh_test_seeds, _run_bvh),
    "menu-commands": (lambda: [(DATA_DIR / "m-com.file").read_bytes()], _run_mcom),
    "path": (lambda: [PATH_SEED], _run_path),
}


def _fuzz(name, seeds, run, cases, folder, long_run):
    @settings(
        max_examples=cases,
        deadline=None,
        database=None,
        derandomize=not long_run,
        suppress_health_check=list(HealthCheck),
    )
    @given(mutated(seeds))
    def case(drawn):
        k, data = drawn
        try:
            run(k, data, folder)
        except AohmError as e:  # a refusal: a message, as the user sees it
            assert str(e)
            count(name, "refused")
        else:
            count(name, "accepted")

    case()


@pytest.mark.parametrize("name", sorted(PARSERS))
def test_mutated_files_are_read_or_refused_with_a_message(name, fuzz_cases, tmp_path, request):
    seeds_of, run = PARSERS[name]
    _fuzz(name, seeds_of(), run, fuzz_cases, tmp_path, request.config.getoption("--fuzz"))


def test_mutated_captures_are_read_or_refused_with_a_message(bvh_dir, fuzz_cases, tmp_path, request):
    seeds = [_cut_capture(p.read_bytes()) for p in sorted(Path(bvh_dir).glob("*.bvh"))]
    assert seeds, f"no .bvh files in {bvh_dir}"
    _fuzz("bvh-captures", seeds, _run_bvh, fuzz_cases, tmp_path, request.config.getoption("--fuzz"))


def test_the_mutations_change_the_seeds():
    """The fuzzer is not idle: most drawn cases differ from their seed."""
    changed = []

    @settings(max_examples=30, database=None, derandomize=True, deadline=None)
    @given(mutated([PATH_SEED]))
    def case(drawn):
        changed.append(drawn[1] != PATH_SEED)

    case()
    assert sum(changed) > len(changed) // 2
