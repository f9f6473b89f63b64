"""Parameter sweeps: run a scene over a grid, a list or a random sample of settings and seeds.

A scene declares what can be swept and what it measures:

    period = choreo.sweep_param("period", 20.0)   # the point's value, or 20.0 run alone
    ...
    choreo.report(speed=distance / duration)      # named numbers for the table

`choreo.sweep(scene, params={"period": [10, 20, 40]}, seeds=3)` runs every point in worker
processes of a Dask cluster (a LocalCluster, a given Client, or `choreo sweep --scheduler`) and
returns a pandas DataFrame with one row per point. Each point is a pure function of its
parameters, seed and repeat, keyed by them, so the table is the same whatever the number of
workers, a worker lost mid-run only costs a re-run of its points elsewhere, and a re-run with the
same output folder skips points already done (see docs/sweeps.md).
"""

import argparse
import contextlib
import hashlib
import io
import itertools
import json
import math
import numbers
import os
import re
import runpy
import sys
import threading
import time
import traceback

__all__ = ["SweepError", "sweep_param", "report", "last_report", "run_point", "sweep", "main"]

# the columns every row has besides the parameters and metrics
_SEED, _REPEAT = "seed", "repeat"
_TRAILING = ("wall_time", "status", "error")
_RESERVED = (_SEED, _REPEAT) + _TRAILING


class SweepError(ValueError):
    """Bad sweep input: a parameter value, a metric, a design or an option."""


# ---- the point being run in this process ----


class _Point:
    """What the scene functions see while run_point runs a scene."""

    def __init__(self, params, seed, repeat, record):
        self.params = dict(params)
        self.seed = int(seed)
        self.repeat = int(repeat)
        self.record = record
        self.declared = {}  # name -> default, in the order the scene asks
        self.metrics = {}
        self.recorded_world = None
        self.recording = False


_point = None
_last_report = {}
# a point owns the process (sys.argv, stdout, the seed new worlds get): a worker with several
# threads runs its points one at a time
_point_lock = threading.Lock()


def _active_seed():
    """The seed a World created without `seed=` gets: the point's, else 0 (World's default)."""
    return _point.seed if _point is not None else 0


def _world_created(world):
    """Called by every new World: the first world of a point is the one the point records."""
    if _point is not None and _point.record and _point.recorded_world is None:
        _point.recorded_world = world


def _before_stepping(world):
    """Called before World.run and World.step: the recording starts once every object is added
    (a world refuses new objects once it records)."""
    if _point is not None and _point.recorded_world is world and not _point.recording:
        _point.recording = True
        world._w.record(os.fspath(_point.record), 1)


def _record_taken(world):
    """True when the sweep records this world, so the scene's own World.record is ignored (like
    `choreo run --record`, the host's path wins for the first world)."""
    return _point is not None and _point.recorded_world is world


def _convert(name, value, default):
    """`value` as the type of `default` (bool, int, float or str), or a SweepError saying why."""
    kind = type(default)
    try:
        if kind is bool:
            if isinstance(value, str):
                text = value.strip().lower()
                if text in ("true", "1", "yes", "on"):
                    return True
                if text in ("false", "0", "no", "off"):
                    return False
                raise ValueError
            if isinstance(value, numbers.Real) and float(value) in (0.0, 1.0):
                return bool(value)
            raise ValueError
        if kind is int:
            if isinstance(value, str):
                value = float(value) if re.search(r"[.eE]", value) else int(value, 10)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError
            if float(value) != math.floor(float(value)):
                raise ValueError
            return int(value)
        if kind is float:
            if isinstance(value, bool) or not isinstance(value, (numbers.Real, str)):
                raise ValueError
            return float(value)
        if kind is str:
            return str(value)
    except (ValueError, OverflowError):
        raise SweepError(f"sweep parameter '{name}' = {value!r} does not convert to "
                         f"{kind.__name__} (the type of its default {default!r})") from None
    raise SweepError(f"sweep_param('{name}', {default!r}): the default must be an int, float, "
                     f"bool or str, not {kind.__name__}")


