"""Writes tests/data/hausdorff_meshlab.json: pymeshlab's get_hausdorff_distance between
tests/data/loop_input.obj (A, 80 faces) and tests/data/loop_meshlab.obj (B, its Loop
subdivision), both ways, sampling every vertex of the sampled mesh (samplevert=True, no edge
or face samples, samplenum = its vertex count, maxdist = 100 % of the diagonal), so the
samples are exactly the vertices and the distances are exact point-to-surface distances.
Run: python3 tests/data/make_hausdorff_fixture.py (needs pymeshlab)."""
import json
import os

import pymeshlab

here = os.path.dirname(os.path.abspath(__file__))
ms = pymeshlab.MeshSet()
ms.load_new_mesh(os.path.join(here, "loop_input.obj"))
ms.load_new_mesh(os.path.join(here, "loop_meshlab.obj"))
out = {}
for name, s, t in [("a_to_b", 0, 1), ("b_to_a", 1, 0)]:
    n = ms.mesh(s).vertex_number()
    r = ms.get_hausdorff_distance(
        sampledmesh=s,
        targetmesh=t,
        samplevert=True,
        sampleedge=False,
        sampleface=False,
        samplenum=n,
        maxdist=pymeshlab.PercentageValue(100.0),
    )
    out[name] = {k: float(v) for k, v in r.items()}
with open(os.path.join(here, "hausdorff_meshlab.json"), "w") as f:
    json.dump(out, f, indent=1, sort_keys=True)
print(json.dumps(out, indent=1))
