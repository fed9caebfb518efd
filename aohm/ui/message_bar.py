"""The message panel at the top of the window (thesis 4.2, Appendix B): film name, the frame
under consideration, the total frames — and the last message (a refused rotation, an
unreachable goal, what an export dropped)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFrame, QHBoxLayout, QLabel, QSizePolicy

from aohm.editor.session import Session, count_of

COLOURS = {"info": "#1d3b5a", "warning": "#8a5a00", "error": "#a01010"}


class MessageBar(QFrame):
    def __init__(self, session: Session, parent=None):
        super().__init__(parent)
        self.setObjectName("messageBar")
        self.setFrameShape(QFrame.StyledPanel)
        self.film_label = QLabel()
        self.frame_label = QLabel()
        self.message_label = QLabel()
        self.message_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.message_label.setWordWrap(False)
        self.message_label.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        # a long message is cut to the space there is (the whole text is in the tooltip);
        # it must never make the window wider
        self.message_label.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Preferred)
        self.message_label.setMinimumWidth(0)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(8, 3, 8, 3)
        lay.addWidget(self.film_label)
        lay.addSpacing(24)
        lay.addWidget(self.frame_label)
        lay.addStretch(1)
        lay.addWidget(self.message_label, 3)
        self.last_message = ("", "info")
        self.bind(session)

    def bind(self, session: Session) -> None:
        self.session = session
        ev = session.events
        for e in (ev.film, ev.frame, ev.modified, ev.path):
            e.connect(self._refresh)
        ev.message.connect(self.show_message)
        self._refresh()

    def _refresh(self, *_):
        st = self.session.status()
        star = " *" if st["modified"] else ""
        self.film_label.setText(f"<b>Film:</b> {st['name']}{star}")
        if st["current"]:
            kind = "key-frame" if st["is_key"] else "inbetween"
            if st.get("own_keys"):
                kind += " · keyed on their own: " + ", ".join(st["own_keys"])
            elif st.get("baked"):
                kind += ", baked"
            self.frame_label.setText(
                f"<b>Frame</b> {st['current']} of {st['frames']} ({kind}) · "
                f"{count_of(st['keys'], 'key-frame')} · {st['fps']:g} fps"
            )
        else:
            self.frame_label.setText(f"<b>No frame</b> · {count_of(st['frames'], 'frame')} · the pose is not saved yet")

    def show_message(self, text: str, level: str = "info") -> None:
        self.last_message = (text, level)
        colour = COLOURS.get(level, COLOURS["info"])
        self.message_label.setStyleSheet(f"color: {colour};" + (" font-weight: bold;" if level == "error" else ""))
        self.message_label.setText(text)
        self.message_label.setToolTip(text)
        self._fit()

    def _fit(self):
        text = self.last_message[0]
        width = self.message_label.width()
        shown = self.message_label.fontMetrics().elidedText(text, Qt.ElideRight, max(width, 40))
        self.message_label.setText(shown)

    def resizeEvent(self, e):
        super().resizeEvent(e)
        self._fit()
