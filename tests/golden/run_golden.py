"""Runs one scene as a golden regression case.

The scene declares GOLDEN = dict(steps=N, dt=h[, threads=k]); the runner executes it through the
host app with --until N*h, reads the run summary and compares it with the stored data: the state
hash exactly (when --exact ON), and every simulator's centre of mass to a relative 1e-9.
With CHOREO_UPDATE_GOLDEN=1 it rewrites the data file instead (commit it with a [GOLDEN] entry in
docs/CHANGES.md saying why results moved).
"""

import argparse
import ast
import json
import os
import subprocess
import sys
import tempfile


def golden_spec(scene):
    tree = ast.parse(open(scene).read(), scene)
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "GOLDEN" for t in node.targets):
            # GOLDEN is written as dict(...): evaluate just that expression, with nothing else in scope
            return eval(compile(ast.Expression(node.value), scene, "eval"), {"__builtins__": {}, "dict": dict})
    sys.exit(f"{scene}: no GOLDEN = dict(steps=..., dt=...) at module level")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--choreo", required=True)
    p.add_argument("--scene", required=True)
    p.add_argument("--data", required=True)
    p.add_argument("--exact", default="OFF")
    a = p.parse_args()
    spec = golden_spec(a.scene)
    until = spec["steps"] * spec["dt"]
    with tempfile.TemporaryDirectory() as tmp:
        summary_path = os.path.join(tmp, "summary.json")
        r = subprocess.run([a.choreo, "run", a.scene, "--until", repr(until), "--summary", summary_path,
                            "--quiet"], capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if r.returncode != 0:
            sys.exit(f"scene failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
        summary = json.load(open(summary_path))
    got = {"scene": os.path.basename(a.scene), "golden": spec,
           "worlds": [{"steps": w["steps"], "state_hash": w.get("state_hash"),
                       "objects": [o for o in w["objects"] if "center_of_mass" in o]}
                      for w in summary["worlds"]]}
    if os.environ.get("CHOREO_UPDATE_GOLDEN") == "1":
        os.makedirs(os.path.dirname(a.data), exist_ok=True)
        with open(a.data, "w") as f:
            json.dump(got, f, indent=2)
            f.write("\n")
        print(f"updated {a.data}")
        return
    if not os.path.exists(a.data):
        sys.exit(f"no golden data at {a.data}; run with CHOREO_UPDATE_GOLDEN=1 to create it")
    want = json.load(open(a.data))
    problems = []
    if len(want["worlds"]) != len(got["worlds"]):
        problems.append(f"{len(got['worlds'])} worlds, expected {len(want['worlds'])}")
    for wi, (ww, gw) in enumerate(zip(want["worlds"], got["worlds"])):
        if ww["steps"] != gw["steps"]:
            problems.append(f"world {wi}: {gw['steps']} steps, expected {ww['steps']}")
        if a.exact == "ON" and ww["state_hash"] != gw["state_hash"]:
            problems.append(f"world {wi}: state hash {gw['state_hash']}, expected {ww['state_hash']}")
        for wo, go in zip(ww["objects"], gw["objects"]):
            for k, (x, y) in enumerate(zip(wo["center_of_mass"], go["center_of_mass"])):
                if abs(x - y) > 1e-9 * max(1.0, abs(x)):
                    problems.append(f"world {wi} '{wo['name']}': center_of_mass[{k}] = {y!r}, expected {x!r}")
    if problems:
        sys.exit("golden mismatch for " + a.scene + ":\n  " + "\n  ".join(problems))
    print(f"golden {os.path.basename(a.scene)}: {len(got['worlds'])} world(s) match"
          + (" (exact hash)" if a.exact == "ON" else " (tolerance)"))


if __name__ == "__main__":
    main()
