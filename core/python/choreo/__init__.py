"""Choreo scene scripting.

Scenes are Python code: build a world, add objects by type id, run it, read probes.

    import choreo
    world = choreo.World(dt=0.001)
    chain = world.add("choreo.particles.spring_chain", name="chain", masses=10)
    world.record("chain.chrec", every=10)
    world.run(until=2.0)
    print(world.get("chain").center_of_mass())

The time loop runs in C++; this module only builds scenes and reads results. Every parameter is
validated when the world first prepares (at the first run, step or probe); all problems of a scene
are reported at once as a SceneError naming the script line of each object.
"""

import os as _os
import sys as _sys

from . import _choreo
from ._choreo import SceneError
from .character import Character, CharacterError
from .motion import (Model, Motion, MotionError, filter, from_recording, ik, read_bvh,  # noqa: A004
                     two_bone_ik, walk)
from ._choreo import Path, PathError
from . import sweep as _sweep_module
from .sweep import SweepError, last_report, report, run_point, sweep, sweep_param
# the function shadows its module as `choreo.sweep`; the agreed CLI entry choreo.sweep.main(argv)
# stays reachable through it
sweep.main = _sweep_module.main

__all__ = ["World", "Handle", "ObjectProxy", "SceneError", "Character", "CharacterError", "load", "export_bvh",
           "plugins", "Motion", "Model", "MotionError", "read_bvh", "filter", "from_recording", "ik",
           "two_bone_ik", "walk", "Path", "PathError", "SweepError", "sweep_param", "report",
           "last_report", "run_point", "sweep",
           "ABI_VERSION"]
Motion.from_recording = staticmethod(from_recording)
__version__ = _choreo.__version__
ABI_VERSION = _choreo.ABI_VERSION

_THIS_DIR = _os.path.dirname(_os.path.abspath(__file__))


def _caller():
    """The (file, line) of the first frame outside this package: the scene line to blame."""
    frame = _sys._getframe(1)
    while frame is not None and _os.path.dirname(_os.path.abspath(frame.f_code.co_filename)) == _THIS_DIR:
        frame = frame.f_back
    if frame is None:
        return "", 0
    filename = frame.f_code.co_filename
    try:
        rel = _os.path.relpath(filename)
        if not rel.startswith(".."):
            filename = rel
    except ValueError:
        pass
    return filename, frame.f_lineno


class Handle:
    """A reference to an object of a world: index plus generation, so stale use is detected.

    Pass a handle (or the object's name) wherever a parameter refers to another object.
    """

    __slots__ = ("index", "generation", "name", "_world")

    def __init__(self, world, index, generation, name):
        self._world = world
        self.index = index
        self.generation = generation
        self.name = name

    @property
    def _choreo_ref(self):
        return (self.index, self.generation, self.name)

    def __repr__(self):
        return f"<choreo.Handle '{self.name}' #{self.index}>"

    def __getattr__(self, attr):
        # a handle reads like the object it names: handle.center_of_mass()
        return getattr(self._world.get(self), attr)


