"""Facts from an iCub URDF: joints, masses, frames at q=0, collisions (stdlib + numpy-free)."""
import math, sys, struct, xml.etree.ElementTree as ET, pathlib, json

def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy*cp, cy*sp*sr - sy*cr, cy*sp*cr + sy*sr],
            [sy*cp, sy*sp*sr + cy*cr, sy*sp*cr - cy*sr],
            [-sp, cp*sr, cp*cr]]
def mm(a, b): return [[sum(a[i][k]*b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def mv(a, v): return [sum(a[i][k]*v[k] for k in range(3)) for i in range(3)]
def T(xyz, r): return (r, xyz)
def compose(A, B): return (mm(A[0], B[0]), [a+b for a, b in zip(mv(A[0], B[1]), A[1])])
def vec(s, d="0 0 0"): return [float(x) for x in (s or d).split()]
def origin(e):
    o = e.find("origin")
    if o is None: return ([[1,0,0],[0,1,0],[0,0,1]], [0,0,0])
    return (rpy(*vec(o.get("rpy"))), vec(o.get("xyz")))

def stl_bounds(path):
    data = pathlib.Path(path).read_bytes()
    pts = []
    if data[:5] == b"solid" and b"facet" in data[:300]:
        for line in data.decode(errors="ignore").splitlines():
            line = line.strip()
            if line.startswith("vertex"): pts.append([float(x) for x in line.split()[1:4]])
    else:
        n = struct.unpack("<I", data[80:84])[0]
        for i in range(n):
            off = 84 + i*50 + 12
            for k in range(3): pts.append(struct.unpack("<3f", data[off+12*k:off+12*k+12]))
    return pts, len(data)

def main(urdf, share):
    root = ET.parse(urdf).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    child_of = {j.find("child").get("link"): j for j in joints}
    kids = {}
    for j in joints: kids.setdefault(j.find("parent").get("link"), []).append(j)
    rootl = [n for n in links if n not in child_of]
    world = {rootl[0]: ([[1,0,0],[0,1,0],[0,0,1]], [0,0,0])}
    order = [rootl[0]]
    for n in order:
        for j in kids.get(n, []):
            c = j.find("child").get("link"); world[c] = compose(world[n], origin(j)); order.append(c)
    out = {"root": rootl, "n_links": len(links), "n_joints": len(joints)}
    types = {}
    for j in joints: types[j.get("type")] = types.get(j.get("type"), 0) + 1
    out["joint_types"] = types
    mass = 0.0; com = [0, 0, 0]; lm = {}
    for n, l in links.items():
        i = l.find("inertial")
        if i is None: continue
        m = float(i.find("mass").get("value")); mass += m; lm[n] = m
        c = compose(world[n], origin(i))[1]; com = [a + m*b for a, b in zip(com, c)]
        it = i.find("inertia")
    out["total_mass"] = mass; out["com_q0_root"] = [c/mass for c in com]
    out["masses"] = lm
    rj = []
    for j in joints:
        if j.get("type") == "fixed": continue
        lim = j.find("limit"); dyn = j.find("dynamics")
        R, p = world[j.find("child").get("link")]
        ax = vec(j.find("axis").get("xyz") if j.find("axis") is not None else "1 0 0")
        rj.append(dict(name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
                       child=j.find("child").get("link"), axis_local=[round(a, 6) for a in ax],
                       axis_root=[round(a, 4) for a in mv(R, ax)], pos_root=[round(a, 4) for a in p],
                       lower=float(lim.get("lower", 0)), upper=float(lim.get("upper", 0)),
                       effort=float(lim.get("effort")), velocity=float(lim.get("velocity")),
                       damping=float(dyn.get("damping", 0)) if dyn is not None else None,
                       friction=float(dyn.get("friction", 0)) if dyn is not None else None))
    out["moving_joints"] = rj
    frames = {}
    for n in ["root_link", "base_link", "chest", "torso_1", "r_hip_1", "r_upper_leg", "r_lower_leg", "r_ankle_1", "r_ankle_2", "r_foot", "r_sole",
              "l_hip_1", "l_sole", "l_foot", "head", "imu_frame", "root_link_imu_acc", "waist_imu_0", "r_foot_rear", "r_foot_front"]:
        if n in world:
            R, p = world[n]; frames[n] = dict(pos=[round(a, 5) for a in p], z_axis=[round(R[i][2], 3) for i in range(3)], x_axis=[round(R[i][0], 3) for i in range(3)])
    out["frames_q0_root"] = frames
    cols = {}
    for n, l in links.items():
        for c in l.findall("collision"):
            g = c.find("geometry")[0]
            W = compose(world[n], origin(c))
            e = dict(type=g.tag)
            if g.tag == "box":
                e["size"] = vec(g.get("size")); e["center_root"] = [round(a, 4) for a in W[1]]
                e["z_axis"] = [round(W[0][i][2], 3) for i in range(3)]
            elif g.tag == "mesh":
                fn = g.get("filename"); e["file"] = fn.split("/")[-1]; s = vec(g.get("scale"), "1 1 1")
                path = fn.replace("package://iCub", share)
                if path.endswith(".stl"):
                    pts, nb = stl_bounds(path); e["bytes"] = nb; e["tris"] = len(pts)//3
                    wp = [[a + b for a, b in zip(mv(W[0], [q[0]*s[0], q[1]*s[1], q[2]*s[2]]), W[1])] for q in pts]
                    e["aabb_root_min"] = [round(min(q[k] for q in wp), 4) for k in range(3)]
                    e["aabb_root_max"] = [round(max(q[k] for q in wp), 4) for k in range(3)]
            else:
                e["attrs"] = dict(g.attrib)
            cols.setdefault(n, []).append(e)
    out["collisions"] = cols
    return out

if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], sys.argv[2]), indent=1))
