import sys, xml.etree.ElementTree as ET
def load(p):
    r = ET.parse(p).getroot(); out = {}
    for l in r.findall("link"):
        i = l.find("inertial")
        if i is None: continue
        it = i.find("inertia"); out[l.get("name")] = (float(i.find("mass").get("value")), tuple(float(it.get(k)) for k in ("ixx","iyy","izz")))
    j = {x.get("name"): (x.find("dynamics").get("damping") if x.find("dynamics") is not None else None, x.find("limit").get("effort") if x.find("limit") is not None else None) for x in r.findall("joint") if x.get("type") != "fixed"}
    return out, j
a, ja = load(sys.argv[1]); b, jb = load(sys.argv[2])
for n in a:
    if n not in b: print("only A", n); continue
    if a[n] != b[n]: print(f"{n:14s} A m={a[n][0]} I={a[n][1]}  B m={b[n][0]} I={b[n][1]}")
for n in ja:
    if ja[n] != jb.get(n): print("joint", n, ja[n], jb.get(n))
