"""The window's view functions (Appendix B, main mode and View menu): SET-VIEW between the
multi-view and one view, the layouts, perspective or parallel projection, SCALE, and X-ray
over the shaded solid boxes. The drawing is the canvas's."""

from __future__ import annotations

from aohm.ui import dialogs


class ViewOperations:
    def __init__(self, window):
        self.window = window
        self.single = "front"  # the single view SET-VIEW goes back to

    def set_layout(self, layout: str):
        self.window.canvas.set_layout(layout)
        self.window.actions[f"view_{layout}"].setChecked(True)

    def toggle_multi_view(self):
        """SET-VIEW: multi-view ↔ the last single view (front by default)."""
        layout = self.window.canvas.views.layout
        if layout == "quad":
            self.set_layout(self.single)
        else:
            self.single = layout
            self.set_layout("quad")

    def xray(self, on: bool):
        """X-ray needs the solid boxes: turning it on shows them."""
        w = self.window
        if on and not w.actions["solid"].isChecked():
            w.actions["solid"].setChecked(True)
            w.canvas.set_solid(True)
        w.canvas.set_xray(on)

    def set_perspective(self, on: bool):
        w = self.window
        w.canvas.set_perspective(bool(on))
        w.actions["perspective"].setChecked(bool(on))
        w.say("perspective projection" if on else "parallel projection")

    def ask_scale(self):
        """SCALE (Fig. B.4): a percentage of the present scale; out of 1 to 10000 % is refused."""
        w = self.window
        present = w.canvas.views.scale_percent
        pct = dialogs.ask_float(
            w, "SCALE", f"scale by a percentage of the present scale ({present:g}%):", 100.0, 1.0, 1000.0
        )
        if pct:
            w.canvas.scale_by(pct)
            w.say(f"scale {w.canvas.views.scale_percent:.4g}%")
