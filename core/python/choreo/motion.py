"""Motions as data: reading BVH, filters, bodies for skeletons, plants, inverse kinematics.

    walk = choreo.read_bvh("data/mocap/cmu_131_02.bvh", scale=0.056444, body="de_leva", mass=75)
    walk.q                       # [frames, nq] numpy view of the frames (quaternions w, x, y, z)
    walk.body_positions(["LeftToe", "RightToe"])   # [frames, 2, 3], world (Z up), metres
    walk.center_of_mass()        # [frames, 3]
    slow = walk.resample(30)
    out, report = choreo.filter("user.trim.filter", walk, first=120, count=600)
    out.write_bvh("trimmed.bvh", scale=0.056444)

The world is Z up; a Y-up BVH file is turned by Rx(+90°) as it is read (docs/conventions.md), so
every Motion is in world coordinates. `Motion` is choreo._choreo.Motion; its methods are documented
there (`help(choreo.Motion)`).
"""

import math as _math
import os as _os
import sys as _sys
import time as _time
import warnings as _warnings

from . import _choreo

Motion = _choreo.Motion
Model = _choreo.Model
MotionError = _choreo.MotionError

# units a BVH file is commonly written in: metres per file unit
_UNITS = (
    ("metres", 1.0),
    ("centimetres", 0.01),
    ("millimetres", 0.001),
    ("inches", 0.0254),
    ("feet", 0.3048),
    ("CMU database units", 0.056444),
)


def _check_height(path, model, scale):
    h = model.standing_height
    if 0.3 <= h <= 3.0:
        return
    file_height = h / scale
    name, unit = min(_UNITS, key=lambda u: abs(_math.log(max(file_height * u[1], 1e-12) / 1.6)))
    _warnings.warn(
        f"{path}: the skeleton stands {h:.3g} m tall with scale={scale:g}, outside 0.3–3 m; its unit "
        f"is likely {name} (read_bvh(..., scale={unit:g}) makes it {file_height * unit:.3g} m)",
        stacklevel=3)


def read_bvh(path, scale=1.0, body=None, mass=None, sex="male", mapping=None, y_up=True,
             quaternions=True):
    """Reads a BVH file into a Motion.

    scale: metres per file unit (1.0 = the file is in metres; 0.01 for centimetres; 0.056444 for
    the CMU database). A skeleton whose standing height falls outside 0.3–3 m after scaling gets a
    warning naming the likely unit. y_up: the file is Y up (turned into the Z-up world).
    quaternions: joints become ball joints and the root a free joint (False keeps the file's Euler
    channels as coordinates). An annotation file beside it (walk.annotations.json) is read too.

    body: None keeps the reader's capsule bodies (density 1000 kg/m³); "de_leva" gives each segment
    the mass, centre of mass and inertia of de Leva (1996) for a body of `mass` kg (default 75) and
    `sex` ("male" or "female"), mapping joints to segments by name, or through `mapping`
    ({joint: segment}) for other skeletons.
    """
    path = _os.fspath(path)
    if not (isinstance(scale, (int, float)) and scale > 0 and _math.isfinite(scale)):
        raise MotionError(f"read_bvh('{path}'): scale = {scale!r} must be a positive number of metres "
                          "per file unit (0.01 for centimetres)")
    motion = _choreo.read_motion(path, float(scale), bool(y_up), bool(quaternions))
    if body is not None:
        if body != "de_leva":
            raise MotionError(f"read_bvh('{path}'): body = {body!r} is not known; allowed: None "
                              "(capsules) or 'de_leva'")
        if not hasattr(_choreo, "apply_de_leva"):
            raise MotionError("read_bvh: this build has no de Leva bodies")
        motion = _choreo.apply_de_leva(motion, 75.0 if mass is None else float(mass), str(sex),
                                       dict(mapping or {}))
    elif mass is not None:
        raise MotionError(f"read_bvh('{path}'): mass = {mass!r} needs body='de_leva'")
    _check_height(path, motion.model, float(scale))
    return motion


def model(name):
    """A character model by what a `model=` parameter names: a built-in ("human"), a .bvh or an
    MJCF file."""
    return _choreo.builtin_model(_os.fspath(name))


def from_recording(recording, name):
    """The motion of character object `name` in a recording (a path or what choreo.load returns):
    its recorded q at the recording's rate, on the model the simulator loaded."""
    from . import load
    rec = load(recording) if isinstance(recording, (str, bytes, _os.PathLike)) else recording
    models = dict(rec.get("_models", {}))
    if name not in rec or name == "_models":
        objects = ", ".join(k for k in rec if k not in ("time", "_models")) or "(none)"
        raise MotionError(f"from_recording: no object '{name}' in the recording; it holds: {objects}")
    if name not in models:
        raise MotionError(f"from_recording: '{name}' is not a character in the recording (only "
                          f"character simulators record their model): {', '.join(models) or 'none'}")
    fields = rec[name]
    if "q" not in fields:
        raise MotionError(f"from_recording: '{name}' recorded no q; recorded: {', '.join(fields)}")
    time = rec["time"]
    if len(time) < 2:
        raise MotionError(f"from_recording: the recording of '{name}' holds {len(time)} frame(s); "
                          "a motion needs a frame rate, so at least 2")
    m = Motion(model(models[name]), 1.0 / float(time[1] - time[0]), 1)
    m.q = fields["q"]
    m.source = models[name]
    return m


