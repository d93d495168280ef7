#!/usr/bin/env python3
"""Writes the design files of the MachUpX reference cases, tests/data/machupx/<case>/design.json,
from scenarios/baseline-design.json (and scenarios/optimized-design.json). Geometries chosen to
span the optimizer's space (src/tools/optimizer.rs VARIABLES): straight, tapered and twisted,
swept, cranked, two-section swept, flat with a tall fin, high aspect ratio, the baseline and
the baseline with its tail lowered 0.15 ft out of the wing's wake plane (the diagnostic of
issue 22). Usage: python tools/machupx/cases.py [repo root]."""
import copy
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "."
with open(os.path.join(root, "scenarios/baseline-design.json")) as fh:
    base = json.load(fh)


def sec(span, c0, c1, sweep=0.0, dih=0.0, t0=0.0, t1=0.0, foil="NACA 2412"):
    return {"span[ft]": span, "root_chord[ft]": c0, "tip_chord[ft]": c1, "sweep[deg]": sweep,
            "dihedral[deg]": dih, "root_twist[deg]": t0, "tip_twist[deg]": t1, "airfoil": foil}


def glider(name, wing, tail, fin, mount=4.0, tail_x=-2.4, tail_mount=1.0, fin_x=-2.9, tail_z=0.0):
    d = copy.deepcopy(base)
    d["name"] = name
    w, h, v = d["surfaces"]
    w["sections"] = wing
    w["mounting_angle[deg]"] = mount
    h["sections"] = [tail]
    h["root_quarter_chord[ft]"] = [tail_x, 0.0, tail_z]
    h["mounting_angle[deg]"] = tail_mount
    v["sections"] = [fin]
    v["root_quarter_chord[ft]"] = [fin_x, 0.0, tail_z]
    d["tube"]["aft_end_x[ft]"] = min(tail_x, fin_x)
    d["ballast"]["aft_face_x[ft]"] = 0.9
    return d


t0012 = "NACA 0012"
tail = sec(1.0, 0.6, 0.42, foil=t0012)
fin = sec(0.9, 0.6, 0.42, dih=90.0, foil=t0012)
cases = {}
cases["baseline"] = copy.deepcopy(base)
low = copy.deepcopy(base)
low["name"] = "baseline, tail lowered 0.15 ft"
for s in low["surfaces"][1:]:
    s["root_quarter_chord[ft]"][2] += 0.15
cases["baseline-tail-lowered"] = low
cases["tapered-twisted"] = glider("tapered twisted", [sec(4.5, 1.0, 0.5, dih=5.0, t1=-3.0)],
                                  tail, fin)
cases["swept"] = glider("swept 15 deg", [sec(4.0, 0.8, 0.5, sweep=15.0, dih=3.0)], tail, fin,
                        tail_x=-2.8, fin_x=-3.2)
cases["cranked"] = glider("cranked", [sec(2.0, 0.9, 0.9, dih=5.0),
                                      sec(2.5, 0.9, 0.45, sweep=15.0, dih=10.0, t1=-2.0)],
                          tail, fin)
cases["two-section-swept"] = glider(
    "two-section swept", [sec(2.4, 0.8, 0.64, sweep=5.0, dih=8.0, t1=-1.0),
                          sec(2.1, 0.64, 0.32, sweep=18.0, dih=20.0, t0=-1.0, t1=-4.0)],
    sec(1.0, 0.5, 0.35, foil=t0012), sec(0.9, 0.6, 0.36, dih=90.0, foil=t0012),
    tail_x=-3.0, fin_x=-3.3)
cases["flat-tall-fin"] = glider("flat, tall fin", [sec(4.5, 0.75, 0.75)], tail,
                                sec(1.5, 0.7, 0.5, dih=90.0, foil=t0012))
cases["high-aspect"] = glider("high aspect ratio", [sec(6.0, 0.6, 0.45, dih=4.0, t1=-1.5)],
                              sec(1.2, 0.5, 0.35, foil=t0012), fin, tail_x=-2.8, fin_x=-3.2)
# Held out when checked (designed after the lifting line's model was chosen, by a second
# person who had not seen the tuning; README "The lifting line", item 4): then committed.
cases["dihedral1-tail-up"] = glider("dihedral 1 deg, tail and fin up 0.12 ft, fin at x -3.1",
                                    [sec(4.5, 0.75, 0.75, dih=1.0)], tail,
                                    sec(1.5, 0.7, 0.5, dih=90.0, foil=t0012), fin_x=-3.1,
                                    tail_z=-0.12)
cases["cranked-dihedral"] = glider("cranked dihedral", [sec(2.0, 0.8, 0.8),
                                   sec(3.0, 0.8, 0.45, sweep=20.0, dih=5.0, t1=-2.0)],
                                   tail, fin, tail_x=-3.0, fin_x=-3.4)
cases["high-aspect-swept-lite"] = glider("high aspect swept lite",
                                         [sec(6.0, 0.45, 0.3, sweep=10.0, dih=2.0)],
                                         sec(1.2, 0.5, 0.35, foil=t0012), fin, tail_x=-3.2,
                                         fin_x=-3.5)
cases["forward-swept-inner"] = glider("forward-swept inner",
                                      [sec(1.5, 0.9, 0.6, sweep=-5.0, dih=3.0),
                                       sec(3.0, 0.6, 0.35, sweep=15.0, dih=3.0)],
                                      tail, fin, tail_x=-2.8, fin_x=-3.2)
aft = copy.deepcopy(base)
aft["name"] = "baseline, tail dihedral 10 deg, fin 0.3 ft aft"
aft["surfaces"][1]["sections"][0]["dihedral[deg]"] = 10.0
aft["surfaces"][2]["root_quarter_chord[ft]"][0] -= 0.3
aft["tube"]["aft_end_x[ft]"] = aft["surfaces"][2]["root_quarter_chord[ft]"][0]
cases["tail-dihedral-aft-fin"] = aft
# Three of them with the tail and fin 0.12 ft up, out of the wing's wake plane, where MachUpX
# converges on every term (in it, it does not on most lateral and rate terms).
for name, fin_x in [("cranked-dihedral", -3.65), ("forward-swept-inner", -3.45),
                    ("high-aspect-swept-lite", -3.75)]:
    up = copy.deepcopy(cases[name])
    up["name"] = f"{up['name']}, tail and fin up 0.12 ft, fin at x {fin_x}"
    up["surfaces"][1]["root_quarter_chord[ft]"][2] = -0.12
    up["surfaces"][2]["root_quarter_chord[ft]"] = [fin_x, 0.0, -0.12]
    up["tube"]["aft_end_x[ft]"] = fin_x
    cases[name + "-tail-up"] = up
opt_path = os.path.join(root, "scenarios/optimized-design.json")
if os.path.exists(opt_path):
    with open(opt_path) as fh:
        cases["optimized"] = json.load(fh)
for name, d in cases.items():
    out = os.path.join(root, "tests/data/machupx", name)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "design.json"), "w") as fh:
        json.dump(d, fh, indent=1)
        fh.write("\n")
    print(out)
