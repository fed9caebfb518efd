"""The command line edits keys: every film it writes agrees with its keys (aohm key, aohm bake,
apply / position / mirror --frame K); bad input gets one line, exit 2 and nothing written."""

import json

import numpy as np
import pytest

from aohm import FILMS_DIR
from aohm.cli import main
from aohm.interp import live
from aohm.io.film import load_film
from aohm.kinematics.fk import forward_film


def run_cli(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def live_march(tmp_path, capsys):
    """march.film with its inbetweens made live by INTER-POL (no baked frames)."""
    out = tmp_path / "m.film"
    assert run_cli(capsys, "interpolate", FILMS_DIR / "march.film", "-o", out)[0] == 0
    return out


def _follows(path):
    film = load_film(path)
    assert not film.baked.any() and live.disagreement(film) is None
    return film


@pytest.mark.parametrize(
    "args",
    [
        ("apply", "{film}", "-c", "RAISE-ARMS", "--frame", "34", "-o", "{out}"),
        (
            "position",
            "{film}",
            "--frame",
            "34",
            "--joint",
            "RWRIST",
            "--goal",
            "-20",
            "100",
            "10",
            "--best-effort",
            "-o",
            "{out}",
        ),
        ("mirror", "{film}", "--frame", "34", "-o", "{out}"),
        ("apply", "{film}", "-c", "RAISE-ARMS", "--range", "31", "37", "--falloff", "3", "-o", "{out}"),
    ],
)
def test_an_edit_of_frame_34_moves_the_inbetweens_either_side(capsys, tmp_path, live_march, args):
    out = tmp_path / "e.film"
    code, _, err = run_cli(capsys, *(a.format(film=live_march, out=out) for a in args))
    assert code == 0, err
    before, after = load_film(live_march), _follows(out)
    moved = np.abs(forward_film(after).positions - forward_film(before).positions).max(axis=(1, 2)) > 1e-6
    assert moved[29] and moved[38]  # frames 30 and 39, inbetweens on either side
    # keys at 1, 12, 23, 34, 45, 56: the tangents reach two gaps either side, no further
    assert not moved[:12].any() and not moved[55:].any()


def test_key_and_remove_a_joint_key_and_info_lists_it(capsys, tmp_path, live_march):
    k = tmp_path / "k.film"
    assert run_cli(capsys, "key", live_march, "--frame", "6", "--joints", "RELBOW,RWRIST", "-o", k)[0] == 0
    code, out, _ = run_cli(capsys, "info", k, "--json")
    info = json.loads(out)
    assert info["joint_keys"] == {"RELBOW": [6], "RWRIST": [6]} and info["keys"] == load_film(live_march).key_numbers
    _follows(k)
    r = tmp_path / "r.film"
    assert run_cli(capsys, "key", k, "--frame", "6", "--remove", "-o", r)[0] == 0
    assert load_film(r).joint_key_numbers() == {}
    w = tmp_path / "w.film"
    assert run_cli(capsys, "key", live_march, "--frame", "6", "-o", w)[0] == 0
    assert 6 in load_film(w).key_numbers


def test_bake_makes_every_frame_a_key_and_changes_no_frame(capsys, tmp_path, live_march):
    b = tmp_path / "b.film"
    assert run_cli(capsys, "bake", live_march, "-o", b)[0] == 0
    baked, film = load_film(b), load_film(live_march)
    assert baked.keys.all() and np.array_equal(baked.angles, film.angles) and np.array_equal(baked.roots, film.roots)


@pytest.mark.parametrize(
    "args, says",
    [
        (("key", "{film}", "--frame", "500", "-o", "{out}"), "frame 500 does not exist"),
        (("key", "{film}", "--frame", "3", "--joints", "TAIL", "-o", "{out}"), "unknown joint 'TAIL'"),
        (("key", "{film}", "--frame", "3", "--remove", "-o", "{out}"), "not a key"),
    ],
)
def test_bad_key_requests_are_one_line_and_write_nothing(capsys, tmp_path, live_march, args, says):
    out = tmp_path / "x.film"
    code, _, err = run_cli(capsys, *(a.format(film=live_march, out=out) for a in args))
    assert code == 2 and says in err and len(err.strip().splitlines()) == 1 and not out.exists()


def test_a_film_whose_inbetweens_contradict_its_keys_is_refused_on_that_line(capsys, tmp_path, live_march):
    lines = live_march.read_text().splitlines()
    at = next(i for i, ln in enumerate(lines) if ln.startswith("I "))
    words = lines[at].split()
    words[5] = str(float(words[5]) + 10)
    lines[at] = " ".join(words)
    bad = tmp_path / "bad.film"
    bad.write_text("\n".join(lines) + "\n")
    out = tmp_path / "o.film"
    code, _, err = run_cli(capsys, "interpolate", bad, "-o", out)
    assert code == 2 and f"bad.film:{at + 1}:" in err and "keys give another pose" in err and not out.exists()
    # marked B (baked) the same line is kept as it is
    lines[at] = "B" + lines[at][1:]
    bad.write_text("\n".join(lines) + "\n")
    assert run_cli(capsys, "info", bad)[0] == 0
