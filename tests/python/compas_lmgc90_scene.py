"""Runs one rigid-block scene in LMGC90 (the compas_lmgc90 wheel: LMGC90's Fortran core with
RBDY3 + POLYR, IQS_CLB, driven dofs and gravity) and writes what grainkit's cross-check
(tests/lmgc90_compas.rs) compares: each body's final centre and every contact point's bodies,
normal force, gap and status.

Usage: python3 compas_lmgc90_scene.py scene.json result.json
scene.json: {"dt", "theta", "steps", "friction", "alert", "density",
             "blocks": [{"vertices": [[x,y,z],...], "faces": [[i,j,k],...], "support": bool,
                         "force": [fx, fy, fz] or absent (other dofs then held at rest)}]}
"""
import json
import sys

from compas_lmgc90.solver import Solver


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
    s.run(nb_steps=scene["steps"])
    r = s.last_result
    out = {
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
