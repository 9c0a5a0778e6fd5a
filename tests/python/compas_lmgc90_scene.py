"""Runs one rigid-block scene in LMGC90 (the compas_lmgc90 wheel: LMGC90's Fortran core with
RBDY3 + POLYR, IQS_CLB, driven dofs and gravity) and writes what grainkit's cross-check
(tests/lmgc90_compas.rs) compares: each body's final centre and every contact point's bodies,
normal force, gap and status.

Usage: python3 compas_lmgc90_scene.py scene.json result.json
scene.json: {"dt", "theta", "steps", "friction", "alert", "density",
             "blocks": [{"vertices": [[x,y,z],...], "faces": [[i,j,k],...], "support": bool,
                         "force": [fx, fy, fz] or absent (other dofs then held at rest)}],
             "detection": "sto" (the wrapper's, default) or "wti" (triangle intersection),
             "nlgs": {"tolerance", "relax", "check_every", "checks"} (optional: NLGS settings
                     instead of the wrapper's own, see set_nlgs),
             "profile": true (optional: per-step seconds, contacts and NLGS sweeps)}

compas_lmgc90 0.1.11 always detects with PRPRx's "STO" method, which finds a face resting on
a face but no vertex or edge on a face (a cube turned by 0.3 rad falls through the floor).
"wti" switches the wrapper to PRPRx's triangle-intersection detection (LMGC90's
PRPRx_UseTrianglesIntersectionDetection) by setting the wrapper's detection method, a module
variable the wheel does not export: its address is found from an exported neighbour and checked
(it must read 7, STO, after the solver is made) before it is written.
"""
import ctypes
import glob
import json
import os
import sys
import time

import compas_lmgc90

from compas_lmgc90.solver import Solver


# compas_lmgc90 0.1.11's _lmgc90 module: the wrapper's detection method (an int in .data) and
# an exported symbol of the same section, at these addresses in the file.
_METHOD_AT = 0x53B8BC
_ANCHOR = ("__prprx_MOD___vtab_prprx_T_box", 0x53EA00)
_STO, _WTI = 7, 6


def _detection_method():
    so = glob.glob(os.path.join(os.path.dirname(compas_lmgc90.__file__), "_lmgc90*.so"))[0]
    lib = ctypes.CDLL(so)
    base = ctypes.addressof(ctypes.c_char.in_dll(lib, _ANCHOR[0])) - _ANCHOR[1]
    return lib, ctypes.c_int.from_address(base + _METHOD_AT)


def use_triangle_intersection(max_points):
    lib, method = _detection_method()
    if method.value != _STO:
        sys.exit(f"compas_lmgc90's detection method reads {method.value}, not 7 (STO): "
                 "not the 0.1.11 layout this script knows")
    n = ctypes.c_int(max_points)
    lib.__prprx_MOD_set_max_nb_pt_select_prprx(ctypes.byref(n))
    method.value = _WTI


# The wrapper's NLGS settings, read by every compute_one_step (passed to LMGC90's
# set_nlgs_parameter and its iteration loop): tolerance and relaxation (doubles, stored from
# single-precision literals: 1.666e-4 and 0.1 in 0.1.11) with the norm 'QM/16', and a check
# of convergence after every 50 sweeps, at most 500 checks.
_NLGS_AT = {"tolerance": 0x53B850, "relax": 0x53B860, "checks": 0x53B8A0, "check_every": 0x53B8A4}
_NLGS_SHIPPED = {"tolerance": 1.666e-4, "relax": 0.1, "checks": 500, "check_every": 50}