class ObjectProxy:
    """An object of a prepared world: parameters read (and, where live, written) as attributes;
    probes (copies of state-derived arrays) and actions as methods."""

    __slots__ = ("_world", "_index", "_name")

    def __init__(self, world, index, name):
        object.__setattr__(self, "_world", world)
        object.__setattr__(self, "_index", index)
        object.__setattr__(self, "_name", name)

    @property
    def _choreo_ref(self):
        return (self._index, self._world._w.generation(), self._name)

    def _param_names(self):
        return [p["name"] for p in self._world._w.schema(self._index)]

    def params(self):
        """All parameters as a dict."""
        return {n: self._world._w.get_param(self._index, n) for n in self._param_names()}

    def schema(self):
        """The parameter schema of this object's factory (list of dicts)."""
        return self._world._w.schema(self._index)

    def probes(self):
        """Names of the probes (read-only arrays)."""
        self._world._prepare()
        return list(self._world._w.probe_names(self._index))

    def probe(self, name):
        """Reads the probe `name`; the way to one that shares its name with a parameter (the
        path editor's `control_points`), which attribute access gives the parameter for."""
        self._world._prepare()
        return self._world._w.read_probe(self._index, name)

    def actions(self):
        """Names of the actions (state edits between steps)."""
        self._world._prepare()
        return list(self._world._w.action_names(self._index))

    def step_report(self):
        """Numerical trouble of this simulator since the world was prepared, as a dict: `steps`,
        `flags` (names, e.g. ["not_converged"]), `not_converged_steps`,
        `first_not_converged_step` and `_time` (None when none), `newton_iterations` (all steps),
        `max_residual` (worst final residual), `tolerance`, `max_iterations` and `last` (the
        latest step's flags, newton_iterations and max_residual). SceneError for other kinds."""
        self._world._prepare()
        return self._world._w.step_report(self._index)

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        w = self._world._w
        if attr in self._param_names():
            return w.get_param(self._index, attr)
        self._world._prepare()
        if attr in w.probe_names(self._index):
            def probe():
                return w.read_probe(self._index, attr)
            probe.__name__ = attr
            return probe
        if attr in w.action_names(self._index):
            def action(*args):
                flat = []
                for a in args:
                    if hasattr(a, "tolist"):
                        a = a.tolist()
                    if isinstance(a, (list, tuple)):
                        flat.extend(float(x) for x in _flatten(a))
                    else:
                        flat.append(float(a))
                w.apply_action(self._index, attr, flat)
            action.__name__ = attr
            return action
        names = self._param_names() + list(w.probe_names(self._index)) + list(w.action_names(self._index))
        raise AttributeError(
            f"object '{self._name}' has no parameter, probe or action '{attr}'; it has: {', '.join(names)}")

    def __setattr__(self, attr, value):
        self._world._w.set_param(self._index, attr, value)

    def __dir__(self):
        names = self._param_names()
        if self._world._w.prepared():
            names += list(self._world._w.probe_names(self._index))
            names += list(self._world._w.action_names(self._index))
        return sorted(set(names) | {"params", "schema", "probes", "actions", "step_report"})

    def __repr__(self):
        return f"<choreo object '{self._name}'>"


def _flatten(seq):
    for x in seq:
        if isinstance(x, (list, tuple)):
            yield from _flatten(x)
        else:
            yield x


def _report_progress(time, start_time, until, steps, wall_seconds, finished):
    """Progress of World.run in plain Python: one line on stderr about four times a second, and
    nothing when stderr is not a terminal. Under `choreo run` the app shows its own line."""
    if not _sys.stderr.isatty():
        return
    done, total = time - start_time, until - start_time
    rate = steps / wall_seconds if wall_seconds > 0 else 0.0
    eta = 0.0 if finished or done <= 0 else wall_seconds * (total - done) / done
    _sys.stderr.write(f"\r  t = {time:.3f} / {until:.3f} s   {rate:.0f} steps/s   ETA {eta:.1f} s   "
                      + ("\n" if finished else ""))
    _sys.stderr.flush()


