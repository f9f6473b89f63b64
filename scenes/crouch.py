"""The built-in human (de Leva 1996, 75 kg, 1.75 m) stands, crouches until the pelvis is 0.28 m
lower (ankles, knees and hips flexed, the trunk leaning forward and the arms reaching forward, each
pose solved so that its centre of mass stands over the feet), holds, and rises again, in 6 s on
the articulated engine at dt = 1e-3 with ground contact (digest 002 §6 item 5, "Crouch").

A choreo.balance.static controller plans the ground reactions: the whole weight, its centre of
pressure inside the support polygon of the feet, moved against the centre of mass's error and
velocity. Its static torques g(q) - J^T f (feedforward=True) and a joint-space PD toward the
solved poses drive the joints (the stand-in for the antagonistic actuator until it is in main).

    choreo run scenes/crouch.py
    choreo run scenes/crouch.py --render crouch.mp4

Prints the pelvis drop, the smallest margin of the centre of mass inside the support polygon,
whether anything but the feet touched the ground, the final pose error and the real-time factor.
"""

import math
import time

import numpy as np

import choreo

DT = 1e-3
STAND, DOWN, HOLD, UP, SETTLE = 0.5, 2.0, 1.0, 2.0, 0.5  # s: 6 s in all
# the deepest pose: ankles dorsiflexed near their 20° limit, knees flexed, the spine rounded a
# little, the shoulders flexed (the arms forward of the leaning trunk); the hips are solved
ANKLE, KNEE, SPINE, ARMS = 0.33, 1.50, 0.15, 0.8  # rad
# knees and elbows never straight: a joint held at its limit meets the limit's spring as well as
# the drive's, and the two together are too stiff for the step on the light forearm
KNEE_REST, ELBOW = 0.05, 0.3  # rad
# where every pose puts the centre of mass, relative to the ankles (m forward): the crouch cannot
# bring it further forward than about 4 cm without folding the hips past 120°, so the standing
# pose leans to the same place, and the balance's reference is there too
COM_AHEAD = 0.03
# the support polygon's centroid ahead of the ankles: the trapezoid of the soles, heel corners
# 0.05 m behind the ankle (width 0.24 m across both feet), toe corners 0.209 m ahead (0.26 m)
HEEL, TOE = -0.05, 0.209
CENTROID = HEEL + (TOE - HEEL) * (0.24 + 2 * 0.26) / (3 * (0.24 + 0.26))

MODEL = choreo.motion.model("human")
NAMES = MODEL.coordinate_names
INDEX = {n: i for i, n in enumerate(NAMES)}


def about_y(angle):
    """The quaternion (w, x, y, z) of a turn by `angle` about +y (the trunk leaning forward)."""
    return [math.cos(0.5 * angle), 0.0, math.sin(0.5 * angle), 0.0]


def pose(depth, hip):
    """The human's coordinates at crouch depth 0..1 with hip flexion `hip` (rad), the root
    pitched so that the feet stay flat (its pitch is hip - knee + ankle), the ankles at x = 0."""
    q = np.array(MODEL.neutral_q(), dtype=float)
    ankle, knee = depth * ANKLE, KNEE_REST + depth * (KNEE - KNEE_REST)
    pitch = hip - knee + ankle
    q[INDEX["root:qw"]:INDEX["root:qw"] + 4] = about_y(pitch)
    for j, a in (("lumbar", depth * SPINE), ("thoracic", depth * SPINE), ("neck", -2 * depth * SPINE)):
        q[INDEX[f"{j}:qw"]:INDEX[f"{j}:qw"] + 4] = about_y(a)
    for s in ("l", "r"):
        q[INDEX[f"hip_{s}:qw"]:INDEX[f"hip_{s}:qw"] + 4] = about_y(-hip)
        q[INDEX[f"shoulder_{s}:qw"]:INDEX[f"shoulder_{s}:qw"] + 4] = about_y(-depth * ARMS)
        q[INDEX[f"knee_{s}"]] = knee
        q[INDEX[f"elbow_{s}"]] = ELBOW
        q[INDEX[f"ankle_{s}_y"]] = ankle
    # on the ground: the soles at z = 0, the ankles above x = 0
    motion = choreo.Motion(MODEL, 30.0, 1)
    motion.q = np.array([q])
    ankle_p = motion.body_positions(["foot_l"])[0][0]
    q[INDEX["root:x"]] -= ankle_p[0]
    q[INDEX["root:z"]] -= ankle_p[2] - 0.07
    return q


