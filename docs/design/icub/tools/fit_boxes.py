"""A box per iCub link from its collision mesh: the mesh's axis-aligned bounds in the link
frame (after the mesh's scale and the collision origin). Prints TOML-ready rows."""
import sys, xml.etree.ElementTree as ET
sys.path.insert(0, "tools")
from urdf_facts import stl_bounds, mv, compose, origin, vec
root = ET.parse(sys.argv[1]).getroot(); share = sys.argv[2]
for l in root.findall("link"):
    for c in l.findall("collision"):
        g = c.find("geometry")[0]
        if g.tag != "mesh": continue
        pts, _ = stl_bounds(g.get("filename").replace("package://iCub", share)); s = vec(g.get("scale"), "1 1 1")
        T = origin(c)
        ps = [[a + b for a, b in zip(mv(T[0], [q[0]*s[0], q[1]*s[1], q[2]*s[2]]), T[1])] for q in pts]
        lo = [min(p[k] for p in ps) for k in range(3)]; hi = [max(p[k] for p in ps) for k in range(3)]
        size = [round(h - a, 4) for a, h in zip(lo, hi)]; centre = [round((h + a) / 2, 4) for a, h in zip(lo, hi)]
        print(f'{{ link = "{l.get("name")}", box = {size}, xyz = {centre} }},')
