"""Throughput and per-point overhead of choreo.sweep (issue 17, item 8).

    PYTHONPATH=build/release/python python3 tests/bench/sweep_bench.py [repetitions] [--csv FILE]

Off by default like every benchmark (not a ctest case). Two measurements, each repeated and
interleaved so drifts of the shared machine hit every variant alike; medians with min and max:

1. Throughput (points per second of wall time) on the same 24 points
   (scenes/studies/snake_period.py, open ground and the obstacle field, two seeds, four cycles
   each): run serially in this process (run_point one after the other), as a sweep with
   workers=0, with 1 and 2 LocalCluster workers (client=), in a plain two-process compute loop
   (multiprocessing Pool(2) mapping run_point over the points, chunks of one), and as a bare
   client.map of run_point on the 2-worker cluster (Dask without the sweep's driver, to tell
   where a gap to Pool(2) comes from). Aim: 2 workers >= 0.95 of the Pool(2) loop. Each cluster
   or pool is started before the clocks start and a warm-up point has loaded the plugins in
   every process, so the figure is a long sweep's steady state (a sweep with workers=K and no
   client also starts its cluster, a few seconds).
2. Overhead per point on warm workers: N identical tiny points (a tenth of a cycle) through a
   1-worker sweep; the wall time per point minus the median of run_point's own wall_time for
   those points is what the machinery adds (scheduling, transfer, the table). Aim: <= 20 ms.

Before timing, it checks that every variant computes the same metrics, bit for bit."""

import argparse
import multiprocessing
import os
import statistics
import sys
import time

import choreo

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "..", "scenes", "studies", "snake_period.py")
METRICS = ["speed", "path_speed", "contact_fraction", "lateral_drift"]
THROUGHPUT = dict(period=[10.0, 14.0, 18.0, 22.0, 26.0, 30.0], amplitude=[0.4], cycles=[4.0],
                  obstacles=[0, 60])
SEEDS = 2  # two field placements: 24 points, so the tail of the sweep is a small share of it
TINY = dict(period=[20.0], amplitude=[0.4], cycles=[0.1], obstacles=[0])


def grid_points(params, seeds):
    """The sweep's points in its order (the design's, seeds innermost) as (params, seed)."""
    points = [{}]
    for name, values in params.items():
        points = [dict(p, **{name: v}) for p in points for v in values]
    return [(p, s) for p in points for s in range(seeds)]


def point_run(point):
    params, seed = point
    return choreo.run_point(SCENE, params, seed=seed)


def metrics_of(rows):
    return [tuple(float(r[m]).hex() for m in METRICS) for r in rows]


def timed(fn):
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def summary(values):
    return statistics.median(values), min(values), max(values)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("repetitions", type=int, nargs="?", default=5)
    parser.add_argument("--tiny-points", type=int, default=40)
    parser.add_argument("--csv", help="append the figures to this CSV file")
    args = parser.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    points = grid_points(THROUGHPUT, SEEDS)
    clusters = {k: LocalCluster(n_workers=k, threads_per_worker=1, processes=True,
                                dashboard_address=":0") for k in (1, 2)}
    clients = {k: Client(c) for k, c in clusters.items()}
    pool = multiprocessing.get_context("forkserver").Pool(2)
    try:
        # warm every process: plugins loaded, the scene's imports cached
        for client in clients.values():
            client.run(point_run, points[0])
        pool.map(point_run, [points[0]] * 2, chunksize=1)

        def sweep(**kw):
            frame = choreo.sweep(SCENE, params=THROUGHPUT, seeds=SEEDS, progress=False, **kw)
            assert (frame["status"] == "ok").all(), frame["error"]
            return frame.to_dict("records")

        variants = {
            "serial run_point": lambda: [point_run(p) for p in points],
            "sweep workers=0": lambda: sweep(workers=0),
            "sweep 1 worker": lambda: sweep(client=clients[1]),
            "sweep 2 workers": lambda: sweep(client=clients[2]),
            "Pool(2) run_point": lambda: pool.map(point_run, points, chunksize=1),
            # Dask alone, without the sweep's table: where a gap to Pool(2) comes from
            "client.map 2 workers": lambda: clients[2].gather(
                clients[2].map(point_run, points, pure=False)),
        }
        reference = None
        times = {name: [] for name in variants}
        for rep in range(args.repetitions):
            for name, fn in variants.items():
                seconds, rows = timed(fn)
                got = metrics_of(rows)
                reference = reference or got
                if got != reference:
                    sys.exit(f"{name} computed other metrics than the serial run: the figures "
                             "would compare different work")
                times[name].append(seconds)

        overhead, inner = [], []
        for rep in range(args.repetitions):
            seconds, frame = timed(lambda: choreo.sweep(
                SCENE, params=TINY, repeats=args.tiny_points, client=clients[1], progress=False))
            assert (frame["status"] == "ok").all(), frame["error"]
            assert frame[METRICS].nunique().max() == 1, "identical points differ"
            per_point = seconds / len(frame)
            alone = statistics.median(frame["wall_time"])
            overhead.append(per_point - alone)
            inner.append(alone)
    finally:
        pool.terminate()
        for client in clients.values():
            client.close()
        for cluster in clusters.values():
            cluster.close()

    n = len(points)
    pool_rate = statistics.median(n / t for t in times["Pool(2) run_point"])
    print(f"{n} points ({', '.join(f'{k} {v}' for k, v in THROUGHPUT.items())}, "
          f"seeds 0-{SEEDS - 1}), "
          f"{args.repetitions} repetitions, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.2f} at the end")
    print(f"{'variant':20s} {'points/s median (min-max)':28s} {'vs serial':>9s}"
          f" {'vs Pool(2)':>10s}")
    serial_rate = statistics.median(n / t for t in times["serial run_point"])
    rows = []
    for name, t in times.items():
        med, lo, hi = summary([n / x for x in t])
        rows.append((name, med, lo, hi))
        print(f"{name:20s} {med:8.2f} ({lo:.2f}-{hi:.2f}){'':12s} {med / serial_rate:9.2f}"
              f" {med / pool_rate:10.2f}")
    med, lo, hi = summary([1e3 * x for x in overhead])
    print(f"overhead per point, 1 warm worker, {args.tiny_points} identical points of "
          f"{1e3 * statistics.median(inner):.1f} ms: {med:.1f} ms median ({lo:.1f}-{hi:.1f})")
    if args.csv:
        new = not os.path.exists(args.csv)
        with open(args.csv, "a") as f:
            if new:
                f.write("measure,variant,median,min,max,unit\n")
            for name, m, l, h in rows:
                f.write(f"throughput,{name},{m:.3f},{l:.3f},{h:.3f},points/s\n")
            f.write(f"overhead,sweep 1 worker,{med:.2f},{lo:.2f},{hi:.2f},ms/point\n")


if __name__ == "__main__":
    main(sys.argv[1:])
