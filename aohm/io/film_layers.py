"""The layers of a film in its file (docs/formats.md, "Layers").

    begin layer arm
    range 15 30 falloff 5 weight 0.5 blend additive mute off solo off
    moves root RSHOULDER                       # what it moves: 'root' (the translation) and joints
    key 20 root 0 5 0 RSHOULDER 12.5 -3 0.25   # at frame 20: the root's and each joint's values
    end layer arm
    begin layer-base                           # the frames beneath the layers where they differ
    20 0 100 0  0 0 0 ...                      #   frame, root x y z, θ φ ψ per joint ('joints' order)
    end layer-base

The frame lines hold the frames as shown (layers included), for people and other tools; the
base beneath is written only where a layer changed a frame. Reading puts the layers over the
base again, so the frames under a layer are what its keys and the base give.
"""

from __future__ import annotations

import numpy as np

from aohm.errors import FormatError
from aohm.io.text import fmt_number
from aohm.model.layers import BLENDS, Layer, LayerError, check_name, check_weight, span_union

_fmt = fmt_number


def layer_lines(film) -> list[str]:
    """The 'layer' blocks and the 'layer-base' block of a film with layers (none without)."""
    if not film.layers:
        return []
    sk = film.skeleton
    out = []
    for lay in film.layers:
        moves = (["root"] if lay.root else []) + [sk.names[j] for j in np.flatnonzero(lay.joints)]
        out += [
            f"begin layer {lay.name}",
            f"range {lay.first} {lay.last} falloff {lay.falloff} weight {_fmt(lay.weight)} blend {lay.blend} "
            f"mute {'on' if lay.mute else 'off'} solo {'on' if lay.solo else 'off'}",
            ("moves " + " ".join(moves)) if moves else "moves",
        ]
        for k, f in enumerate(lay.key_frames):
            words = [f"key {int(f) + 1}"]
            if lay.root:
                words.append("root " + " ".join(_fmt(x) for x in lay.roots[k]))
            for j in np.flatnonzero(lay.joints):
                words.append(sk.names[j] + " " + " ".join(_fmt(x) for x in lay.values[k, j]))
            out.append(" ".join(words))
        out.append(f"end layer {lay.name}")
    n = len(film)
    rows = np.flatnonzero(
        span_union(film.layers, n)
        & ((film.base_roots != film.roots).any(axis=1) | (film.base_angles != film.angles).any(axis=(1, 2)))
    )
    out.append("begin layer-base")
    for i in rows:
        nums = [*film.base_roots[i], *film.base_angles[i].ravel()]
        out.append(f"{i + 1} " + " ".join(_fmt(x) for x in nums))
    out.append("end layer-base")
    return out


def _layer(sk, n_frames, name, first_line, text, path) -> Layer:
    try:
        check_name(name)
    except LayerError as e:
        raise FormatError(path, first_line - 1, str(e)) from None
    settings = moves = None
    keys: list[tuple[int, dict, np.ndarray | None]] = []
    for k, line in enumerate(text.splitlines()):
        ln = first_line + k
        w = line.split("#", 1)[0].split()
        if not w:
            continue
        if w[0] == "range":
            settings = _settings(w, n_frames, path, ln)
        elif w[0] == "moves":
            moves = (ln, w[1:])
            for m in w[1:]:
                if m != "root" and m not in sk.index:
                    raise FormatError(path, ln, f"layer {name}: {m!r} is not a joint of the figure")
        elif w[0] == "key":
            keys.append(_key(sk, w, n_frames, name, path, ln))
        else:
            raise FormatError(path, ln, f"layer {name}: unknown line {w[0]!r} (known: range, moves, key)")
    if settings is None or moves is None or not keys:
        raise FormatError(path, first_line - 1, f"layer {name}: needs a 'range' line, a 'moves' line and a 'key'")
    first, last, falloff, weight, blend, mute, solo = settings
    joints = np.zeros(len(sk), bool)
    joints[[sk.index[m] for m in moves[1] if m != "root"]] = True
    root = "root" in moves[1]
    keys.sort(key=lambda t: t[0])
    frames = np.array([f for f, _, _ in keys], int)
    if len(set(frames.tolist())) != len(frames):
        raise FormatError(path, first_line, f"layer {name}: two keys on one frame")
    values = np.zeros((len(keys), len(sk), 3))
    roots = np.zeros((len(keys), 3))
    for i, (_f, vals, r) in enumerate(keys):
        for j, v in vals.items():
            values[i, j] = v
        if r is not None:
            roots[i] = r
        missing = [sk.names[j] for j in np.flatnonzero(joints) if j not in vals]
        if missing or (root and r is None):
            raise FormatError(
                path,
                moves[0],
                f"layer {name}: the key at frame {_f + 1} lacks "
                f"{', '.join((['root'] if root and r is None else []) + missing)}",
            )
    return Layer(name, first, last, falloff, weight, blend, mute, solo, frames, values, roots, joints, root)