def sweep_param(name, default):
    """The value of the sweep parameter `name` in the point being run (converted to the type of
    `default`: int, float, bool or str), else `default`. `seed` is the world's seed and `repeat`
    the repetition index."""
    if not isinstance(name, str) or not name:
        raise SweepError(f"sweep_param: the name must be a non-empty string, not {name!r}")
    _convert(name, default, default)  # checks the default's type
    if _point is None:
        return default
    _point.declared.setdefault(name, default)
    if name == _SEED:
        return _convert(name, _point.seed, default)
    if name == _REPEAT:
        return _convert(name, _point.repeat, default)
    if name in _point.params:
        return _convert(name, _point.params[name], default)
    return default


def report(**metrics):
    """Records named numbers for the point being run; run alone, prints one line
    `report: name = value, ...` and keeps them in last_report()."""
    values = {}
    for name, value in metrics.items():
        if name in _RESERVED:
            raise SweepError(f"report: metric '{name}' uses a name the table reserves "
                             f"({', '.join(_RESERVED)}); call it something else")
        if isinstance(value, numbers.Real):
            values[name] = float(value)
            continue
        try:
            import numpy
            if isinstance(value, numpy.ndarray) and value.size == 1:
                values[name] = float(value.reshape(()))
                continue
        except ImportError:  # pragma: no cover - numpy ships with the package
            pass
        raise SweepError(f"report: metric '{name}' = {value!r} is not a number "
                         f"({type(value).__name__}); report floats")
    if _point is not None:
        _point.metrics.update(values)
        return
    _last_report.update(values)
    print("report: " + ", ".join(f"{k} = {v:.10g}" for k, v in values.items()))


def last_report():
    """The metrics report() recorded outside a sweep, as a dict (a copy)."""
    return dict(_last_report)


# ---- one point ----


def _run_point(scene, params, seed, repeat, record):
    """Runs one point; returns (row, names the scene declared). Never raises for a scene error."""
    with _point_lock:
        return _run_point_locked(os.fspath(scene), params, seed, repeat, record)


def _run_point_locked(scene, params, seed, repeat, record):
    global _point
    point = _Point(params, seed, repeat, record)
    saved_argv, saved_path = sys.argv, list(sys.path)
    sys.argv = [scene]
    sys.path.insert(0, os.path.dirname(os.path.abspath(scene)))
    status, error = "ok", ""
    start = time.perf_counter()
    _point = point
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            runpy.run_path(scene, run_name="__main__")
    except SystemExit as e:
        if e.code not in (None, 0):
            status, error = "failed", f"the scene called sys.exit({e.code!r})\n"
    except Exception:
        status, error = "failed", traceback.format_exc()
    finally:
        _point = None
        sys.argv, sys.path[:] = saved_argv, saved_path
    wall = time.perf_counter() - start
    declared = list(point.declared)
    if status == "ok":
        missing = [n for n in params if n not in point.declared]
        if missing:
            status = "failed"
            error = _undeclared_message(scene, missing, declared)
    row = dict(params)
    row[_SEED], row[_REPEAT] = int(seed), int(repeat)
    for name, value in point.metrics.items():
        if name not in row:
            row[name] = value
    row.update(wall_time=wall, status=status, error=error)
    return row, declared


_UNDECLARED = "sweep parameter "


def _undeclared_message(scene, missing, declared):
    names = ", ".join(f"'{n}'" for n in missing)
    return (f"{_UNDECLARED}{names} is never declared by scene '{scene}' with "
            f"choreo.sweep_param; it declares: {', '.join(declared) or 'nothing'}\n")


def run_point(scene, params, seed=0, repeat=0, record=None):
    """Runs the scene file once with the point active in this process and returns its row: every
    param, `seed`, `repeat`, every metric, `wall_time` (s), `status` ("ok" | "failed") and `error`
    (the traceback text, "" when ok). The scene's stdout is captured; `record` is a path for a
    recording of the first world the scene builds."""
    return _run_point(scene, dict(params or {}), seed, repeat, record)[0]


def _task(scene, params, seed, repeat, record):
    """The function a worker runs: a pure function of its point."""
    return _run_point(scene, params, seed, repeat, record)


# ---- designs ----


def _python(value):
    """A numpy scalar as the Python value it holds (tables and keys compare plain values)."""
    return value.item() if hasattr(value, "item") and not isinstance(value, (str, bytes)) else value


def _values(v):
    """A parameter's values: a list, tuple, range or array as its items, anything else as one."""
    if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
        return [v]
    return list(v)


