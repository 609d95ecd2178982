"""A probe copy of an iCub URDF for cpgwalk's loader (kept under /work/notes only, never in
the repository): mesh collisions -> link-frame AABB boxes, the feet -> one sole box each,
neck and wrists locked, zero axes on fixed joints dropped. Also writes a standing pose."""
import math, sys, xml.etree.ElementTree as ET
sys.path.insert(0, "tools")
from urdf_facts import stl_bounds, mv, mm, compose, origin, vec
src, share, out_urdf, out_pose, com_h = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
tree = ET.parse(src); root = tree.getroot()
LOCK = ["neck_pitch", "neck_roll", "neck_yaw"] + [f"{s}_wrist_{j}" for s in "rl" for j in ("prosup", "pitch", "yaw")]
joints = {j.get("name"): j for j in root.findall("joint")}
for n in LOCK:
    joints[n].set("type", "fixed")
    for t in ("limit", "axis"):
        e = joints[n].find(t)
        if e is not None: joints[n].remove(e)
for j in root.findall("joint"):
    a = j.find("axis")
    if a is not None and j.get("type") == "fixed": j.remove(a)
def inv(T):
    R, t = T; Rt = [[R[k][i] for k in range(3)] for i in range(3)]; return (Rt, [-x for x in mv(Rt, t)])
def box_collision(size, xyz):
    c = ET.Element("collision"); o = ET.SubElement(c, "origin", xyz=" ".join(f"{v:.5f}" for v in xyz), rpy="0 0 0")
    g = ET.SubElement(c, "geometry"); ET.SubElement(g, "box", size=" ".join(f"{v:.5f}" for v in size)); return c
for l in root.findall("link"):
    name = l.get("name")
    for c in list(l.findall("collision")):
        g = c.find("geometry")[0]; l.remove(c)
        if name in ("r_foot", "l_foot"): continue
        if g.tag != "mesh": continue
        pts, _ = stl_bounds(g.get("filename").replace("package://iCub", share)); s = vec(g.get("scale"), "1 1 1"); T = origin(c)
        ps = [[a + b for a, b in zip(mv(T[0], [q[0]*s[0], q[1]*s[1], q[2]*s[2]]), T[1])] for q in pts]
        lo = [min(p[k] for p in ps) for k in range(3)]; hi = [max(p[k] for p in ps) for k in range(3)]
        l.append(box_collision([h - a for a, h in zip(lo, hi)], [(h + a) / 2 for a, h in zip(lo, hi)]))
    if name in ("r_foot", "l_foot"):
        side = name[0]; sole = origin(joints[f"{side}_sole_fixed_joint"])   # sole frame in foot frame
        y = -0.004 if side == "r" else 0.004                                   # 4 mm outward
        centre = [a + b for a, b in zip(mv(sole[0], [0.0315, y, -0.0105 + 0.01]), sole[1])]
        l.append(box_collision([0.195, 0.095, 0.02], centre))                   # foot axes = sole axes up to a half turn about x
tree.write(out_urdf)
# Standing pose (role angles -> URDF through the axis signs of mirror_from_axes.py)
a, c, s, h = 0.23453, 0.2005, 0.075, 0.0432
d = com_h - h - s
k = math.acos((d*d - a*a - c*c) / (2*a*c)); hp = math.acos((a*a + d*d - c*c) / (2*a*d)); ap = k - hp
role = {"hip_pitch": -hp, "knee": k, "ankle_pitch": -ap}  # COMAN convention: hip flexion negative, knee positive, ankle negative
sign = {"hip_pitch": -1, "knee": -1, "ankle_pitch": 1}
with open(out_pose, "w") as f:
    for side in "rl":
        for r in role: f.write(f"{side}_{r} {sign[r]*role[r]:.6f}\n")
    f.write("r_shoulder_roll 0.15\nl_shoulder_roll 0.15\nr_elbow 0.4\nl_elbow 0.4\n")
print(f"com {com_h}: hip-ankle {d:.4f}, knee {k:.4f}, hip {hp:.4f}, ankle {ap:.4f}; root height {d + s + 0.11991 + 0.001:.4f}")
