"""Layers over the live keys: compose them into the film's frames, and settle beneath them.

Evaluation order: the base keys first (``aohm.interp.live``, stages 1 and 2 of thesis
sections 3.2.2–3.2.3), then each playing layer in its order (``aohm.model.layers``):

how each blends is ``aohm.model.layer_blend`` (additive offsets in each joint's own frame, the
root's translation added; override towards the layer's pose by the weight).

The film keeps the base beside its frames (``Film.base_roots``, ``base_angles``). A key edit
writes the frame the animator sees; :func:`settle` finds the base key beneath it (each layer
undone, last first), evaluates the base's inbetweens with ``live`` and composes the layers over
the frames that changed. A frame and joint a layer does not touch is the base to the bit, so
weight 0, a mute or removing a layer gives back exactly the film beneath.

A joint a full-weight override holds shows the layer whatever the base does; an edit of such a
joint in the base cannot be seen, so it is not taken (the base keeps its state there).
"""

from __future__ import annotations

import numpy as np

from aohm.model.film import Film
from aohm.model.layer_blend import (  # noqa: F401
    compose,
    edit_offsets,
    flatten,
    layer_of_edit,
    recompose,
    rotation_vectors,
    uncompose,
    vector_rotations,
)
from aohm.model.layer_blend import set_layers as _set_layers


def set_layers(film: Film, layers) -> tuple[int, int] | None:
    """``aohm.model.layer_blend.set_layers``, then the pins held again over the frames the
    layers composed (pins act after the layers); returns the frames that may have changed."""
    got = _set_layers(film, layers)
    if film.pins and got is not None:
        from aohm.interp import pins

        rows = np.arange(*got)
        pins.hold(film, rows, keys=True)
        pins.hold(film, rows)
    return got


# --- the live hooks -----------------------------------------------------------------------------
def _stale_rows(film: Film) -> np.ndarray:
    n = len(film)
    mask = np.zeros(n, bool)
    for lo, hi, _ in film.stale or ():
        mask[max(lo, 0) : min(hi, n)] = True
    return np.flatnonzero(mask)


def _take_edits(film: Film, rows: np.ndarray) -> None:
    """Frames ``rows`` (marked changed) may hold poses the animator set over the layers: where
    one differs from the base composed with the layers, the base beneath it is found."""
    if not len(rows):
        return
    expect_r, expect_a = compose(film, rows, film.base_roots[rows], film.base_angles[rows])
    shown_r, shown_a = film.roots[rows], film.angles[rows]
    changed = (shown_a != expect_a).any(axis=2)  # (R, J)
    root_changed = (shown_r != expect_r).any(axis=1)
    if not (changed.any() or root_changed.any()):
        return
    hit = np.flatnonzero(changed.any(axis=1) | root_changed)
    r = rows[hit]
    br, ba, lost, lost_root = uncompose(film, r, shown_r[hit], shown_a[hit], film.base_angles[r])
    take = changed[hit] & ~lost
    film.base_angles[r] = np.where(take[:, :, None], ba, film.base_angles[r])
    tr = root_changed[hit] & ~lost_root
    film.base_roots[r] = np.where(tr[:, None], br, film.base_roots[r])


class _Beneath:
    """While open, the film's frames are its base and it has no layers (``live`` sees the
    keys as keyed); on closing the layered frames come back."""

    def __init__(self, film: Film):
        self.film = film

    def __enter__(self):
        f = self.film
        self.layers, self.shown = f.layers, (f.roots, f.angles)
        f.roots, f.angles, f.layers = f.base_roots, f.base_angles, None
        return f

    def __exit__(self, *exc):
        f = self.film
        f.base_roots, f.base_angles = f.roots, f.angles
        f.roots, f.angles = self.shown
        f.layers = self.layers
        return False