def _design_points(params, design, samples):
    """The design's points as a list of dicts (names in the order given)."""
    params = {k: [_python(x) for x in _values(v)] for k, v in (params or {}).items()}
    for name, values in params.items():
        if name in _RESERVED:
            raise SweepError(f"sweep: '{name}' is reserved; sweep seeds with seeds= and "
                             "repetitions with repeats=")
        if not values:
            raise SweepError(f"sweep: parameter '{name}' has no values")
    if isinstance(design, str) and design == "grid":
        names = list(params)
        return [dict(zip(names, combo)) for combo in itertools.product(*params.values())]
    if isinstance(design, str) and design == "random":
        if samples is None or int(samples) < 1:
            raise SweepError(f"sweep: design 'random' needs samples ≥ 1, got {samples!r}")
        import numpy
        rng = numpy.random.default_rng(0)  # a fixed seed: the same call gives the same points
        points = []
        for _ in range(int(samples)):
            point = {}
            for name, values in params.items():
                lo, hi = values[0], values[-1]
                if isinstance(lo, bool) or isinstance(lo, str) or isinstance(hi, str):
                    point[name] = values[int(rng.integers(len(values)))]
                elif isinstance(lo, numbers.Integral) and isinstance(hi, numbers.Integral):
                    a, b = sorted((int(lo), int(hi)))
                    point[name] = int(rng.integers(a, b + 1))
                else:
                    point[name] = float(rng.uniform(float(lo), float(hi)))
            points.append(point)
        return points
    import pandas
    if isinstance(design, (str, os.PathLike)):
        path = os.fspath(design)
        if not os.path.isfile(path):
            raise SweepError(f"sweep: design {path!r} is neither 'grid', 'random' nor a CSV file")
        design = pandas.read_csv(path, float_precision="round_trip")  # 0.3 as Python reads it
    if not isinstance(design, pandas.DataFrame):
        raise SweepError(f"sweep: design must be 'grid', 'random', a DataFrame or a CSV path, "
                         f"not {type(design).__name__}")
    return [{k: _python(v) for k, v in row.items()} for row in design.to_dict("records")]


def _seed_list(seeds):
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        if seeds < 1:
            raise SweepError(f"sweep: seeds = {seeds} must be ≥ 1 (or a list of seeds)")
        return list(range(int(seeds)))
    values = [int(s) for s in seeds]
    if not values:
        raise SweepError("sweep: seeds is an empty list")
    return values


def _expand(design_points, seeds, repeats):
    """Every point: the design's order, then repeats, seeds innermost. A design row that names
    its own seed (or repeat) keeps it instead of being crossed with seeds (or repeats)."""
    out = []
    for p in design_points:
        params = {k: v for k, v in p.items() if k not in (_SEED, _REPEAT)}
        point_repeats = [int(p[_REPEAT])] if _REPEAT in p else range(repeats)
        point_seeds = [int(p[_SEED])] if _SEED in p else seeds
        for r in point_repeats:
            for s in point_seeds:
                out.append((params, s, r))
    return out


def _key_value(value):
    """A parameter value as a string that matches however the table stored it (20 vs 20.0)."""
    value = _python(value)
    if isinstance(value, str):
        try:
            return repr(float(value))
        except ValueError:
            return value
    try:
        return repr(float(value))
    except (TypeError, ValueError):
        return str(value)


def _point_key(params, seed, repeat):
    return json.dumps([[k, _key_value(v)] for k, v in sorted(params.items())] +
                      [int(seed), int(repeat)])


def _point_name(params, seed, repeat):
    """A file name for a point: name=value pairs, seed and repeat."""
    parts = [f"{k}={v}" for k, v in params.items()] + [f"seed={seed}", f"repeat={repeat}"]
    return re.sub(r"[^A-Za-z0-9_.=+-]", "_", "_".join(parts))


# ---- output files ----


