"""The study scene scenes/studies/snake_period.py, and one line per finished run appended to the
file named by CHOREO_SWEEP_TEST_LOG (when set), so a test can count the points a sweep executed
whatever the sweep itself prints."""

import os
import runpy

import choreo

runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "scenes",
                            "studies", "snake_period.py"), run_name="__main__")
log = os.environ.get("CHOREO_SWEEP_TEST_LOG")
if log:
    with open(log, "a") as f:
        f.write(f"{os.getpid()} period={choreo.sweep_param('period', 20.0)!r}\n")
