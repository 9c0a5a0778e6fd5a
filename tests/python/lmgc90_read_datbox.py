"""Reads a DATBOX with LMGC90's own Fortran readers (the LMGC90 core inside the compas_lmgc90
wheel, called through ctypes in the order chipy's ReadDatbox calls them: bulk laws, contact
laws and see tables, bodies, body behaviours, DOF.INI, DRV_DOF.DAT, POLYR and PLANx
contactors, masses) and prints what LMGC90 made of it as JSON: the number of bodies and
POLYR contactors, each body's mass and average radius. A file LMGC90 cannot read stops the
process with LMGC90's own message and a non-zero exit status.

Usage: python3 lmgc90_read_datbox.py DIR   (DIR holds DATBOX/)
"""
import ctypes
import glob
import json
import os
import sys

import compas_lmgc90


def main(folder):
    so = glob.glob(os.path.join(os.path.dirname(compas_lmgc90.__file__), "_lmgc90*.so"))[0]
    lib = ctypes.CDLL(so, mode=ctypes.RTLD_GLOBAL)

    def call(name, *args, restype=None):
        fn = getattr(lib, name)
        fn.restype = restype
        return fn(*args)

    def ref(v):
        return ctypes.byref(ctypes.c_int(v))

    os.chdir(folder)  # LMGC90 opens DATBOX/*.DAT relative to the working directory
    # compas_lmgc90's initialise: resets every module, sets the dimension (3D), dt and theta.
    init = lib.lmgc90_initialize
    init.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_bool]
    init(1e-4, 0.5, False)
    call("__bulk_behaviour_MOD_read_in_bulk_behav")
    call("__tact_behaviour_MOD_open_tact_behav_ll")
    call("__tact_behaviour_MOD_open_see_ll")
    call("__tact_behaviour_MOD_read_xxx_tact_behav", ref(1))
    call("__tact_behaviour_MOD_close_tact_behav_ll")
    call("__tact_behaviour_MOD_close_see_ll")
    call("__rbdy3_MOD_read_in_bodies_rbdy3", ref(1), None)
    call("__rbdy3_MOD_read_behaviours_rbdy3")
    call("__rbdy3_MOD_read_in_dof_rbdy3", ref(0))
    call("__rbdy3_MOD_read_in_driven_dof_rbdy3", ref(1))
    call("__polyr_MOD_read_bodies_polyr")
    call("__planx_MOD_read_bodies_planx")
    call("__rbdy3_MOD_comp_mass_rbdy3")
    n = call("__rbdy3_MOD_get_nb_rbdy3", restype=ctypes.c_int)
    out = {
        "bodies": n,
        "polyr": call("__polyr_MOD_get_nb_polyr", None, restype=ctypes.c_int),
        "mass": [call("__rbdy3_MOD_get_mass", ref(k), restype=ctypes.c_double) for k in range(1, n + 1)],
        "avrd": [call("__rbdy3_MOD_get_avr_radius", ref(k), restype=ctypes.c_double) for k in range(1, n + 1)],
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