class _Output:
    """The files of out=DIR, rewritten as results arrive: the table at most twice a second and
    the plots every 5 s (rewriting them per point would cost more than a small point), and
    everything at the end."""

    def __init__(self, directory, param_names):
        self.dir = directory
        self.param_names = param_names
        self.last_write = self.last_plot = -math.inf
        os.makedirs(directory, exist_ok=True)

    @property
    def csv(self):
        return os.path.join(self.dir, "results.csv")

    def previous(self):
        """Rows of an earlier run with status ok, by point key."""
        if not os.path.isfile(self.csv):
            return {}
        import pandas
        # round_trip: pandas' default float parser can miss the last bit of what to_csv wrote,
        # and a resumed row must equal the run it came from (and match its point's key)
        table = pandas.read_csv(self.csv, keep_default_na=False, na_values=[""],
                                float_precision="round_trip")
        done = {}
        for row in table.to_dict("records"):
            if row.get("status") != "ok":
                continue
            params = {k: _python(row[k]) for k in self.param_names if k in row}
            if len(params) != len(self.param_names):
                continue
            row = {k: _python(v) for k, v in row.items()}
            row["error"] = ""
            done[_point_key(params, row[_SEED], row[_REPEAT])] = row
        return done

    def due(self):
        return time.monotonic() - self.last_write >= 0.5

    def write(self, table, final=False):
        self.last_write = time.monotonic()
        tmp = self.csv + ".tmp"
        table.to_csv(tmp, index=False)
        os.replace(tmp, self.csv)
        table.to_pickle(os.path.join(self.dir, "results.pkl"))
        failed = table[table["status"] != "ok"]
        with open(os.path.join(self.dir, "failures.txt"), "w") as f:
            for row in failed.to_dict("records"):
                params = ", ".join(f"{k} = {row[k]!r}" for k in self.param_names)
                f.write(f"point {params}, seed = {row[_SEED]}, repeat = {row[_REPEAT]}\n")
                f.write(str(row["error"]).rstrip() + "\n\n")
        if final or self.last_write - self.last_plot >= 5.0:
            self.last_plot = self.last_write
            _plots(table, self.param_names, os.path.join(self.dir, "plots"))


def _plots(table, param_names, directory):
    """One PNG per metric and swept parameter: mean and min–max over seeds and repeats, one line
    per value of the other swept parameters when there are few of them."""
    ok = table[table["status"] == "ok"]
    metrics = [c for c in table.columns if c not in param_names and c not in _RESERVED]
    swept = [p for p in param_names if table[p].nunique() > 1]
    if ok.empty or not metrics or not swept:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(directory, exist_ok=True)
    for metric in metrics:
        for x in swept:
            others = [p for p in swept if p != x]
            by = others[0] if len(others) == 1 else others
            groups = ok.groupby(by, sort=True) if others and ok.groupby(by).ngroups <= 6 \
                else [((), ok)]
            fig, ax = plt.subplots(figsize=(6, 4))
            for label, part in groups:
                stats = part.groupby(x)[metric].agg(["mean", "min", "max"]).reset_index()
                label = label if isinstance(label, tuple) else (label,)
                text = ", ".join(f"{o} = {v}" for o, v in zip(others, label)) or "all points"
                ax.plot(stats[x], stats["mean"], marker="o", label=text)
                ax.fill_between(stats[x], stats["min"], stats["max"], alpha=0.2)
            ax.set_xlabel(x)
            ax.set_ylabel(metric)
            ax.set_title(f"{metric} against {x} (mean, min–max over seeds)")
            ax.legend(fontsize="small")
            fig.tight_layout()
            fig.savefig(os.path.join(directory, f"{metric}_vs_{x}.png"), dpi=80)
            plt.close(fig)


class _Progress:
    """One line on a terminal: points done / failed / left, elapsed, ETA."""

    def __init__(self, total, enabled):
        self.total, self.start = total, time.monotonic()
        self.enabled = enabled and sys.stderr.isatty()

    def show(self, done, failed, ran, finished=False):
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        left = self.total - done - failed
        eta = elapsed / ran * left if ran else 0.0
        sys.stderr.write(f"\r  points: {done} done / {failed} failed / {left} left   "
                         f"elapsed {elapsed:.1f} s   ETA {eta:.1f} s   " +
                         ("\n" if finished else ""))
        sys.stderr.flush()


# ---- the driver ----


def _table(rows, param_names):
    import pandas
    table = pandas.DataFrame(rows)
    metrics = [c for c in table.columns if c not in param_names and c not in _RESERVED]
    columns = list(param_names) + [_SEED, _REPEAT] + metrics + list(_TRAILING)
    return table.reindex(columns=columns)