def _progress_printer(label):
    """A progress line on stderr, drawn only on a terminal and only after half a second."""
    start = _time.monotonic()
    shown = [False]

    def show(p):
        if not _sys.stderr.isatty() or _time.monotonic() - start < 0.5:
            return
        left = f", {p['remaining']:.0f} s left" if p["remaining"] >= 0 else ""
        done = f"{100 * p['fraction']:.0f}% " if p["fraction"] >= 0 else ""
        _sys.stderr.write(f"\r{label}: {done}iteration {p['iteration']}, residual "
                          f"{p['residual']:.3g}{left}   ")
        _sys.stderr.flush()
        shown[0] = True

    def finish():
        if shown[0]:
            _sys.stderr.write("\n")

    return show, finish


def filter(type_id, motion, progress=True, **params):  # noqa: A001 (the issue's name for it)
    """Runs the motion filter `type_id` on `motion` with `params` (validated like a world object's:
    a typo names the nearest parameter). Returns (motion, report); report is a dict: iterations,
    residual, residual_unit, converged, best_so_far, summary, values, interrupted.

    progress: True draws a progress line on a terminal for long runs; a callable gets a dict
    (fraction, iteration, residual, elapsed, remaining) on every report; False is quiet. Ctrl-C
    (KeyboardInterrupt) stops the filter and returns its best result so far, with
    report["best_so_far"] set.
    """
    if not isinstance(motion, Motion):
        raise MotionError(f"filter('{type_id}'): the motion is a {type(motion).__name__}, not a "
                          "choreo.Motion (read one with choreo.read_bvh)")
    finish = None
    callback = None
    if progress is True:
        callback, finish = _progress_printer(type_id)
    elif callable(progress):
        callback = progress
    try:
        out, report = _choreo.run_filter(str(type_id), motion, dict(params), callback)
    finally:
        if finish:
            finish()
    if report["interrupted"]:
        _warnings.warn(f"{type_id}: interrupted; the result is the filter's best so far", stacklevel=2)
    return out, report


def walk(variant="forward", fps=30.0, duration=0.0, step_length=0.0, cycle=0.0, duty=0.6, radius=3.0,
         heel_rise=False, noise=0.0, seed=1, quaternions=True):
    """A generated walk on the 20-joint skeleton of digest 003 §8 with exact foot plants, its
    ground-truth plant intervals as annotations (effectors heel_l, toe_l, heel_r, toe_r; note
    "ground truth"). variant: forward, sidestep, backward, stop_and_go, weave, circle, cyclic. A 0
    takes the variant's default (step 0.6 m, cycle 1.0 s; see docs/techniques/plants_and_walks.md).
    Write it with .write_bvh(path)."""
    return _choreo.walk(str(variant), float(fps), float(duration), float(step_length), float(cycle),
                        float(duty), float(radius), bool(heel_rise), float(noise), int(seed),
                        bool(quaternions))


def _model_of(model):
    if isinstance(model, Motion):
        return model.model
    if isinstance(model, Model):
        return model
    return _choreo.builtin_model(_os.fspath(model))


def ik(model, q0=None, targets=(), move_root=False, max_iterations=100, tolerance=1e-10, active=None):
    """Inverse kinematics by damped least squares, joint limits respected.

    model: a Model, a Motion's model, or what `model=` names ("human"). q0: the start (nq values;
    None = the neutral pose). targets: dicts {body, position (world), point (body-local, default
    the origin), orientation (world w, x, y, z; optional), weight (default 1)}. The root stays where
    q0 puts it unless move_root. Returns (q, report): report holds iterations, converged,
    reachable, residual (m, the worst target), orientation_residual (rad), residuals (per target).
    An unreachable target is reported, not raised; an unknown body is raised with the names."""
    return _choreo.ik(_model_of(model), q0, list(targets), bool(move_root), int(max_iterations),
                      float(tolerance), active)


def two_bone_ik(model, q, upper, lower, end, target, pole, end_point=(0.0, 0.0, 0.0)):
    """The analytic two-bone solver: sets the `upper` (hip) and `lower` (knee) joints of q so the
    `end` body's `end_point` reaches `target` exactly, the middle joint in the plane through the
    upper joint, the target and the `pole` point. Returns (q, report) with reachable, limited and
    residual (m)."""
    return _choreo.two_bone_ik(_model_of(model), q, str(upper), str(lower), str(end), target, pole,
                               end_point)