def set_nlgs(settings):
    """Replaces the wrapper's NLGS settings by `settings` (any of _NLGS_AT's keys), after
    checking that the addresses hold the shipped values."""
    _, method = _detection_method()
    base = ctypes.addressof(method) - _METHOD_AT
    cells = {
        "tolerance": ctypes.c_double.from_address(base + _NLGS_AT["tolerance"]),
        "relax": ctypes.c_double.from_address(base + _NLGS_AT["relax"]),
        "checks": ctypes.c_int.from_address(base + _NLGS_AT["checks"]),
        "check_every": ctypes.c_int.from_address(base + _NLGS_AT["check_every"]),
    }
    for k, cell in cells.items():
        if abs(cell.value - _NLGS_SHIPPED[k]) > 1e-6 * _NLGS_SHIPPED[k]:
            sys.exit(f"compas_lmgc90's NLGS {k} reads {cell.value}, not {_NLGS_SHIPPED[k]}: "
                     "not the 0.1.11 layout this script knows")
    for k, v in settings.items():
        cells[k].value = v


def _sweep_counter():
    """The NLGS sweep counter of benches/lmgc90_nlgs_count.c when python runs with it
    preloaded (GK_NLGS_COUNTER names it), bound to this wheel's solve_nlgs; else None."""
    path = os.environ.get("GK_NLGS_COUNTER")
    if not path:
        return None
    counter = ctypes.CDLL(path)
    so = glob.glob(os.path.join(os.path.dirname(compas_lmgc90.__file__), "_lmgc90*.so"))[0]
    if counter.gk_nlgs_bind(so.encode()) != 0:
        sys.exit(f"{path} could not find LMGC90's solve_nlgs in {so}")
    return ctypes.c_long.in_dll(counter, "gk_nlgs_sweeps")


def main(scene_path, out_path):
    with open(scene_path) as f:
        scene = json.load(f)
    s = Solver(dt=scene["dt"], theta=scene["theta"], density=scene["density"])
    blocks = scene["blocks"]
    s.geometry_from_v_f([{"vertices": b["vertices"], "faces": b["faces"]} for b in blocks])
    # Supports: every dof held at zero velocity (what set_supports does).
    for i, b in enumerate(blocks):
        if b.get("support"):
            for c in ("Vx", "Vy", "Vz", "Rx", "Ry", "Rz"):
                s.apply_velocity(i, c, 0.0)
        elif "force" in b:
            # A plate pushed along z: held in x, y and the rotations, the force on z.
            for c in ("Vx", "Vy", "Rx", "Ry", "Rz"):
                s.apply_velocity(i, c, 0.0)
            s.apply_force(i, "Fz", float(b["force"][2]))
    s.contact_law("IQS_CLB", scene["friction"], alert=scene["alert"])
    s.preprocess()
    if scene.get("detection", "sto") == "wti":
        use_triangle_intersection(int(scene.get("max_points", 8)))
    if "nlgs" in scene:
        set_nlgs(scene["nlgs"])
    profile = {}
    if scene.get("profile"):
        # LMGC90's own step alone, without the wrapper's Python mesh updates.
        sweeps = _sweep_counter()
        profile = {"step_seconds": [], "contacts": [], "sweeps": []}
        start = time.perf_counter()
        for _ in range(scene["steps"]):
            t0 = time.perf_counter()
            before = sweeps.value if sweeps is not None else 0
            s.last_result = s.lmgc90.compute_one_step()
            profile["step_seconds"].append(time.perf_counter() - t0)
            profile["contacts"].append(len(s.last_result.interaction_coords))
            if sweeps is not None:
                profile["sweeps"].append(sweeps.value - before)
        seconds = time.perf_counter() - start
    else:
        start = time.perf_counter()
        s.run(nb_steps=scene["steps"])
        seconds = time.perf_counter() - start
    r = s.last_result
    out = {
        "seconds": seconds,
        "profile": profile,
        "centres": [list(map(float, c)) for c in r.bodies],
        "contacts": [
            {
                "bodies": [int(x) for x in r.interaction_bodies[k]],
                "rn": float(r.interaction_rloc[k][1]),
                "gap": float(r.interaction_gap[k]),
                "status": str(r.interaction_status[k]),
            }
            for k in range(len(r.interaction_coords))
        ],
    }
    with open(out_path, "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
