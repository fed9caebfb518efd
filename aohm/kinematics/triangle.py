"""The limb's triangle, written once: upper segment, lower segment and the line from the upper
joint to the end (thesis section 3.2.1, step 2: "the elbow's flexion from the distance").

Both directions are here, each in the form that keeps its digits everywhere:

- :func:`triangle` (sides → angles) by the half-angle (Heron) forms. The law of cosines'
  arccos loses half the digits near the straight and the fully folded limb, where the cosine
  is near ±1 and arccos's slope is infinite: a knee 8.9e-7 rad from straight (segments of 45
  and 43 cm) read 3.9e-11 rad off, forty times the 1e-12 this form keeps (tests/kinematics).
- :func:`span` (flexion → the distance) as a sum of positive terms,
  d² = (l_u − l_l)² + 4 l_u l_l cos²(θ/2), which is the law of cosines
  d² = l_u² + l_l² + 2 l_u l_l cos θ rearranged so that nothing cancels near the folded limb.

Each takes a backend ``xp`` (``aohm.kinematics.components``: ``FLOATS`` for one goal,
``ARRAYS`` for many), so the single and the batched solves are the same math.
"""

from __future__ import annotations

from aohm.kinematics.components import ARRAYS


def triangle(lu, ll, d, xp=ARRAYS):
    """(M's flexion, β) in radians for goals at distance d from the upper joint U: the
    triangle's angles by the half-angle (Heron) forms, exact near the straight and the fully
    folded limb. The flexion is π minus the inner angle at the middle joint M (0: straight); β
    is the angle at U between the line to the goal and the upper segment.

    Heron's factors 2(s − side) are differences of nearly equal numbers there: d against
    l_u + l_l near straight, against |l_u − l_l| near folded. So the segments' sum and
    difference are taken with their rounding errors, exactly (Fast2Sum: the longer segment hi,
    the shorter lo, hi + lo = q + e_q and hi − lo = p + e_p), and the factor that cancels is
    the difference with d, exact there (Sterbenz), plus that error; the other two are sums. The plain s = (l_u + l_l + d)/2 rounded
    away 2e-9 rad of a knee 2.4e-7 rad from straight."""
    if isinstance(lu, float) and isinstance(ll, float):  # one limb: its segments in plain Python
        upper_long = lu >= ll
        hi, lo = (lu, ll) if upper_long else (ll, lu)
    else:
        upper_long = lu >= ll
        hi, lo = xp.where(upper_long, lu, ll), xp.where(upper_long, ll, lu)
    q = hi + lo
    e_q = lo - (q - hi)  # hi + lo = q + e_q exactly
    p = hi - lo
    e_p = (hi - p) - lo  # hi − lo = p + e_p exactly
    s2 = d + q  # 2s and 2(s − lo): sums, nothing cancels
    t_lo = d + p
    t_d = xp.pos((q - d) + e_q)  # 2(s − d): small near straight
    t_hi = xp.pos((d - p) - e_p)  # 2(s − hi): small near folded
    if upper_long is True or upper_long is False:
        t_u, t_l = (t_hi, t_lo) if upper_long else (t_lo, t_hi)
    else:
        t_u, t_l = xp.where(upper_long, t_hi, t_lo), xp.where(upper_long, t_lo, t_hi)
    flex = 2.0 * xp.atan2(xp.sqrt(s2 * t_d), xp.sqrt(t_u * t_l))
    beta = 2.0 * xp.atan2(xp.sqrt(t_u * t_d), xp.sqrt(s2 * t_l))
    return flex, beta


def span(lu, ll, flex, xp=ARRAYS):
    """The distance from U to the end joint when M is flexed by ``flex`` radians (0: straight,
    lu + ll; π: folded, |lu − ll|)."""
    c = xp.cos(flex / 2)
    return xp.sqrt((lu - ll) * (lu - ll) + 4.0 * lu * ll * c * c)