class World:
    """A world of objects stepped at a fixed time step.

    dt: time step (s); gravity: m/s²; threads: worker threads for stepping simulators (results are
    bit-identical whatever the count); seed: mixed with each object's name for its random stream
    (None: the sweep point's seed during a choreo.sweep, else 0); ground: None removes the
    default ground plane (choreo.environments.ground).
    """

    def __init__(self, dt=0.001, gravity=(0.0, 0.0, -9.81), threads=1, seed=None, ground=True):
        file, line = _caller()
        if seed is None:
            seed = _sweep_module._active_seed()
        self._w = _choreo._World(float(dt), [float(g) for g in gravity], int(threads), int(seed),
                                 ground is not None and ground is not False, file, line)
        _sweep_module._world_created(self)

    # ---- building ----

    def add(self, type_id, name=None, integrator=None, integrator_params=None, **params):
        """Adds an object of the factory `type_id` with parameters as keywords; returns a Handle.

        Nothing is validated until the world prepares; then every problem is reported at once.
        `integrator` overrides the world's integrator for a simulator.
        """
        file, line = _caller()
        # a Character built in the script travels as the MJCF file it writes
        params = {k: (_os.fspath(v) if isinstance(v, Character) else v) for k, v in params.items()}
        index, generation = self._w.add(type_id, name or "", params, file, line, integrator or "",
                                        integrator_params or {})
        actual = self._w.objects()[index]["name"]
        return Handle(self, index, generation, actual)

    def use_integrator(self, type_id, **params):
        """Sets the integrator of every simulator that does not name its own."""
        file, line = _caller()
        self._w.use_integrator(type_id, params, file, line)

    # ---- time ----

    def _prepare(self):
        self._w.prepare()

    def check(self):
        """Validates the scene and creates its objects without stepping."""
        self._w.prepare()

    def run(self, until):
        """Steps until simulated time `until` (s). `choreo run --until T` replaces the target;
        `choreo check` and `choreo view` only prepare the world."""
        _sweep_module._before_stepping(self)
        self._w.run(float(until), True)

    def step(self, n=1):
        """Takes `n` steps (`choreo check` and `choreo view` only prepare the world)."""
        _sweep_module._before_stepping(self)
        self._w.step(int(n))

    @property
    def time(self):
        """Simulated time (s)."""
        return self._w.time()

    @property
    def dt(self):
        """The time step (s)."""
        return self._w.dt()

    @property
    def step_count(self):
        """Steps taken so far."""
        return self._w.step_count()

    # ---- objects ----

    def get(self, handle_or_name):
        """The object behind a Handle or a name."""
        if isinstance(handle_or_name, Handle):
            index = self._w.resolve(handle_or_name.index, handle_or_name.generation)
        elif isinstance(handle_or_name, ObjectProxy):
            if handle_or_name._world is not self:
                raise SceneError(f"object '{handle_or_name._name}' belongs to another world; "
                                 "look it up in this world by name")
            index = handle_or_name._index
        else:
            index = self._w.find(str(handle_or_name))
        name = self._w.objects()[index]["name"]
        return ObjectProxy(self, index, name)

    def objects(self):
        """Every object as a dict (name, type, kind), in scene order."""
        return self._w.objects()

    def step_report(self):
        """Every simulator's step report (see ObjectProxy.step_report), by name, in scene order."""
        self._prepare()
        return {o["name"]: self._w.step_report(i)
                for i, o in enumerate(self._w.objects()) if o["kind"] == "simulator"}

    def camera(self, eye=None, target=None, follow=None, fov=0.8):
        """How renderers see the scene (`choreo run --render`): eye and target in metres (default:
        framed to fit every object), `follow` an object (Handle or name) whose centre of mass the
        camera tracks at a fixed offset, `fov` the vertical field of view in radians."""
        name = follow.name if isinstance(follow, Handle) else (follow or "")
        self._w.set_view(None if eye is None else [float(x) for x in eye],
                         None if target is None else [float(x) for x in target], str(name), float(fov))

    # ---- state ----

    def snapshot(self):
        """All state as picklable bytes."""
        self._w.prepare()
        return self._w.snapshot()

    def restore(self, snapshot):
        """Restores bytes from snapshot() of this same scene."""
        self._w.restore(snapshot)

    def state_hash(self):
        """A 64-bit hash of all state bits: equal hashes mean bit-identical worlds."""
        self._w.prepare()
        return self._w.state_hash()

    def record(self, path, every=1):
        """Records every `every` steps to `path` (append-only; survives a crash). With
        `choreo run --record F`, or a sweep with record=True, the host's path wins for the first
        world."""
        if _sweep_module._record_taken(self):
            return
        self._w.record(_os.fspath(path), int(every))


def load(path):
    """Reads a recording: {"time": array[T], name: {field: array[T, ...]}, "_models": {character
    name: its model (a built-in name or a file)}} (see choreo.Motion.from_recording)."""
    return _choreo.load(_os.fspath(path))


def export_bvh(path, model, frames, fps, scale=0.01):
    """Writes a character's motion as a BVH file (Y-up, file units = metres / scale).

    model: what a character's `model=` names (a built-in, a .bvh or MJCF file, a Character);
    frames: coordinates per frame, T × nq (e.g. `choreo.load(rec)["human"]["q"]`); fps: frames per
    second. Ball joints and hinges BVH cannot write as one channel become three channels (Z, X, Y)
    with the same rotation. Returns (joints, channels, frames) as written.
    """
    import numpy as _np
    if isinstance(model, Character):
        model = _os.fspath(model)
    data = _np.asarray(frames, dtype=float)
    if data.ndim != 2:
        raise SceneError(f"export_bvh: frames must be T × nq, got an array of shape {data.shape}")
    return _choreo.export_bvh(_os.fspath(path), str(model), data.ravel().tolist(), float(fps), float(scale))


def plugins():
    """Every factory with its parameter schema, as plain dicts (like `choreo plugins --json`)."""
    return _choreo.plugins()
