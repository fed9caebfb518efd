"""Drawing the figure: one moderngl renderer, on screen in Qt and off screen (EGL).

Pure numpy parts (geometry, cameras and views, overlay shapes, the glyph atlas) import no
OpenGL, so they can be tested and used for picking without a context; ``renderer`` and
``offscreen`` hold the GL work. Nothing here imports Qt: ``aohm.ui.canvas`` wraps it.
"""
