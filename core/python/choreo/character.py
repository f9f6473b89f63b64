"""Characters built in Python.

    arm = choreo.Character("arm")
    arm.body("upper", joint="hinge", axis=(0, 1, 0), pos=(0, 0, 1), mass=2.0, com=(0.15, 0, 0),
             inertia=(0.001, 0.015, 0.015), capsule=((0, 0, 0), (0.3, 0, 0), 0.03))
    arm.body("fore", parent="upper", joint="hinge", axis=(0, 1, 0), pos=(0.3, 0, 0), mass=1.5,
             com=(0.175, 0, 0), inertia=(0.001, 0.0153, 0.0153))
    arm.contact("fore", (0.35, 0, 0), radius=0.02)
    world.add("choreo.articulated.character", model=arm)      # or model=arm.save("arm.xml")

A Character is written as MJCF and read back through the kernel's import service (MuJoCo's own
parser), so a model built here, a model in a file and a model simulated by MuJoCo are one thing.
Mistakes are reported here, at the line that made them: a parent that does not exist (yet), a
repeated name, a mass that is not positive, an inertia that is not positive definite.
"""

import atexit as _atexit
import math as _math
import os as _os
import tempfile as _tempfile

JOINTS = ("hinge", "slide", "ball", "free", "fixed", "euler3")


_TEMPORARY_FILES = []


@_atexit.register
def _remove_temporary_files():
    for path in _TEMPORARY_FILES:
        try:
            _os.remove(path)
        except OSError:
            pass


class CharacterError(ValueError):
    """A mistake in a Character: the message names the body, the value and what is allowed."""


def _vec(name, value, n=3):
    try:
        out = [float(x) for x in value]
    except TypeError:
        raise CharacterError(f"{name} = {value!r} is not a sequence of {n} numbers") from None
    if len(out) != n or not all(_math.isfinite(x) for x in out):
        raise CharacterError(f"{name} = {value!r} must be {n} finite numbers")
    return out


def _inertia_matrix(who, inertia):
    """(Ixx, Iyy, Izz) or a 3×3 / 6-value (xx yy zz xy xz yz) inertia as a symmetric matrix."""
    flat = [float(x) for row in inertia for x in (row if hasattr(row, "__len__") else [row])]
    if len(flat) == 3:
        xx, yy, zz = flat
        m = [[xx, 0, 0], [0, yy, 0], [0, 0, zz]]
    elif len(flat) == 6:
        xx, yy, zz, xy, xz, yz = flat
        m = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
    elif len(flat) == 9:
        m = [flat[0:3], flat[3:6], flat[6:9]]
        if any(abs(m[i][j] - m[j][i]) > 1e-12 * max(1.0, abs(m[i][j])) for i in range(3) for j in range(3)):
            raise CharacterError(f"{who}: inertia {inertia!r} is not symmetric")
    else:
        raise CharacterError(f"{who}: inertia needs 3 (principal), 6 (xx yy zz xy xz yz) or 9 values, "
                             f"got {len(flat)}")
    # positive definite: leading principal minors (Sylvester)
    a, b, c = m[0][0], m[1][1], m[2][2]
    d1 = a
    d2 = a * b - m[0][1] ** 2
    d3 = (a * (b * c - m[1][2] ** 2) - m[0][1] * (m[0][1] * c - m[1][2] * m[0][2])
          + m[0][2] * (m[0][1] * m[1][2] - b * m[0][2]))
    if not (d1 > 0 and d2 > 0 and d3 > 0):
        raise CharacterError(f"{who}: inertia {inertia!r} kg·m² is not positive definite "
                             "(every principal moment must be > 0)")
    return m


