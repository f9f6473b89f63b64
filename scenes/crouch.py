"""The built-in human (de Leva 1996, 75 kg, 1.75 m) stands, crouches until the pelvis is 0.28 m
lower (ankles, knees and hips flexed, the trunk leaning forward and the arms reaching forward, each
pose solved so that its centre of mass stands over the feet), holds, and rises again, in 6 s on
the articulated engine at dt = 1e-3 with ground contact (digest 002 §6 item 5, "Crouch").

A choreo.balance.static controller plans the ground reactions: the whole weight, its centre of
pressure inside the support polygon of the feet, moved against the centre of mass's error and
velocity. A choreo.antagonistic.actuator drives every joint through an animation of the solved
poses (keyframes on the way down and up, linear between them). With compensation = "all" and
loads = "balance" its gains make each pose the equilibrium of the springs and the external torque
of gravity and the planned ground reactions, sampled at the current state (update = "sample", the
paper's choice for a lower body on the ground).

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
# the drive's (with the PD stand-in, elbows held straight blew up 1.3 s into the crouch)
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
    spine = (("lumbar", depth * SPINE), ("thoracic", depth * SPINE), ("neck", -2 * depth * SPINE))
    for j, a in spine:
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


# the actuator's DOFs and their tensions K (N·m/rad, one per DOF; a ball joint has 3). Each is
# about the most a step of 1 ms carries: K <= 0.04 I/dt^2 (omega_n dt <= 0.2, the actuator's own
# bound), I = 1/(H^-1)_ii the DOF's effective inertia at the neutral pose (measured: 0.043 kg·m²
# for lumbar:y, 0.0076 for ankle_y, 0.0013 for the forearm twist)
DRIVE = [("lumbar", [1500.0] * 3), ("thoracic", [1500.0] * 3), ("neck", [500.0] * 3),
         ("head_nod", [250.0])]
for _side in ("l", "r"):
    DRIVE += [(f"clavicle_{_side}_z", [400.0]), (f"clavicle_{_side}_x", [400.0]),
              (f"shoulder_{_side}", [500.0, 500.0, 100.0]), (f"elbow_{_side}", [200.0]),
              (f"forearm_{_side}", [40.0]), (f"wrist_{_side}_x", [60.0]),
              (f"wrist_{_side}_y", [50.0]), (f"hip_{_side}", [1500.0, 1500.0, 1400.0]),
              (f"knee_{_side}", [2500.0]), (f"ankle_{_side}_y", [300.0]),
              (f"ankle_{_side}_x", [80.0])]
# k_d = DAMPING · K: at the bound above, k_d dt = I/2 (the most an explicit step damps)
DAMPING = 0.0125  # s
# the gains are re-solved from the sampled ground reactions 100 times a second and held between
# (G8): the same crouch to the millimetre as every step, at about 1.4 times the speed
# (tests/bench/crouch_bench.py)
SAMPLE_RATE = 100.0  # Hz
KEYS = 8  # keyframes on the way down and on the way up


def angles(q):
    """The actuator's DOF angles of q in DRIVE's order: scalar joints as they are, a ball joint
    as the rotation vector of its quaternion."""
    out = []
    for joint, tensions in DRIVE:
        if len(tensions) == 1:
            out.append(float(q[INDEX[joint]]))
            continue
        w, x, y, z = q[INDEX[f"{joint}:qw"]:INDEX[f"{joint}:qw"] + 4]
        s = math.sqrt(x * x + y * y + z * z)
        scale = 2.0 * math.atan2(s, w) / s if s > 1e-12 else 2.0
        out += [x * scale, y * scale, z * scale]
    return out


def animation():
    """The actuator's poses: KEYS keyframes down, their depths on the smooth-step curve so that
    the linear pieces between them follow it, and KEYS up."""
    poses = []
    for start, span, depth in ((STAND, DOWN, lambda u: smooth(u)),
                               (STAND + DOWN + HOLD, UP, lambda u: 1.0 - smooth(u))):
        for i in range(1, KEYS + 1):
            poses.append(dict(time=start + (i - 1) * span / KEYS, duration=span / KEYS,
                              pose=angles(solve(depth(i / KEYS))), transition="linear"))
    return poses


def build(world, compensation="all", sample_rate=SAMPLE_RATE):
    """Adds the human in the standing pose, its balance and its actuator; returns the standing
    and the deepest pose. compensation = "gravity" leaves the ground reactions out of the
    actuator's estimate (the control case: the crouch then falls)."""
    stand, deep = solve(0.0), solve(1.0)
    world.add("choreo.articulated.character", name="human", model="human", q0=list(stand))
    world.add("choreo.balance.static", name="balance", target="human",
              reference=(COM_AHEAD - CENTROID, 0.0))
    world.add("choreo.antagonistic.actuator", name="drive", target="human",
              joints=" ".join(j for j, _ in DRIVE), tension=[k for _, ks in DRIVE for k in ks],
              compensation=compensation, loads="balance" if compensation == "all" else "",
              update="sample", damping_mode="ratio",
              damping=DAMPING, sample_rate=sample_rate, animation=animation())
    return stand, deep


def run(world, stand, every=10):
    """Runs the crouch; returns its numbers: the pelvis drop (m), the smallest margin of the
    centre of mass inside the support polygon (m), the lowest point of anything but the soles
    (m), the final pose's largest joint angle from the start (deg), the real-time factor, and
    whether the centre of mass fell below 0.5 m."""
    human, balance = world.get("human"), world.get("balance")
    feet = np.asarray(human.contact_heights()) < 1e-3  # the soles, on the ground at the start
    z0 = float(human.q()[INDEX["root:z"]])
    lowest, min_margin, others = z0, math.inf, math.inf
    start = time.perf_counter()
    steps = int(round((STAND + DOWN + HOLD + UP + SETTLE) / DT))
    for _ in range(0, steps, every):
        world.step(every)
        lowest = min(lowest, float(human.q()[INDEX["root:z"]]))
        min_margin = min(min_margin, float(balance.margin()))
        others = min(others, float(np.min(np.asarray(human.contact_heights())[~feet])))
    wall = time.perf_counter() - start
    q = np.asarray(human.q())
    error = 0.0
    for name, i in INDEX.items():
        if name.startswith("root"):
            continue
        if name.endswith(":qw"):
            dot = abs(float(np.dot(q[i:i + 4], stand[i:i + 4])))
            error = max(error, 2.0 * math.acos(min(1.0, dot)))
        elif ":q" not in name:
            error = max(error, abs(float(q[i] - stand[i])))
    return dict(drop=z0 - lowest, min_margin=min_margin, others=others,
                final_error_deg=math.degrees(error), rtf=world.time / wall,
                fallen=float(human.center_of_mass()[2]) < 0.5)


if __name__ == "__main__":
    world = choreo.World(dt=DT)
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    stand, deep = build(world)
    world.camera(eye=(1.6, -1.9, 1.0), target=(0.05, 0.0, 0.5))
    world.record("crouch.chrec", every=20)
    r = run(world, stand)
    print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s")
    print(f"pelvis drop {r['drop']:.3f} m (the deepest solved pose: "
          f"{stand[INDEX['root:z']] - deep[INDEX['root:z']]:.3f} m)")
    print(f"smallest margin of the centre of mass inside the support polygon "
          f"{r['min_margin']:.3f} m")
    print(f"lowest point of anything but the soles {r['others']:.3f} m above the ground")
    print(f"final pose within {r['final_error_deg']:.2f} deg of the start, "
          f"real-time factor {r['rtf']:.2f}")
