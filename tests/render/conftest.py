import pytest


@pytest.fixture(scope="session")
def gl():
    """The shared off-screen EGL context, or a skip naming why there is none."""
    from aohm.render.offscreen import RenderError, standalone_context

    try:
        return standalone_context()
    except RenderError as e:
        pytest.skip(str(e))


@pytest.fixture(scope="session")
def offscreen(gl):
    from aohm.render.offscreen import OffscreenRenderer

    return OffscreenRenderer(320, 240, ctx=gl)
