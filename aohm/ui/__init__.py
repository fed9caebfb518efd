"""PySide6 widgets: the main window, panels, canvas, dialogs and undo adapters."""