def _settings(w, n_frames, path, ln):
    try:
        first, last = int(w[1]), int(w[2])
        rest = dict(zip(w[3::2], w[4::2]))
        falloff = int(rest.get("falloff", "0"))
        weight = check_weight(rest.get("weight", "1"))
        blend = rest.get("blend", "additive")
        if blend not in BLENDS:
            raise LayerError(f"blend must be {' or '.join(BLENDS)}, not {blend!r}")
        flags = []
        for s in ("mute", "solo"):
            v = rest.get(s, "off")
            if v not in ("on", "off"):
                raise LayerError(f"{s} must be on or off, not {v!r}")
            flags.append(v == "on")
        unknown = set(rest) - {"falloff", "weight", "blend", "mute", "solo"}
        if unknown:
            raise LayerError(f"unknown setting {min(unknown)!r}")
    except ValueError:
        raise FormatError(
            path, ln, "layer range: expected 'range A B falloff N weight W blend B mute on|off solo on|off'"
        ) from None
    except LayerError as e:
        raise FormatError(path, ln, f"layer range: {e}") from None
    if not (1 <= first <= last <= n_frames) or falloff < 0:
        raise FormatError(
            path, ln, f"layer range {first} to {last} (falloff {falloff}) is outside the film (frames 1 to {n_frames})"
        )
    return first, last, falloff, weight, blend, flags[0], flags[1]


def _key(sk, w, n_frames, name, path, ln):
    if len(w) < 2 or not (w[1].isascii() and w[1].isdigit()) or not 1 <= int(w[1]) <= n_frames:
        raise FormatError(path, ln, f"layer {name}: a key's frame must be one of the film's (1 to {n_frames})")
    vals, root, at = {}, None, 2
    while at < len(w):
        what = w[at]
        if what != "root" and what not in sk.index:
            raise FormatError(path, ln, f"layer {name}: {what!r} is not a joint of the figure")
        try:
            v = np.array([float(x) for x in w[at + 1 : at + 4]])
        except ValueError:
            v = np.zeros(0)
        if v.shape != (3,) or not np.isfinite(v).all():
            raise FormatError(path, ln, f"layer {name}: {what} needs three finite numbers")
        if what == "root":
            root = v
        else:
            vals[sk.index[what]] = v
        at += 4
    return int(w[1]) - 1, vals, root


def read_layers(film, blocks: list, base_block, order, path) -> None:
    """Put the layers read from the file over the film, in place (the film is settled)."""
    from aohm.model.layer_blend import set_layers

    sk = film.skeleton
    layers: list[Layer] = []
    for name, first_line, text in blocks:
        if any(lay.name == name for lay in layers):
            raise FormatError(path, first_line - 1, f"a second layer called {name!r}")
        layers.append(_layer(sk, len(film), name, first_line, text, path))
    base_roots, base_angles = film.roots.copy(), film.angles.copy()
    if base_block is not None:
        first_line, text = base_block
        j = len(sk)
        for k, line in enumerate(text.splitlines()):
            ln = first_line + k
            w = line.split("#", 1)[0].split()
            if not w:
                continue
            if not (w[0].isascii() and w[0].isdigit()) or not 1 <= int(w[0]) <= len(film):
                raise FormatError(path, ln, f"layer-base: frame {w[0]!r} is not a frame of the film")
            try:
                nums = np.array([float(x) for x in w[1:]])
            except ValueError:
                nums = np.zeros(0)
            if nums.shape != (3 + 3 * j,) or not np.isfinite(nums).all():
                raise FormatError(path, ln, f"layer-base: expected a frame and {3 + 3 * j} finite numbers")
            i = int(w[0]) - 1
            base_roots[i] = nums[:3]
            base_angles[i] = nums[3:].reshape(j, 3)[order]
    if not layers:
        if base_block is not None:
            raise FormatError(path, base_block[0] - 1, "a 'layer-base' block without layers")
        return
    film.layers = None
    set_layers(film, tuple(layers))
    film.base_roots[:], film.base_angles[:] = base_roots, base_angles
    from aohm.model.layer_blend import recompose

    recompose(film, np.flatnonzero(span_union(film.layers, len(film))))
