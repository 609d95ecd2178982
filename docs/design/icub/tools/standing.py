"""Standing-pose figures (sagittal plane, hip above ankle, torso upright) for a COM height."""
import math
def pose(com, a, c, ankle_to_contact, com_above_hip, mass, below_knee_kg):
    d = com - com_above_hip - ankle_to_contact
    k = math.acos((d*d - a*a - c*c) / (2*a*c))
    hip = math.acos((a*a + d*d - c*c) / (2*a*d))
    ank = k - hip
    lever = a*c*math.sin(k)/d
    t1 = (mass - below_knee_kg) * 9.81 * lever
    return d, k, hip, ank, lever, t1
for name, a, c, s, h, m, bk, lims in [("COMAN", 0.2258, 0.201, 0.11, 0.0318, 32.054, 1.2, "knee 60 N m, ankle pitch +-1.222"),
                                      ("iCub", 0.2345, 0.2005, 0.0750, 0.0432, 33.062, 1.33, "knee 37 N m, ankle pitch +-0.611")]:
    print(f"{name}: thigh {a}, shank {c}, ankle->contact {s}, COM above hip centre {h}, straight-leg COM height {a+c+s+h:.4f}; limits {lims}")
    for com in ([0.44, 0.48, 0.50, 0.52, 0.55] if name == "COMAN" else [0.46, 0.48, 0.50, 0.51, 0.52, 0.53, 0.54]):
        d, k, hp, ak, lev, t = pose(com, a, c, s, h, m, bk)
        print(f"  com {com:.2f}: hip-ankle {d:.4f} ({d/(a+c):.1%}), knee {k:.3f}, hip pitch {hp:.3f}, ankle pitch {ak:.3f} rad, knee lever {lev:.4f} m, single-support knee torque {t:.1f} N m")
