"""Undoable edits of a film's animation layers: add, remove, reweight, mute, solo,
rename and reorder; and a pose edit made while a layer is active, which keys that layer.

A layer edit changes only the layers, never the base beneath them, so each step keeps the
layers before and after it (small, immutable) and composes the frames again: undo gives the
frames back to the bit. A weight slider's drag is one gesture: its steps merge into one.
"""

from __future__ import annotations

from aohm.editor.commands import Command, PoseEdit
from aohm.editor.session import Session, new_revision
from aohm.errors import AohmError
from aohm.interp.layers import set_layers
from aohm.model.layer_blend import keyed_layer
from aohm.model.layers import Layer, LayerError, check_name, check_weight, find


class LayerEdit(Command):
    """The film's layers become ``layers``; undo puts back the ones before."""

    def __init__(self, session: Session, layers, label: str, gesture=None):
        session.settle()  # the base is current before the layers go over it
        self.session = session
        self.before = tuple(session.film.layers or ())
        self.after = tuple(layers)
        self.label, self.gesture = label, gesture
        self.before_revision, self.after_revision = session.revision, new_revision()

    def _put(self, layers, revision) -> None:
        s = self.session
        if s.film.stale is not None:
            s.settle()
        set_layers(s.film, layers)
        if s.current is not None:
            s.pose = s.film.load_frame(s.current)
        s._set_revision(revision)
        s.events.film.emit(s.film)
        s.events.pose.emit(s.pose)

    def do(self) -> None:
        self._put(self.after, self.after_revision)

    def undo(self) -> None:
        self._put(self.before, self.before_revision)

    def merge(self, later: Command) -> bool:
        if self.gesture is None or type(later) is not type(self) or later.gesture != self.gesture:
            return False
        self.after, self.after_revision, self.label = later.after, later.after_revision, later.label
        return True

    def is_noop(self) -> bool:
        return len(self.before) == len(self.after) and all(a.same(b) for a, b in zip(self.before, self.after))


def _layers(session: Session) -> list[Layer]:
    return list(session.film.layers or ())


def _changed(session: Session, name: str, **fields) -> tuple[list[Layer], Layer]:
    """The film's layers with layer ``name`` changed in ``fields`` (LayerError if there is none),
    and the changed layer."""
    layers = _layers(session)
    i = find(layers, name)
    layers[i] = layers[i].with_(**fields)
    return layers, layers[i]


class AddLayer(LayerEdit):
    def __init__(self, session: Session, layer: Layer):
        check_name(layer.name)
        layers = _layers(session)
        if any(lay.name == layer.name for lay in layers):
            raise LayerError(f"the film has a layer called {layer.name!r} already")
        if not 1 <= layer.first <= layer.last <= len(session.film):
            raise LayerError(
                f"range {layer.first} to {layer.last} is outside the film (frames 1 to {len(session.film)})"
            )
        super().__init__(session, (*layers, layer), f"add layer {layer.name}")


class RemoveLayer(LayerEdit):
    def __init__(self, session: Session, name: str):
        layers = _layers(session)
        del layers[find(layers, name)]
        super().__init__(session, layers, f"remove layer {name}")


class SetLayerWeight(LayerEdit):
    def __init__(self, session: Session, name: str, weight, gesture=None):
        layers, layer = _changed(session, name, weight=check_weight(weight))
        super().__init__(session, layers, f"layer {name} at weight {layer.weight:.3g}", gesture)


class MuteLayer(LayerEdit):
    def __init__(self, session: Session, name: str, mute: bool = True):
        layers, _ = _changed(session, name, mute=bool(mute))
        super().__init__(session, layers, f"{'mute' if mute else 'unmute'} layer {name}")


class SoloLayer(LayerEdit):
    def __init__(self, session: Session, name: str, solo: bool = True):
        layers, _ = _changed(session, name, solo=bool(solo))
        super().__init__(session, layers, f"{'solo' if solo else 'unsolo'} layer {name}")


class RenameLayer(LayerEdit):
    def __init__(self, session: Session, name: str, new: str):
        layers = _layers(session)
        i = find(layers, name)
        check_name(new)
        if new != name and any(lay.name == new for lay in layers):
            raise LayerError(f"the film has a layer called {new!r} already")
        layers[i] = layers[i].with_(name=new)
        super().__init__(session, layers, f"rename layer {name} to {new}")


class MoveLayer(LayerEdit):
    """A layer to place ``to`` (0-based) in the order the layers act in."""

    def __init__(self, session: Session, name: str, to: int):
        layers = _layers(session)
        i = find(layers, name)
        if not 0 <= int(to) < len(layers):
            raise AohmError(f"layer place {to + 1} does not exist (the film has {len(layers)} layers)")
        lay = layers.pop(i)
        layers.insert(int(to), lay)
        super().__init__(session, layers, f"move layer {name} to place {int(to) + 1}")


class LayerKeyEdit(LayerEdit):
    """A pose edit made while a layer is active: it goes into that layer as a key at the
    edited frame (``aohm.model.layer_blend.keyed_layer``), not into the keys beneath; the base
    stays as it is. A drag's steps merge into one undo step, as the pose edit's would."""

    def __init__(self, session: Session, edit: PoseEdit, name: str):
        if edit.frame is None:
            raise AohmError("a layer's keys are on frames of the film: go to a frame first")
        session.settle()
        layers = _layers(session)
        i = find(layers, name)
        if layers[i].mute:
            raise LayerError(f"layer {name} is muted: unmute it to edit it")
        layers[i] = keyed_layer(session.film, layers[i], edit.frame, edit.before, edit.after)
        self.frame = edit.frame
        super().__init__(session, layers, f"{edit.label} in layer {name}", edit.gesture)
        self.notes = list(edit.notes)

    def merge(self, later: Command) -> bool:
        return getattr(later, "frame", None) == self.frame and super().merge(later)
