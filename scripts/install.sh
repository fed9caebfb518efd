#!/bin/sh
# Installs AOHM and what it needs on a Debian machine (README.md).
#   sh scripts/install.sh          the program (editable install), the Qt/OpenGL system libraries and
#                                  Xvfb (the README's line for a machine without a screen uses it)
#   sh scripts/install.sh --test   the same plus the test and benchmark extras
# System packages are only installed when missing and when running as root (apt-get).
set -eu
cd "$(dirname "$0")/.."

want_test=no
[ "${1:-}" = "--test" ] && want_test=yes

# Qt's xcb platform plugin and Mesa's OpenGL/EGL (llvmpipe) libraries; Xvfb (xvfb-run needs
# xauth) for the editor without a screen and for the widget tests.
pkgs="libxcb-icccm4 libxcb-keysyms1 libxcb-xinerama0 libxcb-randr0 libxcb-render-util0 libxcb-shape0 libxcb-xkb1 libxkbcommon-x11-0 libxcb-cursor0 libegl1 libgl1 libglx-mesa0 libegl-mesa0 libfontconfig1 libdbus-1-3 xvfb xauth"
if command -v dpkg-query >/dev/null 2>&1 && command -v apt-get >/dev/null 2>&1; then
    missing=""
    for p in $pkgs; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
    done
    if [ -n "$missing" ]; then
        if [ "$(id -u)" = 0 ]; then
            echo "installing system packages:$missing"
            apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
        else
            echo "note: missing system packages (install them as root):$missing" >&2
        fi
    fi
fi

if [ "$want_test" = yes ]; then
    python -m pip install -q --disable-pip-version-check -e '.[test,bench]'
else
    python -m pip install -q --disable-pip-version-check -e .
fi
