"""What the curve editor's plot does with the mouse and the keys (``aohm.ui.curve_view`` draws
it): select and drag a key's value, drag a free key's handle or a gap's ease, scrub, zoom, pan,
fit all (Home) and frame the selected key (F). Every edit is an editor command pushed on the
window's undo stack; a key's value stops at the joint's limits by the editor's own rule."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, Qt
from PySide6.QtWidgets import QMenu

from aohm.editor import commands as C
from aohm.editor import key_edits as K
from aohm.editor.dof_limits import allowed_intervals, drag_stop
from aohm.errors import AohmError
from aohm.model.gaps import TANGENTS
from aohm.ui.curve_channels import BODY, key_rows

GRAB = 7.0


class CurveEditing:
    """A mixin of :class:`aohm.ui.curve_view.CurveEditor`: its input, on its geometry."""

    # --- what is under the pointer ----------------------------------------------------------
    def hit(self, pos: QPointF):
        """("ease", which, row, next) | ("handle", side, id, row) | ("key", id, row) | None."""
        film = self.session.film
        chans = self._channel_map()
        if self.selected_key and self.selected_key[0] in chans:
            cid, row = self.selected_key
            ease = self.ease_points(row)
            bottom = self._plot().bottom()
            if ease is not None and bottom - 10 <= pos.y() <= bottom + 2:
                for which in (0, 1):
                    if abs(pos.x() - ease[which]) <= GRAB:
                        return ("ease", which, row, ease[2])
            if TANGENTS[int(film.tangent[row])] == "free":
                _, hin, hout = self.handle_points(chans[cid], row)
                for side, h in ((-1, hin), (1, hout)):
                    if np.hypot(h.x() - pos.x(), h.y() - pos.y()) <= GRAB:
                        return ("handle", side, cid, row)
        best = None
        f0, f1, _, _ = self._view()
        for cid, ch in chans.items():
            keys = key_rows(film, cid)
            keys = keys[(keys >= np.floor(f0) - 2) & (keys <= np.ceil(f1))]
            if not len(keys):
                continue
            d = np.hypot(self.x_of(keys + 1) - pos.x(), self.y_of(ch.values[keys]) - pos.y())
            k = int(np.argmin(d))
            if d[k] <= GRAB and (best is None or d[k] < best[0]):
                best = (float(d[k]), cid, int(keys[k]))
        return None if best is None else ("key", best[1], best[2])

    def select_key(self, cid, row) -> None:
        self.selected_key = None if cid is None else (cid, int(row))
        self.invalidate()
        self.keySelected.emit(None if cid is None else (cid, int(row) + 1))

    # --- mouse --------------------------------------------------------------------------------
    def mousePressEvent(self, e) -> None:
        pos = e.position()
        film = self.session.film
        if e.button() == Qt.MiddleButton:
            self._drag = {"pan": pos, "view": self._view()}
            return
        if e.button() != Qt.LeftButton or not len(film):
            return
        self.view = self._view()  # the scale holds still while dragging
        got = self.hit(pos)
        if got and got[0] == "ease":
            _, which, row, nxt = got
            self._drag = {"ease": which, "row": row, "next": nxt, "value": film.ease[row].copy(), "at": pos}
        elif got and got[0] == "handle":
            self._drag = {"handle": got[1], "cid": got[2], "row": got[3], "tension": None, "at": pos}
        elif got:
            _, cid, row = got
            self.select_key(cid, row)
            self._guarded(self.session.go_to, row + 1)
            ch = self._channel_map()[cid]
            start = float(ch.values[row])
            base = 0.0 if cid.joint is BODY else float(film.angles[row, cid.joint, cid.dof]) - start
            self._drag = {
                "key": (cid, row),
                "start": start,
                "base": base,
                "at": pos,
                "gesture": C.new_gesture("curve"),
                "said": False,
            }
            if cid.joint is not BODY:  # the arc the drag may take, the other two held (editor's rule)
                j, k = cid.joint, cid.dof
                self._drag["arcs"] = allowed_intervals(self.session.skeleton, j, film.angles[row, j], k)
            self.session.begin_gesture()
            self.readout = f"{ch.label} {start:.2f}{ch.unit} · frame {row + 1}"
        else:
            self._drag = {"scrub": True}
            self._scrub(pos.x())
        self.update()

    def _scrub(self, x: float) -> None:
        n = len(self.session.film)
        f = min(max(int(round(self.frame_at(x))), 1), n)
        if f != self.session.current:
            self._guarded(self.session.go_to, f)

    def mouseMoveEvent(self, e) -> None:
        d = self._drag
        if d is None:
            return
        pos = e.position()
        d["at"] = pos
        if "pan" in d:
            f0, f1, v0, v1 = d["view"]
            r = self._plot()
            df = (pos.x() - d["pan"].x()) / r.width() * (f1 - f0)
            dv = (pos.y() - d["pan"].y()) / r.height() * (v1 - v0)
            self.view = (f0 - df, f1 - df, v0 + dv, v1 + dv)
            self.invalidate()
        elif d.get("scrub"):
            self._scrub(pos.x())
        elif "key" in d:
            cid, row = d["key"]
            self.set_key_value(cid, row, self.value_at(pos.y()), d["base"], d["gesture"], d)
            ch = self._channel_map().get(cid)
            if ch is not None:
                self.readout = f"{ch.label} {float(ch.values[row]):.2f}{ch.unit} · frame {row + 1}"
            self.update()
        elif "ease" in d:
            self._drag_ease(d, pos)
        elif "handle" in d:
            self._drag_handle(d, pos)

    def mouseReleaseEvent(self, e) -> None:
        d, self._drag = self._drag, None
        self.readout = ""
        if d is None:
            return
        if "key" in d:
            self._guarded(self.session.settle)  # the inbetweens follow the dragged key
        elif "ease" in d and not np.array_equal(d["value"], self.session.film.ease[d["row"]]):
            row, (ein, eout) = d["row"], d["value"]
            self.push(lambda: K.SetEase(self.session, row + 1, float(ein), float(eout)))
        elif "handle" in d and d["tension"] is not None:
            row, t = d["row"], d["tension"]
            self.push(lambda: K.SetTension(self.session, row + 1, t))
        self.invalidate()

    def _drag_ease(self, d, pos) -> None:
        row, nxt = d["row"], d["next"]
        span = nxt - row
        u = (self.frame_at(pos.x()) - (row + 1)) / span
        ein, eout = self.session.film.ease[row]
        if d["ease"] == 0:
            ein = float(np.clip(u, 0.0, 1.0 - eout))
        else:
            eout = float(np.clip(1.0 - u, 0.0, 1.0 - ein))
        d["value"] = np.array([ein, eout])
        self.readout = f"ease in {ein:.2f}, ease out {eout:.2f} (of the gap {row + 1}–{nxt + 1})"
        self.update()

    def _drag_handle(self, d, pos) -> None:
        """A free key's handle: the pointer's slope sets the key's tension, (1 − t) times the
        slope through its neighbouring keys (Kochanek–Bartels with c = b = 0)."""
        film = self.session.film
        cid, row = d["cid"], d["row"]
        ch = self._channel_map()[cid]
        keys = key_rows(film, cid)
        i = int(np.searchsorted(keys, row))
        if i == 0 or i + 1 >= len(keys):
            self.readout = "the first and last keys' tangents follow their one neighbour"
            return
        prev, nxt = int(keys[i - 1]), int(keys[i + 1])
        through = (ch.values[nxt] - ch.values[prev]) / (nxt - prev)
        df = self.frame_at(pos.x()) - (row + 1)
        if abs(df) < 1e-6 or abs(through) < 1e-12:
            return
        slope = (self.value_at(pos.y()) - ch.values[row]) / df
        d["tension"] = float(np.clip(1.0 - slope / through, -1.0, 1.0))
        self.readout = f"{ch.label}: tension {d['tension']:.2f} at key-frame {row + 1}"
        self.update()

    def wheelEvent(self, e) -> None:
        steps = e.angleDelta().y() / 120.0
        if not steps:
            return
        f0, f1, v0, v1 = self._view()
        k = 0.8**steps
        pos = e.position()
        if e.modifiers() & Qt.ControlModifier:
            v = self.value_at(pos.y())
            self.view = (f0, f1, v + (v0 - v) * k, v + (v1 - v) * k)
        else:
            f = self.frame_at(pos.x())
            self.view = (f + (f0 - f) * k, f + (f1 - f) * k, v0, v1)
        self.invalidate()

    def keyPressEvent(self, e) -> None:
        if e.key() == Qt.Key_Home:
            self.fit_all()
        elif e.key() in (Qt.Key_F, Qt.Key_Period):
            self.frame_selected()
        else:
            super().keyPressEvent(e)

    def contextMenuEvent(self, e) -> None:
        frame = self.tangent_frame()
        if frame is None:
            return
        menu = QMenu(self)
        now = TANGENTS[int(self.session.film.tangent[frame - 1])]
        for kind in TANGENTS:
            a = menu.addAction(f"{kind} tangent")
            a.setCheckable(True)
            a.setChecked(kind == now)
            a.triggered.connect(lambda _=False, k=kind: self.set_tangent(k))
        menu.exec(e.globalPos())

    # --- edits -----------------------------------------------------------------------------------
    def tangent_frame(self) -> int | None:
        """The key a tangent button acts on: the selected key, else the current frame if a key."""
        film = self.session.film
        if self.selected_key:
            return self.selected_key[1] + 1
        cur = self.session.current
        if cur and (film.keys[cur - 1] or film.joint_keys[cur - 1].any()):
            return cur
        return None

    def set_tangent(self, kind: str) -> None:
        frame = self.tangent_frame()
        if frame is None:
            self.session.say("select a key first (click its mark in the curves)", "error")
            return
        self.push(lambda: K.SetTangent(self.session, [frame], kind))

    def set_key_value(self, cid, row: int, value: float, base: float = 0.0, gesture=None, drag=None):
        """Set the channel's value at key ``row`` (the frame under consideration, a key being
        dragged). A joint's value past its limits stops at the boundary of the allowed arc the
        drag began in, the other two degrees of freedom held (``dof_limits.drag_stop``), and
        says so once per drag with the message the sliders give."""
        s = self.session
        if s.current != row + 1:
            self._guarded(s.go_to, row + 1)
        if cid.joint is BODY:
            root = s.pose.root.copy()
            root[cid.dof] = value
            return self.push(lambda: C.TranslateBody(s, to=root, gesture=gesture), quiet=True)
        j, k = cid.joint, cid.dof
        stored = base + float(value)
        state = s.film.angles[row, j]
        start = base + drag["start"] if drag else float(state[k])
        stop = drag_stop(s.skeleton, j, state, k, start, stored, drag.get("arcs") if drag else None)
        if stop is not None:
            stored = stop.value
            if drag is None or not drag["said"]:
                s.say(stop.message, "warning")
                if drag is not None:
                    drag["said"] = True
        return self.push(lambda: C.RotateJoint(s, j, k, stored, gesture=gesture, stop_at_limit=True), quiet=True)

    def _guarded(self, fn, *args):
        try:
            return fn(*args)
        except AohmError as err:
            self.session.say(str(err), "error")
        return None
