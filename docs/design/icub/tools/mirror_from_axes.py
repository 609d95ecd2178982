"""Sagittal mirror of iCub's 23 walking joints derived from URDF axes (canonical frame),
and each joint's sign against COMAN's role axis."""
import sys, math
sys.path.insert(0, "tools")
from leg_model_check import J, fk, canon, mv, vec  # noqa (runs its check too)
roles = [("torso_roll", "WaistLat", (0.9397, 0, 0.342)), ("torso_pitch", "WaistSag", (0,1,0)), ("torso_yaw", "WaistYaw", (0,0,1))]
for s, S in (("r", "R"), ("l", "L")):
    roles += [(f"{s}_hip_pitch", f"{S}HipSag", (0,1,0)), (f"{s}_hip_roll", f"{S}HipLat", (1,0,0)), (f"{s}_hip_yaw", f"{S}HipYaw", (0,0,1)),
              (f"{s}_knee", f"{S}KneeSag", (0,1,0)), (f"{s}_ankle_roll", f"{S}AnkLat", (1,0,0)), (f"{s}_ankle_pitch", f"{S}AnkSag", (0,1,0))]
for s, S in (("r", "R"), ("l", "L")):
    roles += [(f"{s}_shoulder_pitch", f"{S}ShSag", (0,1,0)), (f"{s}_shoulder_roll", f"{S}ShLat", (1,0,0)), (f"{s}_shoulder_yaw", f"{S}ShYaw", (0,0,1)), (f"{s}_elbow", f"{S}Elbj", (0,1,0))]
def axis(name):
    j = J[name]; R = canon(fk(j.find("child").get("link"), {}))[0]; return mv(R, vec(j.find("axis").get("xyz")))
def partner(n):
    return "l_" + n[2:] if n.startswith("r_") else "r_" + n[2:] if n.startswith("l_") else n
print(f"{'URDF joint':18s} {'COMAN role':9s} {'axis (canonical)':26s} role sign  mirror source, sign  limits (URDF) -> role")
for n, role, e in roles:
    a = axis(n); p = partner(n); ap = axis(p); ma = (a[0], -a[1], a[2])
    d = sum(x*y for x, y in zip(ap, ma)); sign = -d
    rs = sum(x*y for x, y in zip(a, e)) / math.sqrt(sum(x*x for x in e))
    lim = J[n].find("limit"); lo, hi = float(lim.get("lower")), float(lim.get("upper")); r = round(rs)
    rl = sorted([r*lo, r*hi])
    print(f"{n:18s} {role:9s} {str([round(x, 3) for x in a]):26s} {rs:+.3f}     {p:18s} {sign:+.3f}  [{lo:+.3f}, {hi:+.3f}] -> [{rl[0]:+.3f}, {rl[1]:+.3f}]")
