#!/usr/bin/env python3
"""MachUpX reference numbers for glidersim's lifting-line tests (tests/machupx_reference.rs).

Runs outside CI, with MachUpX 2.7.2 installed from a fetched copy of usuaero/MachUpX
(tag v2.7.2, commit 21e75d8f069ec330a7c26e4b4aecac327de63e02) and usuaero/AirfoilDatabase
(1.4.3, commit 8362d34), e.g.

    python -m venv venv && . venv/bin/activate
    pip install "numpy<2" scipy matplotlib numpy-stl pytest
    pip install --no-deps ./AirfoilDatabase ./MachUpX
    python tools/machupx/reference.py --shared-joints tests/data/machupx

Every case directory <dir>/<case>/ holds airplane.json and scene.json as written by
`glidersim design <design> --export-machupx <dir>/<case>` (or the ignored test
`write_machupx_exports`). For each case this computes, with MachUpX's default model (Reid and
Hunsaker's jointed legs and blended effective lifting line, swept sections, in-plane velocity,
free trailing legs with rotation), the derivative set defined below at grids of 1, 2 and 4
times the exported elements per segment (x8 takes too long in MachUpX here), and writes <case>/reference.json.

Definitions (the same in the Rust test, from body-axis forces and moments about the CG):
  velocity (u, v, w) = V (cos a cos b, sin b, sin a cos b); rates p = pbar 2V/b,
  q = qbar 2V/c, r = rbar 2V/b; e_D = -(u, v, w)/V, e_L = (sin a, 0, -cos a),
  e_S = (-cos a sin b, cos b, -sin a sin b); CL = F.e_L/(qS), CD = F.e_D/(qS),
  CS = F.e_S/(qS), Cl = Mx/(qSb), Cm = My/(qSc), Cn = Mz/(qSb).
  Central differences about alpha = beta = 0: 0.5 deg in alpha and beta, 0.005 in the rates.
  Polar: the quadratic CD(CL) through alpha = -5, 0, 5 deg. Trim alpha = -Cm0/Cm_alpha.
  The airfoils' CL_max is lifted to 1e6: MachUpX saturates linear airfoils at CL_max,
  glidersim's lifting line does not (its stall is the course model's blend).
"""
import copy
import json
import math
import os
import subprocess
import sys

import numpy as np
import machupX as mx
from machupX.exceptions import SolverNotConvergedError

MACHUPX_COMMIT = "21e75d8f069ec330a7c26e4b4aecac327de63e02"
ANGLE = math.radians(0.5)
RATE = 0.005
FACTORS = [1, 2, 4]


def coefficients(scene, name, airplane, V, rho, a, b, rates):
    S = airplane["reference"]["area"]
    c = airplane["reference"]["longitudinal_length"]
    span = airplane["reference"]["lateral_length"]
    u = V * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    omega = [rates[0] * 2 * V / span, rates[1] * 2 * V / c, rates[2] * 2 * V / span]
    scene.set_aircraft_state(state={"velocity": list(u), "angular_rates": omega})
    try:
        fm = scene.solve_forces(dimensional=True, non_dimensional=False, body_frame=True,
                                wind_frame=False, verbose=False)[name]["total"]
    except SolverNotConvergedError:
        # MachUpX's Newton fails where a trailing leg passes (nearly) through a control point
        # of another surface; the derivatives that need this state are reported as null.
        nan = float("nan")
        return {k: nan for k in ("CL", "CD", "CS", "Cl", "Cm", "Cn")}
    F = np.array([fm["Fx"], fm["Fy"], fm["Fz"]])
    M = np.array([fm["Mx"], fm["My"], fm["Mz"]])
    qS = 0.5 * rho * V * V * S
    e_d = -u / V
    e_l = np.array([math.sin(a), 0.0, -math.cos(a)])
    e_s = np.array([-math.cos(a) * math.sin(b), math.cos(b), -math.sin(a) * math.sin(b)])
    return {"CL": F @ e_l / qS, "CD": F @ e_d / qS, "CS": F @ e_s / qS,
            "Cl": M[0] / (qS * span), "Cm": M[1] / (qS * c), "Cn": M[2] / (qS * span)}


def derivative_set(scene, name, airplane, V, rho):
    f = lambda a=0.0, b=0.0, r=(0.0, 0.0, 0.0): coefficients(scene, name, airplane, V, rho, a, b, r)
    d = lambda p, m, k, h: (p[k] - m[k]) / (2 * h)
    base = f()
    ap, am = f(a=ANGLE), f(a=-ANGLE)
    bp, bm = f(b=ANGLE), f(b=-ANGLE)
    pp, pm = f(r=(RATE, 0, 0)), f(r=(-RATE, 0, 0))
    qp, qm = f(r=(0, RATE, 0)), f(r=(0, -RATE, 0))
    rp, rm = f(r=(0, 0, RATE)), f(r=(0, 0, -RATE))
    polar = [f(a=math.radians(x)) for x in (-5.0, 0.0, 5.0)]
    if all(math.isfinite(p["CD"]) for p in polar):
        cd_fit = np.polyfit([p["CL"] for p in polar], [p["CD"] for p in polar], 2)
    else:
        cd_fit = [float("nan")] * 3
    out = {
        "CL0": base["CL"], "CD0": base["CD"], "Cm0": base["Cm"],
        "CL_alpha": d(ap, am, "CL", ANGLE), "Cm_alpha": d(ap, am, "Cm", ANGLE),
        "CS_beta": d(bp, bm, "CS", ANGLE), "Cl_beta": d(bp, bm, "Cl", ANGLE),
        "Cn_beta": d(bp, bm, "Cn", ANGLE),
        "CS_pbar": d(pp, pm, "CS", RATE), "Cl_pbar": d(pp, pm, "Cl", RATE),
        "Cn_pbar": d(pp, pm, "Cn", RATE),
        "CL_qbar": d(qp, qm, "CL", RATE), "Cm_qbar": d(qp, qm, "Cm", RATE),
        "CS_rbar": d(rp, rm, "CS", RATE), "Cl_rbar": d(rp, rm, "Cl", RATE),
        "Cn_rbar": d(rp, rm, "Cn", RATE),
        "CD_L0": cd_fit[2], "CD_L": cd_fit[1], "CD_L2": cd_fit[0],
    }
    out["trim_alpha_deg"] = math.degrees(-out["Cm0"] / out["Cm_alpha"])
    return {k: (float(v) if math.isfinite(v) else None) for k, v in out.items()}


