"""An independent BVH reader and forward kinematics, written the plain way (a token loop and a
per-frame, per-joint Python loop with math.cos/sin), used as the reference the importer and
exporter are checked against. It shares no code with aohm.io.bvh*. Its own tests below check it
against hand-worked trigonometry."""

from __future__ import annotations

import math

import numpy as np


def _rot(axis: str, deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def read_reference(path):
    """(joints, frames): joints as dicts {name, parent, offset, channels, end}; frames (F, C)."""
    words = open(path, encoding="utf-8").read().split()
    joints, stack, i = [], [], 0
    while words[i] != "MOTION":
        w = words[i]
        if w in ("ROOT", "JOINT"):
            name = []
            i += 1
            while words[i] != "{":
                name.append(words[i])
                i += 1
            joints.append(
                {
                    "name": " ".join(name),
                    "parent": stack[-1] if stack else None,
                    "offset": None,
                    "channels": [],
                    "end": None,
                }
            )
            stack.append(len(joints) - 1)
        elif w == "OFFSET":
            joints[stack[-1]]["offset"] = np.array([float(x) for x in words[i + 1 : i + 4]])
            i += 3
        elif w == "CHANNELS":
            n = int(words[i + 1])
            joints[stack[-1]]["channels"] = words[i + 2 : i + 2 + n]
            i += 1 + n
        elif w == "End":
            joints[stack[-1]]["end"] = np.array([float(x) for x in words[i + 4 : i + 7]])
            i += 7
        elif w == "}":
            stack.pop()
        i += 1
    n_frames = int(words[i + 2])
    data = np.array([float(x) for x in words[i + 6 :]]).reshape(n_frames, -1)
    return joints, data


def reference_positions(path):
    """{name: (F, 3)} world positions of every joint, and {name: (F, 3)} of every End Site.

    BVH semantics: a joint's local transform is its OFFSET, with any position channel replacing
    that component, and the product of its rotation channels in the listed order."""
    joints, data = read_reference(path)
    f = len(data)
    pos = {j["name"]: np.zeros((f, 3)) for j in joints}
    ends = {j["name"]: np.zeros((f, 3)) for j in joints if j["end"] is not None}
    for k in range(f):
        col = 0
        world = []
        for j in joints:
            t = j["offset"].copy()
            r = np.eye(3)
            for ch in j["channels"]:
                v = data[k, col]
                col += 1
                if ch.endswith("position"):
                    t["XYZ".index(ch[0])] = v
                else:
                    r = r @ _rot(ch[0], v)
            if j["parent"] is None:
                p, w = t, r
            else:
                pp, pw = world[j["parent"]]
                p, w = pp + pw @ t, pw @ r
            world.append((p, w))
            pos[j["name"]][k] = p
            if j["end"] is not None:
                ends[j["name"]][k] = p + w @ j["end"]
    return pos, ends


# --- the reference itself, against hand-worked cases ------------------------------------------


def _write(tmp_path, channels, values):
    text = (
        "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        f" JOINT B\n {{\n  OFFSET 0 10 0\n  CHANNELS 3 {channels}\n"
        "  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\n"
        f"MOTION\nFrames: 1\nFrame Time: 0.04\n{values}\n"
    )
    p = tmp_path / "ref.bvh"
    p.write_text(text)
    return p


def test_reference_quarter_turn_about_z_moves_child_to_minus_x(tmp_path):
    p = _write(tmp_path, "Zrotation Xrotation Yrotation", "90 0 0 0 0 0")
    pos, ends = reference_positions(p)
    np.testing.assert_allclose(pos["B"][0], [-10, 0, 0], atol=1e-12)
    # the root's turn carries the whole subtree: B's End Site (0, 5, 0) turns to (-5, 0, 0) too
    np.testing.assert_allclose(ends["B"][0], [-15, 0, 0], atol=1e-12)


def test_reference_channels_apply_in_listed_order(tmp_path):
    # B: Xrotation 90 then Zrotation 90 (R = Rx·Rz): the End Site (0,5,0) → Rz: (-5,0,0) → Rx: (-5,0,0)
    p = _write(tmp_path, "Xrotation Zrotation Yrotation", "0 0 0 90 90 0")
    _, ends = reference_positions(p)
    np.testing.assert_allclose(ends["B"][0], [-5, 10, 0], atol=1e-12)
    # the other order (R = Rz·Rx): (0,5,0) → Rx: (0,0,5) → Rz: (0,0,5)
    p = _write(tmp_path, "Zrotation Xrotation Yrotation", "0 0 0 90 90 0")
    _, ends = reference_positions(p)
    np.testing.assert_allclose(ends["B"][0], [0, 10, 5], atol=1e-12)
