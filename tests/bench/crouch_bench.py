"""The crouch of scenes/crouch.py at 1 kHz (the human, its static balance and the antagonistic
actuator sampling the planned ground reactions), stepped without recording or probes, against the
bare human standing still on the same engine and integrator in the same process. Prints the
real-time factor (one core) median, min and max over the repetitions, with the gains re-solved every
step and at the scene's 100 Hz, and the ratio of their step costs to the bare step.

    PYTHONPATH=build/release/python python3 tests/bench/crouch_bench.py [repetitions]

Off by default like every benchmark (not a ctest case). Aim (issue 12): >= 50x real time."""

import importlib.util
import os
import statistics
import sys
import time

import choreo

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(
    "crouch", os.path.join(HERE, "..", "..", "scenes", "crouch.py"))
crouch = importlib.util.module_from_spec(spec)
spec.loader.exec_module(crouch)

STEPS = 6000  # the whole crouch: stand, down, hold, up, settle


def world():
    w = choreo.World(dt=crouch.DT)
    w.use_integrator("choreo.integrators.semi_implicit_euler")
    return w


def timed(w, steps):
    w.step(1)  # prepares the world
    start = time.perf_counter()
    w.step(steps - 1)
    return (time.perf_counter() - start) / (steps - 1)


def main(repetitions):
    rows = {"bare": [], "every step": [], "100 Hz": []}
    falls = 0
    for _ in range(repetitions):
        # interleaved, so drifts of the shared machine hit every variant alike
        w = world()
        stand = crouch.solve(0.0)
        w.add("choreo.articulated.character", name="human", model="human", q0=list(stand))
        rows["bare"].append(timed(w, 1000))
        for name, rate in (("every step", 0.0), ("100 Hz", crouch.SAMPLE_RATE)):
            w = world()
            crouch.build(w, sample_rate=rate)
            rows[name].append(timed(w, STEPS))
            falls += w.get("human").center_of_mass()[2] < 0.5
    bare = statistics.median(rows["bare"])
    print(f"{'variant':12s} {'us/step median (min-max)':28s} {'x real time median (min-max)':30s} ratio to bare")
    for name, t in rows.items():
        rtf = sorted(crouch.DT / x for x in t)
        print(f"{name:12s} {1e6 * statistics.median(t):8.2f} ({1e6 * min(t):.2f}-{1e6 * max(t):.2f})"
              f"{'':8s} {statistics.median(rtf):8.1f} ({rtf[0]:.1f}-{rtf[-1]:.1f}){'':12s}"
              f" {statistics.median(t) / bare:5.2f}")
    if falls:
        print(f"warning: the human fell in {falls} runs; the figures are not of the crouch")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