def sweep(scene, params=None, seeds=1, design="grid", samples=None, repeats=1, workers=2,
          client=None, out=None, record=False, progress=True):
    """Runs the scene at every point of the design, crossed with repeats and seeds (innermost),
    and returns a pandas DataFrame, one row per point in that order: params..., seed, repeat,
    metrics..., wall_time, status, error.

    design: "grid" (every combination of `params`), "random" (`samples` points uniform between
    the first and last value of each parameter, from the fixed seed 0), or a DataFrame / CSV
    path of points. workers=0 runs the points one by one in this process; `client` is an
    existing dask.distributed.Client; else a LocalCluster of `workers` processes runs them.
    out=DIR writes results.csv, results.pkl, failures.txt, plots/ (and recordings/ with
    record=True) as results arrive, and skips points DIR/results.csv already has as ok.
    """
    scene = os.path.abspath(os.fspath(scene))
    if not os.path.isfile(scene):
        raise SweepError(f"sweep: scene '{scene}' does not exist")
    if int(repeats) < 1:
        raise SweepError(f"sweep: repeats = {repeats} must be ≥ 1")
    if record and out is None:
        raise SweepError("sweep: record=True writes DIR/recordings/; give out=DIR too")
    design_points = _design_points(params, design, samples)
    points = _expand(design_points, _seed_list(seeds), int(repeats))
    param_names = []
    for p, _, _ in points:
        param_names += [k for k in p if k not in param_names]

    output = _Output(os.fspath(out), param_names) if out is not None else None
    done = output.previous() if output else {}
    rows = [None] * len(points)
    todo = []
    for i, (p, s, r) in enumerate(points):
        previous = done.get(_point_key(p, s, r))
        if previous is not None:
            rows[i] = previous
        else:
            rec = None
            if record and output:
                rec = os.path.join(output.dir, "recordings", _point_name(p, s, r) + ".chrec")
                os.makedirs(os.path.dirname(rec), exist_ok=True)
            todo.append((i, p, s, r, rec))

    bar = _Progress(len(todo), progress)
    counts = {"ok": 0, "failed": 0}

    def arrived(i, row, declared):
        # a parameter the scene never declares is a typo: stop at the first point naming it
        if row["status"] != "ok" and row["error"].startswith(_UNDECLARED):
            raise SweepError(row["error"].rstrip())
        rows[i] = row
        counts["ok" if row["status"] == "ok" else "failed"] += 1
        bar.show(counts["ok"], counts["failed"], counts["ok"] + counts["failed"])
        if output and output.due():
            output.write(_table([r for r in rows if r is not None], param_names))

    if todo and workers == 0 and client is None:
        for i, p, s, r, rec in todo:
            arrived(i, *_task(scene, p, s, r, rec))
    elif todo:
        _run_on_dask(scene, todo, points, arrived, workers, client)
    bar.show(counts["ok"], counts["failed"], len(todo), finished=True)
    table = _table(rows, param_names)
    if output:
        output.write(table, final=True)
    return table


def _run_on_dask(scene, todo, points, arrived, workers, client):
    """Submits every point as a task keyed by the point and collects results as they come."""
    from distributed import Client, LocalCluster, as_completed
    own = None
    if client is None:
        if int(workers) < 1:
            raise SweepError(f"sweep: workers = {workers} must be ≥ 0")
        # worker processes import this package: the path it came from goes with them
        package_dir = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        path = os.environ.get("PYTHONPATH", "")
        if package_dir not in path.split(os.pathsep):
            os.environ["PYTHONPATH"] = package_dir + (os.pathsep + path if path else "")
        # the scheduler's HTTP server on a free port: a fixed 8787 clashes with other clusters
        cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                               dashboard_address=":0", host="127.0.0.1", silence_logs=40)
        own = client = Client(cluster)
    try:
        scene_id = hashlib.sha1(scene.encode()).hexdigest()[:12]
        # a design that lists one point twice gives one task (one key) that fills both rows
        futures = {}
        for i, p, s, r, rec in todo:
            key = "choreo-point-" + hashlib.sha1(
                (scene_id + _point_key(p, s, r) + str(rec)).encode()).hexdigest()
            future = client.submit(_task, scene, p, s, r, rec, key=key, pure=False)
            futures.setdefault(future, []).append(i)
        try:
            for future in as_completed(list(futures)):
                for i in futures[future]:
                    if future.status == "error":
                        p, s, r = points[i]
                        error = "".join(traceback.format_exception_only(
                            type(future.exception()), future.exception()))
                        row = dict(p, seed=s, repeat=r, wall_time=float("nan"), status="failed",
                                   error=f"the point's worker was lost (Dask gave up on it): {error}")
                        arrived(i, row, list(p))
                    else:
                        arrived(i, *future.result())
        finally:
            client.cancel(list(futures))
    finally:
        if own is not None:
            cluster = own.cluster
            own.close()
            cluster.close()