def com_ahead(q):
    """The centre of mass ahead of the left ankle (m), and the pelvis height (m)."""
    motion = choreo.Motion(MODEL, 30.0, 1)
    motion.q = np.array([q])
    com = motion.center_of_mass()[0]
    ankle = motion.body_positions(["foot_l"])[0][0]
    return com[0] - ankle[0], q[INDEX["root:z"]]


def solve(depth):
    """The pose at `depth` whose centre of mass stands COM_AHEAD ahead of the ankles (the hip
    flexion found by bisection: the centre of mass moves forward as the hips flex)."""
    lo, hi = -0.5, 2.4
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if com_ahead(pose(depth, mid))[0] > COM_AHEAD:
            hi = mid
        else:
            lo = mid
    return pose(depth, 0.5 * (lo + hi))


def smooth(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def depth_at(t):
    """Crouch depth 0..1 at time t: stand, go down, hold, rise, settle."""
    if t < STAND:
        return 0.0
    if t < STAND + DOWN:
        return smooth((t - STAND) / DOWN)
    if t < STAND + DOWN + HOLD:
        return 1.0
    return 1.0 - smooth((t - STAND - DOWN - HOLD) / UP)


def build(world):
    """Adds the human in the standing pose, its balance and the joint drive; returns their names
    and the solved poses (depth → q) on a grid of 51 depths."""
    depths = np.linspace(0.0, 1.0, 51)
    poses = np.array([solve(d) for d in depths])
    world.add("choreo.articulated.character", name="human", model="human", q0=list(poses[0]))
    world.add("choreo.balance.static", name="balance", target="human", feedforward=True,
              reference=(COM_AHEAD - CENTROID, 0.0))
    world.add("choreo.articulated.pd", name="drive", target="human", targets=list(poses[0]))
    return depths, poses


def target_at(depths, poses, depth):
    """The solved pose at `depth`, interpolated between grid poses (quaternions renormalised by
    the PD's set_target)."""
    i = min(int(depth * (len(depths) - 1)), len(depths) - 2)
    u = depth * (len(depths) - 1) - i
    return (1.0 - u) * poses[i] + u * poses[i + 1]


def run(world, depths, poses, every=10):
    """Runs the crouch; returns its numbers (drop m, minimum margin m, non-foot contact height m,
    final pose error deg, real-time factor)."""
    human, balance, drive = world.get("human"), world.get("balance"), world.get("drive")
    feet = np.asarray(human.contact_heights()) < 1e-3  # the soles, on the ground at the start
    z0 = float(human.q()[INDEX["root:z"]])
    lowest, min_margin, others = z0, math.inf, math.inf
    start = time.perf_counter()
    steps = int(round((STAND + DOWN + HOLD + UP + SETTLE) / DT))
    for k in range(0, steps, every):
        drive.set_target(list(target_at(depths, poses, depth_at(k * DT))))
        world.step(every)
        lowest = min(lowest, float(human.q()[INDEX["root:z"]]))
        min_margin = min(min_margin, float(balance.margin()))
        others = min(others, float(np.min(np.asarray(human.contact_heights())[~feet])))
    wall = time.perf_counter() - start
    # the final pose against the start: the largest joint angle apart (root excluded)
    q, q0 = np.asarray(human.q()), poses[0]
    error = 0.0
    for name, i in INDEX.items():
        if name.startswith("root"):
            continue
        if name.endswith(":qw"):
            a, b = q[i:i + 4], q0[i:i + 4]
            error = max(error, 2.0 * math.acos(min(1.0, abs(float(np.dot(a, b))))))
        elif ":q" not in name:
            error = max(error, abs(float(q[i] - q0[i])))
    return dict(drop=z0 - lowest, min_margin=min_margin, others=others,
                final_error_deg=math.degrees(error), rtf=world.time / wall,
                fallen=float(human.center_of_mass()[2]) < 0.5)


if __name__ == "__main__":
    world = choreo.World(dt=DT)
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    depths, poses = build(world)
    world.camera(eye=(2.4, -2.4, 1.3), target=(0.0, 0.0, 0.6))
    world.record("crouch.chrec", every=20)
    r = run(world, depths, poses)
    print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s")
    print(f"pelvis drop {r['drop']:.3f} m (solved deepest pose: "
          f"{poses[0][INDEX['root:z']] - poses[-1][INDEX['root:z']]:.3f} m)")
    print(f"smallest margin of the centre of mass inside the support polygon {r['min_margin']:.3f} m")
    print(f"lowest point of anything but the soles {r['others']:.3f} m above the ground")
    print(f"final pose within {r['final_error_deg']:.2f} deg of the start, "
          f"real-time factor {r['rtf']:.2f}")