def share_joints(scene):
    """The one deviation from MachUpX's defaults (option --shared-joints, used for the committed
    numbers): where two horseshoes meet at a node (a section break, the root of a two-sided
    wing) MachUpX sheds their trailing chains from two joints a few thousandths of a foot apart
    (the swept chords of two segments differ; at the root, twist with dihedral leans the two
    halves' chords apart in y), an opposite pair whose strengths cancel but whose fields do not.
    A fin in the symmetry plane sits in the wing's and the tail's root pairs, and MachUpX's
    derivatives then jump with the grid (baseline with the tail lowered: Cm_alpha -1.33 / -1.19 /
    -2.80 at 20 / 40 / 80 elements per semispan). This gives both chains the mean joint, as
    glidersim does, for the joints other wings see (the effective, blended joints a wing's own
    control points see are MachUpX's), then redoes MachUpX's geometry pass."""
    for plane in scene._airplane_objects:
        n = plane.N
        own = np.zeros((n, n), dtype=bool)
        for ws in plane.wing_slices:
            own[ws, ws] = True
            idx = list(range(ws.start, ws.stop))
            for k in range(len(idx) - 1):
                a, b = idx[k], idx[k + 1]
                if np.linalg.norm(plane.P1[a] - plane.P0[b]) < 1e-12:
                    j = 0.5 * (plane.P1_joint[a] + plane.P0_joint[b])
                    plane.P1_joint[a] = j
                    plane.P0_joint[b] = j
        for i in range(n):
            plane.P0_joint_eff[i, ~own[i]] = plane.P0_joint[~own[i]]
            plane.P1_joint_eff[i, ~own[i]] = plane.P1_joint[~own[i]]
        plane.r_0_joint = plane.PC[:, np.newaxis, :] - plane.P0_joint_eff
        plane.r_1_joint = plane.PC[:, np.newaxis, :] - plane.P1_joint_eff
        plane.r_0_joint_mag = np.linalg.norm(plane.r_0_joint, axis=-1)
        plane.r_1_joint_mag = np.linalg.norm(plane.r_1_joint, axis=-1)
        plane.r_0_r_0_joint_mag = plane.r_0_mag * plane.r_0_joint_mag
        plane.r_1_r_1_joint_mag = plane.r_1_mag * plane.r_1_joint_mag
    scene._perform_geometry_and_atmos_calcs()


def run_case(case_dir, options, shared):
    with open(os.path.join(case_dir, "airplane.json")) as fh:
        airplane = json.load(fh)
    with open(os.path.join(case_dir, "scene.json")) as fh:
        scene_in = json.load(fh)
    name = next(iter(scene_in["scene"]["aircraft"]))
    state = scene_in["scene"]["aircraft"][name]["state"]
    V = float(np.linalg.norm(state["velocity"]))
    rho = scene_in["scene"]["atmosphere"]["rho"]
    for foil in airplane["airfoils"].values():
        foil["CL_max"] = 1e6
    grids = []
    for factor in FACTORS:
        plane = copy.deepcopy(airplane)
        for w in plane["wings"].values():
            w["grid"] = dict(w["grid"], N=int(w["grid"]["N"]) * factor, **options)
        scene_dict = copy.deepcopy(scene_in)
        scene_dict["scene"]["aircraft"][name]["file"] = plane
        scene = mx.Scene(scene_dict)
        if shared:
            share_joints(scene)
        values = derivative_set(scene, name, plane, V, rho)
        n = {k: w["grid"]["N"] for k, w in plane["wings"].items()}
        grids.append({"factor": factor, "segment_elements": n, "values": values})
        print(case_dir, factor, json.dumps(values), flush=True)
    return grids


def main():
    args = sys.argv[1:]
    shared = "--shared-joints" in args
    args = [a for a in args if a != "--shared-joints"]
    root = args[0]
    cases = args[1:] or sorted(d for d in os.listdir(root)
                                   if os.path.isfile(os.path.join(root, d, "airplane.json")))
    for case in cases:
        case_dir = os.path.join(root, case)
        result = {
            "generator": "tools/machupx/reference.py",
            "machupx_version": mx.__version__ if hasattr(mx, "__version__") else "2.7.2",
            "machupx_commit": MACHUPX_COMMIT,
            "model": "MachUpX defaults (reid_corrections, joint_length 0.15, blending_distance 1, "
                     "use_swept_sections, use_in_plane, free trailing legs with rotation)"
                     + (", shared joints at the nodes other wings see" if shared else ""),
            "angle_step_deg": 0.5, "rate_step": RATE,
            "grids": run_case(case_dir, {}, shared),
        }
        with open(os.path.join(case_dir, "reference.json"), "w") as fh:
            json.dump(result, fh, indent=1)
            fh.write("\n")


if __name__ == "__main__":
    main()