# ---- the command line ----


def _cli_value(text):
    """A --param value as the number it spells (int, then float), else the text."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


class _Usage(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _Usage(message)


def _parser():
    p = _Parser(prog="choreo sweep", description="Run a scene over a grid, list or random "
                "sample of parameter values and seeds on Dask workers.")
    p.add_argument("scene", help="the scene script (declares choreo.sweep_param)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="values of one parameter (repeat for more)")
    p.add_argument("--seeds", default="1", metavar="N", help="world seeds 0..N-1 (default 1)")
    p.add_argument("--repeats", default="1", metavar="R", help="repetitions of each point")
    p.add_argument("--design", nargs="+", default=["grid"], metavar="DESIGN",
                   help="how points are chosen: grid (default), list FILE.csv or random N")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler")
    p.add_argument("--workers", default="2", metavar="K",
                   help="local worker processes without --scheduler (0: run in this process)")
    p.add_argument("--record", action="store_true", help="record each point's first world")
    p.add_argument("-o", "--out", required=True, metavar="RESULTS/", help="output folder")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    return p


def _whole(option, text, least):
    try:
        n = int(text)
    except ValueError:
        n = None
    if n is None or n < least:
        raise _Usage(f"{option} '{text}' must be a whole number ≥ {least}")
    return n


def main(argv=None):
    """`choreo sweep SCENE.py --param NAME=V1,V2,... [...] -o RESULTS/`. Returns the exit status:
    0 every point ok, 1 some failed (the table says which), 2 usage."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        try:
            args = _parser().parse_args(argv)
        except SystemExit as e:  # --help
            return e.code or 0
        params = {}
        for item in args.param:
            name, sep, values = item.partition("=")
            if not sep or not name or not values:
                raise _Usage(f"--param '{item}' must be NAME=V1,V2,...")
            if name in params:
                raise _Usage(f"--param '{name}' is given twice")
            params[name] = [_cli_value(v) for v in values.split(",")]
        seeds = _whole("--seeds", args.seeds, 1)
        repeats = _whole("--repeats", args.repeats, 1)
        workers = _whole("--workers", args.workers, 0)
        kind, *rest = args.design
        samples = None
        if kind == "grid" and not rest:
            design = "grid"
        elif kind == "random" and len(rest) == 1:
            design, samples = "random", _whole("--design random", rest[0], 1)
        elif kind == "list" and len(rest) == 1:
            design = rest[0]
            if not os.path.isfile(design):
                raise _Usage(f"--design list '{design}': no such file")
        else:
            raise _Usage(f"--design '{' '.join(args.design)}' must be grid, list FILE.csv or "
                         "random N")
        if design != "grid" and design != "random" and params:
            raise _Usage("--param and --design list both give points; use one")
        if not os.path.isfile(args.scene):
            raise _Usage(f"scene '{args.scene}' does not exist")
    except _Usage as e:
        print(f"choreo sweep: {e}", file=sys.stderr)
        print("usage: choreo sweep SCENE.py --param NAME=V1,V2,... [--param ...] [--seeds N] "
              "[--repeats R] [--design grid | list FILE.csv | random N] [--scheduler ADDRESS] "
              "[--workers K] [--record] -o RESULTS/", file=sys.stderr)
        return 2
    client = None
    try:
        if args.scheduler:
            from distributed import Client
            try:
                client = Client(args.scheduler, timeout=10)
            except (OSError, TimeoutError) as e:
                print(f"choreo sweep: --scheduler '{args.scheduler}': cannot connect ({e})",
                      file=sys.stderr)
                return 2
        table = sweep(args.scene, params, seeds=seeds, design=design, samples=samples,
                      repeats=repeats, workers=workers, client=client, out=args.out,
                      record=args.record, progress=not args.quiet)
    except SweepError as e:
        print(f"choreo sweep: {e}", file=sys.stderr)
        return 2
    finally:
        if client is not None:
            client.close()
    failed = int((table["status"] != "ok").sum())
    print(f"sweep: {len(table)} points, {len(table) - failed} ok, {failed} failed; table "
          f"{os.path.join(args.out, 'results.csv')}" +
          (f", tracebacks {os.path.join(args.out, 'failures.txt')}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
