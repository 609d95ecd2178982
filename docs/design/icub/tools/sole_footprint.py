"""Extent of the iCub sole mesh near its bottom face, in the r_sole frame (x forward, z up)."""
import sys, json
sys.path.insert(0, "tools")
from urdf_facts import stl_bounds, rpy, mv, compose, origin
import xml.etree.ElementTree as ET
share = sys.argv[2]
root = ET.parse(sys.argv[1]).getroot()
links = {l.get("name"): l for l in root.findall("link")}
joints = {j.find("child").get("link"): j for j in root.findall("joint")}
def chain(a):  # pose of link a in root
    p = ([[1,0,0],[0,1,0],[0,0,1]], [0,0,0]); path = []
    while a in joints: path.append(joints[a]); a = joints[a].find("parent").get("link")
    for j in reversed(path): p = compose(p, origin(j))
    return p
def inv(T):
    R, t = T; Rt = [[R[j][i] for j in range(3)] for i in range(3)]
    return (Rt, [-x for x in mv(Rt, t)])
for side in "rl":
    foot = links[f"{side}_foot"]
    col = foot.find("collision"); g = col.find("geometry")[0]
    sole_T = chain(f"{side}_sole"); W = compose(chain(f"{side}_foot"), origin(col))
    to_sole = compose(inv(sole_T), W)
    if g.tag == "mesh":
        pts, _ = stl_bounds(g.get("filename").replace("package://iCub", share)); s = [float(x) for x in g.get("scale").split()]
        ps = [[a+b for a, b in zip(mv(to_sole[0], [q[0]*s[0], q[1]*s[1], q[2]*s[2]]), to_sole[1])] for q in pts]
        zmin = min(p[2] for p in ps)
        for band in (0.0005, 0.002, 0.005):
            near = [p for p in ps if p[2] < zmin + band]
            print(side, f"band {band*1000:.1f} mm: n={len(near)} x [{min(p[0] for p in near):.4f}, {max(p[0] for p in near):.4f}] y [{min(p[1] for p in near):.4f}, {max(p[1] for p in near):.4f}]")
        print(side, "sole mesh in sole frame: zmin", round(zmin, 4), "x", round(min(p[0] for p in ps),4), round(max(p[0] for p in ps),4), "y", round(min(p[1] for p in ps),4), round(max(p[1] for p in ps),4), "zmax", round(max(p[2] for p in ps),4))
    else:
        print(side, g.tag, g.attrib, "centre in sole frame", [round(x, 4) for x in to_sole[1]])
    anc = chain(f"{side}_ankle_2"); a = compose(inv(sole_T), anc)[1]
    print(side, "ankle joint in sole frame", [round(x, 4) for x in a])
