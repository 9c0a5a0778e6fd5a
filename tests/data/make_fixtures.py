#!/usr/bin/env python3
"""Reference files written by other tools, for grainkit's format and mass-property tests.

Run from this directory: python3 make_fixtures.py  (needs pymeshlab, trimesh, numpy).
Writes:
  meshlab_sphere_bin.ply   binary PLY saved by MeshLab (pymeshlab) with vertex normals,
                           colours and quality and face colours (extra properties to skip)
  meshlab_sphere_ascii.ply the same mesh saved as ASCII PLY by MeshLab
  trimesh_capsule.stl      binary STL saved by trimesh
  trimesh_box.stl          ASCII STL saved by trimesh
  reference.json           vertex/face counts, volume and area of each file as the writing
                           tool measures it after reading the file back (for the PLY files
                           also trimesh's, since MeshLab's area is single precision)
"""
import json

import numpy as np
import pymeshlab
import trimesh

ref = {}

ms = pymeshlab.MeshSet()
ms.create_sphere(radius=2.0, subdiv=3)
ms.compute_color_by_function_per_vertex()
ms.compute_color_by_function_per_face()
ms.compute_scalar_by_function_per_vertex(q="x*y")
ms.save_current_mesh("meshlab_sphere_bin.ply", binary=True, save_vertex_normal=True,
                     save_vertex_color=True, save_vertex_quality=True, save_face_color=True)
ms.save_current_mesh("meshlab_sphere_ascii.ply", binary=False, save_vertex_normal=True,
                     save_vertex_color=True, save_vertex_quality=True, save_face_color=True)
for name in ["meshlab_sphere_bin.ply", "meshlab_sphere_ascii.ply"]:
    m = pymeshlab.MeshSet()
    m.load_new_mesh(name)
    g = m.get_geometric_measures()
    cm = m.current_mesh()
    ref[name] = {
        "tool": "pymeshlab",
        "vertices": cm.vertex_number(),
        "faces": cm.face_number(),
        "volume": g["mesh_volume"],
        "area": g["surface_area"],
        "first_vertex": cm.vertex_matrix()[0].tolist(),
    }
    # MeshLab sums the surface area in single precision; trimesh gives the double value.
    t = trimesh.load(name, force="mesh", process=False)
    ref[name]["trimesh_volume"] = float(t.volume)
    ref[name]["trimesh_area"] = float(t.area)

cap = trimesh.creation.capsule(height=3.0, radius=1.0, count=[24, 24])
cap.export("trimesh_capsule.stl")  # binary
box = trimesh.creation.box(extents=[3.0, 2.0, 0.5])
box.export("trimesh_box.stl", file_type="stl_ascii")
for name in ["trimesh_capsule.stl", "trimesh_box.stl"]:
    m = trimesh.load(name, force="mesh")
    ref[name] = {
        "tool": "trimesh",
        "vertices": int(len(m.vertices)),
        "faces": int(len(m.faces)),
        "volume": float(m.volume),
        "area": float(m.area),
        "center_mass": m.center_mass.tolist(),
        "inertia": np.asarray(m.moment_inertia).tolist(),
    }

with open("reference.json", "w") as f:
    json.dump(ref, f, indent=1)
print(json.dumps(ref, indent=1))
