"""Exact URDF FK of iCub's right/left sole vs the idealised leg the engine would use
(canonical frame = root_link turned by pi about z; role angles with signs from the axes)."""
import math, random, sys, xml.etree.ElementTree as ET
sys.path.insert(0, "tools")
from urdf_facts import rpy, mm, mv, compose, origin, vec
def axis_rot(a, q):
    x, y, z = a; c, s = math.cos(q), math.sin(q); C = 1 - c
    return [[c+x*x*C, x*y*C-z*s, x*z*C+y*s], [y*x*C+z*s, c+y*y*C, y*z*C-x*s], [z*x*C-y*s, z*y*C+x*s, c+z*z*C]]
def Rx(q): return axis_rot((1,0,0), q)
def Ry(q): return axis_rot((0,1,0), q)
def Rz(q): return axis_rot((0,0,1), q)
root = ET.parse(sys.argv[1]).getroot()
J = {j.get("name"): j for j in root.findall("joint")}
by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
def fk(link, q):
    path = []
    while link in by_child: path.append(by_child[link]); link = by_child[link].find("parent").get("link")
    T = ([[1,0,0],[0,1,0],[0,0,1]], [0,0,0])
    for j in reversed(path):
        T = compose(T, origin(j))
        if j.get("type") != "fixed": T = compose(T, (axis_rot(vec(j.find("axis").get("xyz")), q.get(j.get("name"), 0.0)), [0,0,0]))
    return T
C = Rz(math.pi)
def canon(T): return (mm(C, T[0]), mv(C, T[1]))  # frame pose in canonical coords (C^T = C for a half turn)
roles = ["hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll"]
role_axis = {"hip_pitch": (0,1,0), "hip_roll": (1,0,0), "hip_yaw": (0,0,1), "knee": (0,1,0), "ankle_pitch": (0,1,0), "ankle_roll": (1,0,0)}
worst = {}
for side in "rl":
    signs = {}
    for r in roles:
        j = J[f"{side}_{r}"]; Rw = canon(fk(j.find("child").get("link"), {}))[0]
        a = mv(Rw, vec(j.find("axis").get("xyz")))
        d = sum(x*y for x, y in zip(a, role_axis[r])); signs[r] = round(d)
        assert abs(abs(d) - 1) < 1e-6, (side, r, a)
    hip = canon(fk(f"{side}_hip_2", {}))[1]      # hip pitch/roll intersection (roll joint origin)
    knee0 = canon(fk(f"{side}_lower_leg", {}))[1]; ankle0 = canon(fk(f"{side}_ankle_2", {}))[1]; sole0 = canon(fk(f"{side}_sole", {}))
    a = math.dist(hip, knee0); c = math.dist(knee0, ankle0); s = math.dist(ankle0, sole0[1])
    print(f"{side}: signs {signs}; hip centre {[round(x,5) for x in hip]}, thigh {a:.5f}, shank {c:.5f}, ankle->sole {s:.5f}, knee-hip x offset {knee0[0]-hip[0]:+.5f}")
    random.seed(1); err = 0.0; rerr = 0.0
    for _ in range(2000):
        th = {"hip_pitch": random.uniform(-1.2, 0.5), "hip_roll": random.uniform(-0.3, 0.3), "hip_yaw": random.uniform(-0.5, 0.5),
              "knee": random.uniform(0, 1.8), "ankle_pitch": random.uniform(-0.6, 0.6), "ankle_roll": random.uniform(-0.4, 0.4)}
        q = {f"{side}_{r}": signs[r]*th[r] for r in roles}
        ex = canon(fk(f"{side}_sole", q))
        Rh = mm(mm(Ry(th["hip_pitch"]), Rx(th["hip_roll"])), Rz(th["hip_yaw"]))
        kn = [h + d for h, d in zip(hip, mv(Rh, [0,0,-a]))]; Rs = mm(Rh, Ry(th["knee"]))
        an = [k + d for k, d in zip(kn, mv(Rs, [0,0,-c]))]; Rf = mm(mm(Rs, Ry(th["ankle_pitch"])), Rx(th["ankle_roll"]))
        so = [p + d for p, d in zip(an, mv(Rf, [0,0,-s]))]
        err = max(err, math.dist(so, ex[1])); rerr = max(rerr, max(abs(Rf[i][k]-ex[0][i][k]) for i in range(3) for k in range(3)))
        # the COMAN ankle order (roll then pitch) on the same angles, to show the order matters
    Rf2 = mm(mm(Rs, Rx(th["ankle_roll"])), Ry(th["ankle_pitch"]))
    print(f"   idealised (pitch-then-roll ankle) vs exact over 2000 random poses: max sole position error {err*1000:.2f} mm, max rotation-matrix entry error {rerr:.2e}; "
          f"COMAN's roll-then-pitch order on the last pose: entry error {max(abs(Rf2[i][k]-ex[0][i][k]) for i in range(3) for k in range(3)):.3f}")