def settle(film: Film, plain):
    """``live.settle`` for a film with layers: the edits are found in the base, the base's
    inbetweens evaluated by ``plain`` (live's own settle), the layers composed over every frame
    that changed. Returns what ``plain`` does, widened to the frames edited."""
    rows = _stale_rows(film)
    _take_edits(film, rows)
    with _Beneath(film):
        got = plain(film)
    spans = [] if got is None else [got]
    if len(rows):
        spans.append((int(rows[0]), int(rows[-1]) + 1))
    if not spans:
        return None
    a, b = min(s[0] for s in spans), max(s[1] for s in spans)
    recompose(film, np.arange(a, b))
    return a, b


def evaluate(film: Film, plain) -> Film:
    """``live.evaluate`` for a film with layers: the base evaluated, every frame composed."""
    _take_edits(film, _stale_rows(film))
    with _Beneath(film):
        plain(film)
    recompose(film, np.arange(len(film)))
    return film


def beneath(film: Film, edit):
    """Run ``edit`` (film → (film, report)) on the film's base, then put the layers back over
    what it made (their frame numbers as they were): INTER-POL of a layered film."""
    base = film.copy()
    settle_first = base.stale is not None
    if settle_first:
        from aohm.interp import live

        live.settle(base)
    layers = base.layers or ()
    set_layers(base, None)
    base.pins = None  # the pins go over the layers: the caller holds them again
    made, report = edit(base)
    n = len(made)
    kept = tuple(lay for lay in layers if lay.first <= n)
    if kept:
        kept = tuple(lay.with_(last=min(lay.last, n)) for lay in kept)
        set_layers(made, kept)
    return made, report


def reduce_beneath(film: Film, reduce):
    """``reduce`` (film → ``aohm.interp.reduce.Reduction``) of the keys beneath a film's layers:
    the fewest keys for the base, the layers kept over it (Reduce keys of a layered capture).
    A film without layers is reduced as it is. The film's pins go back over the result and hold
    again (its keys were chosen from the frames as shown, pins held)."""
    got = _reduce_layered(film, reduce)
    if film.pins and not got.film.pins and len(got.film) == len(film):
        from aohm.interp import live
        from aohm.interp.pins import set_pins

        live.settle(got.film)
        set_pins(got.film, film.pins)
        live.settle(got.film)
    return got


def _reduce_layered(film: Film, reduce):
    if not film.layers:
        return reduce(film)
    from dataclasses import replace

    got = {}

    def run(base):
        got["r"] = reduce(base)
        return got["r"].film, None

    out, _ = beneath(film, run)
    return replace(got["r"], film=out)


def past_limits(film: Film) -> list[dict]:
    """Where a playing layer would push a joint past its limits: runs of frames in which a joint
    the layer moves is outside its limits in the layers' composition as their offsets give it,
    while the base beneath is inside them. The frames shown stop the joint at its limit (a joint
    never leaves its limits, thesis section 2.3); this says where, so the animator can lower the
    layer's weight or its keys. Each run: layer, joint, 1-based first and last frame."""
    from aohm.model.layer_blend import compose
    from aohm.model.layers import playing
    from aohm.model.pose import limit_mask

    if not film.layers:
        return []
    sk = film.skeleton
    out = []
    for lay in playing(film.layers):
        js = np.flatnonzero(lay.joints)
        a, b = lay.span
        a, b = max(a, 0), min(b, len(film))
        if not len(js) or b <= a:
            continue
        rows = np.arange(a, b)
        _, pushed_to = compose(film, rows, film.base_roots[a:b], film.base_angles[a:b], limits=False)
        pushed = ~limit_mask(sk, pushed_to, js) & limit_mask(sk, film.base_angles[a:b], js)
        for k, j in enumerate(js):
            edges = np.flatnonzero(np.diff(np.r_[0, pushed[:, k].astype(int), 0]))
            for s, e in zip(edges[::2], edges[1::2]):
                out.append({"layer": lay.name, "joint": sk.names[j], "first": a + int(s) + 1, "last": a + int(e)})
    return out


def past_limits_words(row: dict) -> str:
    frames = f"frame {row['first']}" if row["first"] == row["last"] else f"frames {row['first']}-{row['last']}"
    return f"layer {row['layer']} is stopped at {row['joint']}'s limits at {frames}"
