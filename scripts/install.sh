#!/bin/sh
# Installs AOHM and what it needs on a Debian machine (README.md).
#   sh scripts/install.sh          the program (editable install), the Qt/OpenGL system libraries and
#                                  Xvfb (the README's line for a machine without a screen uses it)
#   sh scripts/install.sh --test   the same plus the test and benchmark extras
# System packages are only installed when missing and when running as root (apt-get).
#
# Python packages go into a virtual environment: the one that is active, or .venv in the checkout
# (made when missing, git-ignored). A stock Debian has `python3` but no `python`, and its pip
# refuses to install outside a virtual environment (PEP 668, "externally-managed-environment").
# Either way .venv/bin/python is afterwards the interpreter that has AOHM (a link to the active
# environment when there is one), so the README's commands are the same for everyone.
set -eu
cd "$(dirname "$0")/.."

want_test=no
[ "${1:-}" = "--test" ] && want_test=yes
python=${PYTHON:-python3}

command -v "$python" >/dev/null 2>&1 || { echo "install: $python not found; install Python 3.11 or newer (apt-get install python3)" >&2; exit 1; }
"$python" -c 'import sys; sys.exit(sys.version_info < (3, 11))' || {
    echo "install: AOHM needs Python 3.11 or newer; $python is $("$python" -c 'import platform; print(platform.python_version())')" >&2
    exit 1
}

# Qt's xcb platform plugin and Mesa's OpenGL/EGL (llvmpipe) libraries; Xvfb (xvfb-run needs
# xauth) for the editor without a screen and for the widget tests.
pkgs="libxcb-icccm4 libxcb-keysyms1 libxcb-xinerama0 libxcb-randr0 libxcb-render-util0 libxcb-shape0 libxcb-xkb1 libxkbcommon-x11-0 libxcb-cursor0 libegl1 libgl1 libglx-mesa0 libegl-mesa0 libfontconfig1 libdbus-1-3 xvfb xauth"
in_venv() { "$python" -c 'import sys; sys.exit(sys.prefix == sys.base_prefix)'; }
# Debian's python3 makes a virtual environment only with python3-venv (it carries ensurepip)
if ! in_venv && ! "$python" -c 'import ensurepip' >/dev/null 2>&1; then
    pkgs="$pkgs python3-venv"
fi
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

if in_venv; then
    prefix=$("$python" -c 'import sys; print(sys.prefix)')
    if [ -L .venv ] || [ ! -e .venv ]; then
        ln -sfn "$prefix" .venv      # the active environment, under the name the README uses
    elif [ "$(cd .venv && pwd -P)" != "$(cd "$prefix" && pwd -P)" ]; then
        echo "note: installing into the active environment $prefix; .venv here is another one" >&2
    fi
    venv_python=$prefix/bin/python
else
    if [ ! -x .venv/bin/python ]; then
        echo "making a virtual environment in .venv"
        "$python" -m venv .venv
    fi
    venv_python=.venv/bin/python
fi

if [ "$want_test" = yes ]; then
    "$venv_python" -m pip install -q --disable-pip-version-check -e '.[test,bench]'
else
    "$venv_python" -m pip install -q --disable-pip-version-check -e .
fi
