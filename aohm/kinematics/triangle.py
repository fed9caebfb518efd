"""The limb's triangle, written once: upper segment, lower segment and the line from the upper
joint to the end (thesis section 3.2.1, step 2: "the elbow's flexion from the distance").

Both directions are here, each in the form that keeps its digits everywhere:

- :func:`triangle` (sides → angles) by the half-angle (Heron) forms. The law of cosines'
  arccos loses half the digits near the straight and the fully folded limb, where the cosine
  is near ±1 and arccos's slope is infinite: a knee 1e-8 rad from straight read as 1.5e-8.
- :func:`span` (flexion → the distance) as a sum of positive terms,
  d² = (l_u − l_l)² + 4 l_u l_l cos²(θ/2), which is the law of cosines
  d² = l_u² + l_l² + 2 l_u l_l cos θ rearranged so that nothing cancels near the folded limb.

Each takes a backend ``xp`` (``aohm.kinematics.components``: ``FLOATS`` for one goal,
``ARRAYS`` for many), so the single and the batched solves are the same math.
"""

from __future__ import annotations

from aohm.kinematics.components import ARRAYS, FLOATS


def triangle(lu, ll, d, xp=ARRAYS):
    """(M's flexion, β) in radians for goals at distance d from the upper joint U: the
    triangle's angles by the half-angle (Heron) forms, exact near the straight and the fully
    folded limb. The flexion is π minus the inner angle at the middle joint M (0: straight); β
    is the angle at U between the line to the goal and the upper segment.

    Heron's factors s − side are each a difference of nearly equal numbers there, so they are
    taken in Kahan's order (sides sorted a ≥ b ≥ c; "Miscalculating area and angles of a
    needle-like triangle", 2014): s − a = (c − (a − b))/2, s − b = (c + (a − b))/2,
    s − c = (a + (b − c))/2, s = (a + (b + c))/2, in which every subtraction is exact or of
    exact numbers. The plain s = (lu + ll + d)/2 rounded away 2e-9 rad of a knee 2.4e-7 rad
    from straight."""
    if xp is FLOATS:    # one goal: the sort and the pick in plain Python (a solve's hot path)
        a, b, c = sorted((lu, ll, d), reverse=True)
    else:
        hi, lo = xp.where(lu >= ll, lu, ll), xp.where(lu >= ll, ll, lu)
        a = xp.where(hi >= d, hi, d)
        c = xp.where(lo <= d, lo, d)
        b = xp.where(hi >= d, xp.where(lo >= d, lo, d), hi)
    s2 = a + (b + c)                                            # 2s
    ta, tb, tc = xp.pos(c - (a - b)), xp.pos(c + (a - b)), xp.pos(a + (b - c))   # 2(s − a), 2(s − b), 2(s − c)
    if xp is FLOATS:
        t_u = ta if lu == a else (tb if lu == b else tc)        # 2(s − x) for each side x
        t_l = ta if ll == a else (tb if ll == b else tc)
        t_d = ta if d == a else (tb if d == b else tc)
    else:
        def off(x):
            return xp.where(x == a, ta, xp.where(x == b, tb, tc))

        t_u, t_l, t_d = off(lu), off(ll), off(d)
    flex = 2.0 * xp.atan2(xp.sqrt(s2 * t_d), xp.sqrt(t_u * t_l))
    beta = 2.0 * xp.atan2(xp.sqrt(t_u * t_d), xp.sqrt(s2 * t_l))
    return flex, beta


def span(lu, ll, flex, xp=ARRAYS):
    """The distance from U to the end joint when M is flexed by ``flex`` radians (0: straight,
    lu + ll; π: folded, |lu − ll|)."""
    c = xp.cos(flex / 2)
    return xp.sqrt((lu - ll) * (lu - ll) + 4.0 * lu * ll * c * c)
