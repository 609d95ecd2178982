"""Analytic leg IK with a pitch-then-roll ankle (iCub), checked against the idealised FK
(round trip) and the exact URDF FK (what the simulator would do with the angles)."""
import math, random, sys
sys.argv = [sys.argv[0], sys.argv[1]]
sys.path.insert(0, "tools")
import io, contextlib
with contextlib.redirect_stdout(io.StringIO()):
    from leg_model_check import fk, canon, Rx, Ry, Rz, mm, mv
def T(M): return [[M[j][i] for j in range(3)] for i in range(3)]
A, C, S = 0.23453, 0.20050, 0.0645
HIP = {"r": [-0.00645, -0.0701, -0.11991], "l": [-0.00645, 0.0701, -0.11991]}
SIGN = {"r": dict(hip_pitch=-1, hip_roll=-1, hip_yaw=-1, knee=-1, ankle_pitch=1, ankle_roll=-1),
        "l": dict(hip_pitch=-1, hip_roll=1, hip_yaw=1, knee=-1, ankle_pitch=1, ankle_roll=1)}
def ideal_fk(th, side):
    Rh = mm(mm(Ry(th[0]), Rx(th[1])), Rz(th[2])); kn = [h + d for h, d in zip(HIP[side], mv(Rh, [0, 0, -A]))]
    Rs = mm(Rh, Ry(th[3])); an = [k + d for k, d in zip(kn, mv(Rs, [0, 0, -C]))]
    Rf = mm(mm(Rs, Ry(th[4])), Rx(th[5])); return Rf, [p + d for p, d in zip(an, mv(Rf, [0, 0, -S]))]
def ik(Rf, p, side):
    ankle = [a + b for a, b in zip(p, mv(Rf, [0, 0, S]))]
    hv = [h - a for h, a in zip(HIP[side], ankle)]; d = math.sqrt(sum(x*x for x in hv))
    k = math.acos(max(-1, min(1, (d*d - A*A - C*C) / (2*A*C))))
    r = mv(T(Rf), hv)                                   # hip seen from the foot
    roll = math.atan2(r[1], r[2]); w = math.hypot(r[1], r[2])
    vx, vz = -A*math.sin(k), C + A*math.cos(k)          # hip - ankle in the shank frame
    pitch = math.remainder(math.atan2(vx, vz) - math.atan2(r[0], w), 2*math.pi)
    m = mm(mm(mm(Rf, Rx(-roll)), Ry(-pitch)), Ry(-k))   # = Ry(q1) Rx(q2) Rz(q3)
    q2 = math.asin(max(-1, min(1, -m[1][2]))); q3 = math.atan2(m[1][0], m[1][1]); q1 = math.atan2(m[0][2], m[2][2])
    return [q1, q2, q3, k, pitch, roll]
random.seed(3); worst_rt = worst_ex = worst_q = 0.0
for side in "rl":
    for _ in range(3000):
        th = [random.uniform(-1.2, 0.4), random.uniform(-0.3, 0.3), random.uniform(-0.6, 0.6), random.uniform(0.05, 1.4), random.uniform(-0.6, 0.6), random.uniform(-0.4, 0.4)]
        Rf, p = ideal_fk(th, side); q = ik(Rf, p, side)
        worst_rt = max(worst_rt, max(abs(a - b) for a, b in zip(q, th)))
        # exact: sole pose from the URDF at these role angles -> IK -> exact FK again
        names = ["hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll"]
        ex = canon(fk(f"{side}_sole", {f"{side}_{n}": SIGN[side][n]*t for n, t in zip(names, th)}))
        q2 = ik(ex[0], ex[1], side)
        ex2 = canon(fk(f"{side}_sole", {f"{side}_{n}": SIGN[side][n]*t for n, t in zip(names, q2)}))
        worst_ex = max(worst_ex, math.dist(ex[1], ex2[1])); worst_q = max(worst_q, max(abs(a - b) for a, b in zip(q2, th)))
print(f"round trip on the idealised leg: max angle error {worst_rt:.2e} rad")
print(f"exact URDF sole -> idealised IK -> exact FK: max sole position error {worst_ex*1000:.2f} mm, max angle error {worst_q:.4f} rad")
# Branch: roll = atan2(r_y, r_z) takes the solution with the hip above the ankle in the rolled
# foot frame (u_z > 0). Extreme poses (knee 1.8 with ankle pitch 0.58) have u_z < 0 and land on
# the other branch; walking stays far from them (knee <= 1.2 at com_height 0.50).
