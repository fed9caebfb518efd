"""Stage 2 (thesis section 3.2.2, and beyond it): contacts held still, feet kept on the floor.

Per gap between two key-frames, after stage 1:

1. **Contacts.** A hand or a foot (``aohm.interp.contacts``) whose end is within a tolerance
   (1 cm) at both keys is held on the line between its two key positions, with zero slide. The
   body moves as stage 1 moved it and each held limb is solved by reach. (The thesis instead
   translates the body to hold a single planted effector; with the root on its own spline,
   reach keeps the motion closer to the real thing — on captures with keys every 5 frames,
   0.41× the slerp baseline's error against 0.67× with the translation.) The ankle (wrist)
   travels on the sphere about the contact point (radius: the frame's own ankle-to-end
   distance; its direction slerped between the keys), so a foot that changes orientation turns
   about its contact point; the knee (elbow) keeps the side it bends towards in the stage 1
   pose (a pole target, well defined even for a straight leg, where the swivel angle is not);
   the ankle then turns the foot back onto the contact point. Where the legs cannot reach
   because the body moved too far from the feet, the root is first lowered just enough (the
   classic fix; reported in cm).
   A limb whose end already is where it must be is not touched: equal keys give equal frames.
2. **The floor** (y = 0 unless told otherwise). In a gap where a contact is held, a swing foot
   that would dip under the floor is lifted by its own leg's reach. In a gap with no held
   contact, the body is moved vertically: where both keys have a foot on the floor (within the
   tolerance) the lowest foot point is kept on it — support passes from one foot to the other
   and the body never floats — and elsewhere (a jump) it is only raised out of the floor.
"""

from aohm.interp.contacts import Contact
from aohm.interp.stage_two.floor import foot_points, smooth_lift
from aohm.interp.stage_two.hold import bend_poles, hold_limb, reach_limb
from aohm.interp.stage_two.order import plant
from aohm.interp.stage_two.report import StageTwo

__all__ = ["StageTwo", "plant", "bend_poles", "hold_limb", "reach_limb", "foot_points", "smooth_lift", "Contact"]
