"""The window's file functions (Appendix B, FILM mode): LOAD-FILM, SAVE-FILM (AS), BVH import
and export, the raster films (export images / video, LOAD-RASTER), the progress dialog they
share, where file dialogs start (save dialogs in the folder last saved to), and the offer to save unsaved changes before a film is
replaced. The reading and writing are the session's and aohm.io's; this module asks and says.

Opening and saving go through :meth:`FileOperations.open_path` and :meth:`FileOperations.save`
only (menus, drops, the command line), so what hooks them (:mod:`aohm.ui.autosave`) sees all."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QProgressDialog

from aohm.editor import commands as C
from aohm.editor.files import export_message, open_film
from aohm.editor.session import count_of
from aohm.errors import AohmError
from aohm.io.raster import gif_note, load_raster
from aohm.io.units import UNIT_WORDS, UNITS, guess_unit, scaled_film
from aohm.ui import dialogs, playblast
from aohm.ui.autosave import settings

#: QSettings key: the folder the last film, BVH or picture was saved to (save dialogs start there)
SAVE_FOLDER_KEY = "files/last_save_folder"


class FileOperations:
    def __init__(self, window):
        self.window = window
        self.opened_from: Path | None = None  # the folder of the file last opened
        self.raster_player = None

    @property
    def session(self):
        return self.window.session

    def say(self, text: str, level: str = "info") -> None:
        self.window.say(text, level)

    def progress(self, title):
        """A window-modal progress dialog and the ``report(done, total)`` / ``report(fraction)``
        callback that moves it (and keeps the window painting)."""
        dlg = QProgressDialog(title, None, 0, 1000, self.window)
        dlg.setWindowModality(Qt.WindowModal)
        dlg.setMinimumDuration(300)
        dlg.setValue(0)

        def report(*args):
            if len(args) >= 2 and args[1]:
                frac = float(args[0]) / float(args[1])
            elif args:
                frac = float(args[0])
            else:
                return
            dlg.setValue(int(1000 * min(max(frac, 0.0), 1.0)))
            QApplication.processEvents()

        return dlg, report

    # --- reading ---------------------------------------------------------------------------
    def open_path(self, path) -> bool:
        """LOAD-FILM of ``path`` (a .film, a joint.file or a .bvh); True if it was opened. The
        menus, a drop on the window and the command line all open through here, so a BVH
        import's notes are shown however it was opened."""
        w = self.window
        name = Path(path).name
        self.opened_from = Path(path).resolve().parent
        dlg, report = self.progress(f"Reading {name}…")
        try:
            cmd = w.push(lambda: C.LoadFilm(self.session, path, progress=report), quiet=True)
        finally:
            dlg.close()
        if cmd is None:
            return False
        film = self.session.film
        level = "warning" if cmd.notes else "info"
        if cmd.imported:
            counts = (
                f"{count_of(len(film), 'frame')}, {count_of(len(self.session.skeleton), 'joint')}, {film.fps:g} fps"
            )
            msg = f"imported {name}: {counts}"
            height = self.session.skeleton.height
            unit, why = guess_unit(height) if Path(path).suffix.lower() == ".bvh" else ("cm", "")
            if unit != "cm":
                # opened as it is (the command line, a drop, Open) is not asked about its unit
                # (Import BVH… is), but told, first, where the message bar has room for it
                msg = (
                    f"{name} looks like {UNIT_WORDS[unit]} ({height:.4g} units tall): File → Import BVH… "
                    f"reads it so — {counts}; {why}"
                )
                level = "warning"
        else:
            msg = f"opened {name}: {count_of(len(film), 'frame')}"
        self.say(msg + (" — " + "; ".join(cmd.notes) if cmd.notes else ""), level)
        w._guard(w.canvas.frame_film)
        return True

    def load_film(self):
        if not self.may_discard():
            return
        path = dialogs.ask_open_path(self.window, directory=str(self.directory()))
        if path:
            self.open_path(path)

    def import_bvh(self):
        """Import BVH: the capture as a new film, or its frames after the last frame or at the
        current frame when it is on the film's figure (asked after reading it)."""
        path = dialogs.ask_open_path(
            self.window, "Import BVH", "BVH motion capture (*.bvh);;All files (*)", str(self.directory())
        )
        if path:
            self.import_path(path)

    def import_path(self, path, where: str | None = None):
        w = self.window
        self.opened_from = Path(path).resolve().parent
        try:
            film, notes = open_film(Path(path))
        except AohmError as e:
            return self.say(str(e), "error")
        film, unit = self._capture_units(path, film, notes)
        if film is None:
            return None
        s = self.session
        can = C.same_figure(s.skeleton, film.skeleton)
        if where is None:
            where = dialogs.ask_destination(
                w,
                "Import BVH",
                f"the {len(film)} frames of {Path(path).name}",
                can,
                "" if can else f"{Path(path).name} is on another figure ({len(film.skeleton)} joints): only a new film",
            )
        if where is None:
            return None
        if where == "new" and unit != "cm":  # scaled: the film read here, not the file again
            if not self.may_discard():
                return None
            cmd = w.push(
                lambda: C.ReplaceFilm(s, film, f"import {Path(path).name} in {unit}", name=Path(path).name, clean=True),
                quiet=True,
            )
            if cmd is not None:
                self.say(f"imported {Path(path).name}: " + "; ".join(notes), "info")
                w._guard(w.canvas.frame_film)
            return cmd
        if where == "new":
            return self.open_path(path) if self.may_discard() else None
        cmd = w.push(lambda: C.PlaceFilm(s, film, where, f"import {Path(path).name}"), quiet=True)
        if cmd is not None:
            self.say(
                f"imported {Path(path).name}: {count_of(cmd.added, 'frame')} "
                f"{'after the last frame' if where == 'append' else 'at the current frame'}"
                + (" — " + "; ".join(notes) if notes else ""),
                "warning" if notes else "info",
            )
            w._guard(w.canvas.frame_film)
        return cmd

    def _capture_units(self, path, film, notes):
        """(film in cm, its unit) for an import; a capture whose height reads as another unit
        (``aohm.io.units.guess_unit``) asks which unit it is in. (None, None) when cancelled."""
        if Path(path).suffix.lower() != ".bvh":
            return film, "cm"
        guess, why = guess_unit(film.skeleton.height)
        if guess == "cm":
            return film, "cm"
        unit = dialogs.ask_units(self.window, Path(path).name, why, guess, list(UNITS))
        if unit is None:
            return None, None
        if unit != "cm":
            film = scaled_film(film, UNITS[unit])
            notes.insert(0, f"read in {UNIT_WORDS[unit]} (× {UNITS[unit]:g}): {why}")
        return film, unit

    # --- writing ---------------------------------------------------------------------------
    def save_film(self) -> bool:
        if self.session.path is None:
            return self.save_film_as()
        return self.save(self.session.path)

    def save_film_as(self) -> bool:
        path = dialogs.ask_save_path(self.window, directory=self.proposed(".film"))
        return bool(path) and self.save(path)

    def export_bvh(self) -> bool:
        path = dialogs.ask_save_path(
            self.window, "Export BVH", "BVH motion capture (*.bvh)", self.proposed(".bvh"), suffix=".bvh"
        )
        return bool(path) and self.save(path)

    def save(self, path) -> bool:
        dlg, report = self.progress(f"Writing {Path(path).name}…")
        try:
            dropped = self.session.save(path, progress=report if str(path).lower().endswith(".bvh") else None)
        except AohmError as e:
            self.say(str(e), "error")
            return False
        except OSError as e:
            self.say(f"{path}: could not save: {e}", "error")
            return False
        finally:
            dlg.close()
        self.remember_save_folder(path)
        if str(path).lower().endswith(".film"):
            self.window.undo_stack.setClean()
        self.say(export_message(path, self.session.film, dropped), "warning" if dropped else "info")
        return True

    def export_images(self) -> bool:
        """File → Export images/video, the playblast (:mod:`aohm.ui.playblast`): view, size,
        frames, fps, and joint dots, onion skin and path only when asked for; the pictures
        are ``aohm render``'s."""
        w = self.window
        blast = playblast.ask(w, self.proposed(".mp4"))
        if blast is None:
            return False
        dlg, report = self.progress(f"Rendering {Path(blast.path).name}…")
        try:
            n = playblast.run(self.session.film, blast, progress=report)
        except AohmError as e:
            self.say(str(e), "error")
            return False
        finally:
            dlg.close()
        self.remember_save_folder(blast.path)
        frames = blast.last - blast.first + 1
        self.say(
            f"wrote {n} picture{'s' if n != 1 else ''} ({blast.width}×{blast.height}, frames {blast.first}–"
            f"{blast.last}) to {blast.path}" + gif_note(blast.path, frames, blast.fps, n)
        )
        return True

    def load_raster(self):
        """LOAD-RASTER: raster films are pictures, played back in their own window, not edited."""
        path = dialogs.ask_open_path(self.window, "Load raster film", dialogs.RASTER_FILTER, str(self.directory()))
        if not path:
            return
        raster = load_raster(path)
        self.raster_player = dialogs.RasterPlayer(raster, Path(path).name, self.window)
        self.raster_player.show()
        self.say(f"raster film {Path(path).name}: {len(raster)} pictures at {raster.fps:g} fps")

    # --- where, and whether ---------------------------------------------------------------
    def directory(self) -> Path:
        """Where file dialogs start: the film's folder, else the folder of the file last opened."""
        if self.session.path:
            return self.session.path.parent
        return self.opened_from or Path.cwd()

    def save_directory(self) -> Path:
        """Where save dialogs start: the folder the last save went to (this run or an earlier
        one), else :meth:`directory`. Starting in the folder of the file the film came from put
        every save of an imported capture in the capture's data folder, wherever the animator
        had saved before."""
        folder = settings().value(SAVE_FOLDER_KEY, "")
        if folder and Path(str(folder)).is_dir():
            return Path(str(folder))
        return self.directory()

    def remember_save_folder(self, path) -> None:
        settings().setValue(SAVE_FOLDER_KEY, str(Path(path).resolve().parent))

    def proposed(self, suffix: str) -> str:
        """A file name for Save As and the exports: the film's name with this suffix, in
        :meth:`save_directory` (an imported walk.bvh proposes walk.film)."""
        stem = Path(self.session.name or "untitled").stem or "untitled"
        return str(self.save_directory() / f"{stem}{suffix}")

    def may_discard(self) -> bool:
        """Before replacing the film: offer to save unsaved changes (undo would also bring them back)."""
        if not self.session.modified:
            return True
        answer = dialogs.ask_save_changes(self.window, self.session.name)
        if answer == "save":
            return self.save_film()
        return answer == "discard"