class Character:
    """A tree of bodies, each with one joint to its parent (None = the world)."""

    def __init__(self, name="character"):
        self.name = str(name)
        self._bodies = []   # dicts in the order added (parents first)
        self._contacts = []
        self._path = None

    def body(self, name, parent=None, joint="hinge", axis=(0, 0, 1), axes=None, pos=(0, 0, 0),
             quat=(1, 0, 0, 0), mass=1.0, com=(0, 0, 0), inertia=(0.01, 0.01, 0.01), range=None,
             damping=0.0, armature=0.0, capsule=None, sphere=None, joint_name=None):
        """Adds a body.

        joint: one of hinge (revolute), slide (prismatic), ball, free, fixed, euler3 (three hinges
        about `axes`, applied in order); axis: the hinge/slide axis in the body frame; pos, quat:
        the body frame in the parent's frame; mass (kg) > 0; com (m) and inertia (kg·m², about the
        com: three principal moments, six values xx yy zz xy xz yz, or a 3×3 matrix) in the body
        frame; range: (lower, upper) for a hinge or slide, or three pairs for euler3 (rad or m);
        capsule: ((x0, y0, z0), (x1, y1, z1), radius) or sphere: ((x, y, z), radius) for drawing.
        """
        name = str(name)
        who = f"character '{self.name}', body '{name}'"
        if any(b["name"] == name for b in self._bodies):
            raise CharacterError(f"{who}: the name is already used; body names must be unique")
        if parent is not None and not any(b["name"] == parent for b in self._bodies):
            known = ", ".join(b["name"] for b in self._bodies) or "none yet"
            raise CharacterError(f"{who}: parent '{parent}' does not exist; add parents first "
                                 f"(bodies so far: {known}; None = the world)")
        if joint == "revolute":
            joint = "hinge"
        if joint == "prismatic":
            joint = "slide"
        if joint not in JOINTS:
            raise CharacterError(f"{who}: joint {joint!r} is not one of {', '.join(JOINTS)}")
        if joint == "free" and parent is not None:
            raise CharacterError(f"{who}: a free joint connects to the world (parent=None), not to '{parent}'")
        try:
            mass = float(mass)
        except (TypeError, ValueError):
            raise CharacterError(f"{who}: mass {mass!r} is not a number") from None
        if not (mass > 0 and _math.isfinite(mass)):
            raise CharacterError(f"{who}: mass {mass!r} kg is not allowed; it must be > 0")
        body = {
            "name": name, "parent": parent, "joint": joint, "joint_name": joint_name or name,
            "axis": _vec(f"{who}: axis", axis), "pos": _vec(f"{who}: pos", pos),
            "quat": _vec(f"{who}: quat", quat, 4), "mass": mass, "com": _vec(f"{who}: com", com),
            "inertia": _inertia_matrix(who, inertia), "damping": float(damping),
            "armature": float(armature), "range": None, "capsule": capsule, "sphere": sphere,
        }
        if joint in ("hinge", "slide") and _math.sqrt(sum(x * x for x in body["axis"])) == 0:
            raise CharacterError(f"{who}: axis (0, 0, 0) has no direction")
        if joint == "euler3":
            axes = axes or ((0, 0, 1), (1, 0, 0), (0, 1, 0))
            if len(axes) != 3:
                raise CharacterError(f"{who}: euler3 needs three axes, got {len(axes)}")
            body["axes"] = [_vec(f"{who}: axes[{k}]", a) for k, a in enumerate(axes)]
        if range is not None:
            pairs = [range] if joint in ("hinge", "slide") else list(range)
            want = 1 if joint in ("hinge", "slide") else 3 if joint == "euler3" else 0
            if want == 0:
                raise CharacterError(f"{who}: a {joint} joint takes no range")
            if len(pairs) != want or any(len(p) != 2 or not float(p[0]) <= float(p[1]) for p in pairs):
                raise CharacterError(f"{who}: range {range!r} must be {want} (lower, upper) pair(s) with "
                                     "lower <= upper")
            body["range"] = [(float(a), float(b)) for a, b in pairs]
        self._bodies.append(body)
        self._path = None
        return self

    def contact(self, body, pos=(0, 0, 0), radius=0.02):
        """A contact sphere on `body` (body frame, m) that touches the ground."""
        if not any(b["name"] == body for b in self._bodies):
            raise CharacterError(f"character '{self.name}': contact on body '{body}', which does not exist")
        if not float(radius) > 0:
            raise CharacterError(f"character '{self.name}': contact radius {radius!r} m must be > 0")
        self._contacts.append((body, _vec("contact pos", pos), float(radius)))
        self._path = None
        return self

    # ---- MJCF ----

    def mjcf(self):
        """The character as MJCF text."""
        f = lambda xs: " ".join(repr(float(x)) for x in xs)  # noqa: E731 (exact round trip)
        children = {}
        for b in self._bodies:
            children.setdefault(b["parent"], []).append(b)
        lines = [f'<mujoco model="{self.name}">',
                 '  <compiler angle="radian" inertiafromgeom="false"/>',
                 "  <worldbody>"]

        def emit(b, depth):
            pad = "  " * depth
            lines.append(f'{pad}<body name="{b["name"]}" pos="{f(b["pos"])}" quat="{f(b["quat"])}">')
            I = b["inertia"]
            full = (I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2])
            lines.append(f'{pad}  <inertial pos="{f(b["com"])}" mass="{b["mass"]!r}" fullinertia="{f(full)}"/>')
            j, jn = b["joint"], b["joint_name"]
            common = f'damping="{b["damping"]!r}" armature="{b["armature"]!r}"'
            if j in ("hinge", "slide"):
                rng = f' limited="true" range="{f(b["range"][0])}"' if b["range"] else ""
                lines.append(f'{pad}  <joint name="{jn}" type="{j}" axis="{f(b["axis"])}"{rng} {common}/>')
            elif j == "ball":
                lines.append(f'{pad}  <joint name="{jn}" type="ball" {common}/>')
            elif j == "free":
                lines.append(f'{pad}  <freejoint name="{jn}"/>')
            elif j == "euler3":
                for k, a in enumerate(b["axes"]):
                    rng = f' limited="true" range="{f(b["range"][k])}"' if b["range"] else ""
                    lines.append(f'{pad}  <joint name="{jn}:{k}" type="hinge" axis="{f(a)}"{rng} {common}/>')
            if b["capsule"] is not None:
                p0, p1, r = b["capsule"]
                lines.append(f'{pad}  <geom type="capsule" fromto="{f(list(p0) + list(p1))}" size="{float(r)!r}" '
                             'contype="0" conaffinity="0"/>')
            if b["sphere"] is not None:
                c, r = b["sphere"]
                lines.append(f'{pad}  <geom type="sphere" pos="{f(c)}" size="{float(r)!r}" contype="0" conaffinity="0"/>')
            for body, pos, radius in self._contacts:
                if body == b["name"]:
                    lines.append(f'{pad}  <geom type="sphere" pos="{f(pos)}" size="{radius!r}"/>')
            for c in children.get(b["name"], []):
                emit(c, depth + 1)
            lines.append(f"{pad}</body>")

        for root in children.get(None, []):
            emit(root, 2)
        lines += ["  </worldbody>", "</mujoco>", ""]
        return "\n".join(lines)

    def save(self, path=None):
        """Writes the MJCF file (a temporary one when `path` is None) and returns its path."""
        if not self._bodies:
            raise CharacterError(f"character '{self.name}' has no bodies")
        if path is None:
            if self._path is not None:
                return self._path
            fd, path = _tempfile.mkstemp(prefix=f"choreo-{self.name}-", suffix=".xml")
            _os.close(fd)
            _TEMPORARY_FILES.append(path)  # removed when the interpreter exits
            self._path = path
        with open(path, "w") as out:
            out.write(self.mjcf())
        return path

    def __fspath__(self):
        return self.save()

    def __repr__(self):
        return f"<choreo.Character '{self.name}': {len(self._bodies)} bodies, {len(self._contacts)} contacts>"
