
# The compression (Ouhbi et al., "3D particle shape modelling and optimization through proper
# orthogonal decomposition", Granular Matter 2017, section 4): the upper plate, pushed down by
# F0, compresses the grains in a cell periodic in x and y, without gravity, until the kinetic
# energy ratio K = Ec/(sigma D^3) (Ec per grain, translation and rotation) is below K_MAX and
# both plates carry F0 to F_TOL, averaged over WINDOW seconds.
#
# Units, as LMGC90 gives them: RBDY3_GetBodyVector('Reac_') and getInteractions()' 'rl' are
# forces (the step's impulses over the time step), so a contact carries force when its
# largest point's normal component 'rl'[1] exceeds THRESHOLD * F0 (grainkit's 1e-9 * F0 * dt
# on impulses): at the last step, and under 'window' averaged over the equilibrium window.
# A pressed bottom plate has Reac_z < 0 and the upper one Reac_z > 0.
import argparse
import json
import math
import os
import time

parser = argparse.ArgumentParser(
    description="Compress the DATBOX beside this script in LMGC90 to equilibrium and write "
    "lmgc90_result.json (the keys of grainkit dem compress --json) and "
    "lmgc90_timeseries.csv.")
parser.add_argument('--threads', type=int, default=None,
                    help='OpenMP threads of LMGC90 (sets OMP_NUM_THREADS; default: as set)')
parser.add_argument('--max-time', type=float, default=MAX_TIME,
                    help='give up after this simulated time (s; default %(default)s)')
parser.add_argument('--csv-every', type=int, default=10,
                    help='a time-series row every N steps (default %(default)s)')
parser.add_argument('--quiet', action='store_true', help='no progress lines')
args = parser.parse_args()
if args.threads is not None:
    if args.threads < 1:
        parser.error('--threads must be at least 1')
    # Read by the OpenMP runtime when LMGC90's library loads, so set before the import.
    os.environ['OMP_NUM_THREADS'] = str(args.threads)

import numpy as np
from pylmgc90 import chipy

os.chdir(os.path.dirname(os.path.abspath(__file__)))
chipy.Initialize()
chipy.checkDirectories()
chipy.utilities_DisableLogMes()
chipy.SetDimension(3, 0)
chipy.TimeEvolution_SetTimeStep(DT)
chipy.Integrator_InitTheta(THETA)
chipy.SetPeriodicCondition(xperiod=LX, yperiod=LY)
chipy.PRPRx_UseCpCundallDetection(300)
chipy.PRPRx_SetCundallNeighbor(CUNDALL_NEIGHBOR)
# PRPRx sizes its contact array as this factor times the rough pairs (LMGC90's default 4
# overflows once grains rest face to face); the largest vertex count of a grain bounds the
# points of a pair's face-to-face contact.
chipy.PRPRx_LowSizeArrayPolyr(SIZE_FACTOR)
chipy.ReadDatbox(deformable=False)
chipy.ComputeMass()

sigma = F0 / (LX * LY)
masses = np.array([chipy.RBDY3_GetMass(i) for i in range(1, GRAINS + 1)])
inertia = np.array([chipy.RBDY3_GetBodyInertia(i) for i in range(1, GRAINS + 1)])
volume = masses.sum() / RHO
PRPRX, PRPLX = chipy.PRPRx_ID, chipy.PRPLx_ID


def kinetic_ratio():
    """K = Ec / (sigma D^3), Ec per grain: translation and rotation (V____'s last three
    components are the angular velocity in the principal frame, where the inertia is
    diagonal)."""
    e = 0.0
    for i in range(GRAINS):
        v = chipy.RBDY3_GetBodyVector('V____', i + 1)
        e += 0.5 * masses[i] * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
        e += 0.5 * (inertia[i][0] * v[3] ** 2 + inertia[i][1] * v[4] ** 2
                    + inertia[i][2] * v[5] ** 2)
    return e / GRAINS / (sigma * D ** 3)


def height():
    top = chipy.RBDY3_GetBodyVector('Coor_', TOP)[2]
    bottom = chipy.RBDY3_GetBodyVector('Coor_', BOTTOM)[2]
    return top - bottom - PLATE_OFFSETS


def wall_forces():
    """The loads on the bottom and the upper plate (N, positive when pressed)."""
    return (-chipy.RBDY3_GetBodyVector('Reac_', BOTTOM)[2],
            chipy.RBDY3_GetBodyVector('Reac_', TOP)[2])


def interactions():
    """This step's contact points: their pair's key (interaction type, candidate and
    antagonist body) and normal force (what getInteractions(human=False) gives as 'inter',
    'icdbdy', 'ianbdy' and 'rl'[:, 1], read without building its record array)."""
    keys, forces = [], []
    for inter in (PRPRX, PRPLX):
        if chipy.inter_handler_3D_getNb(inter) == 0:
            continue
        idata = chipy.inter_handler_3D_getAllIdata(inter)
        rdata = chipy.inter_handler_3D_getAll(inter)
        keys.append((np.int64(inter) << 42) | (idata[:, 2].astype(np.int64) << 21)
                    | idata[:, 3].astype(np.int64))
        forces.append(np.array(rdata[:, 13]))
    if not keys:
        return np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(keys), np.concatenate(forces)


def statistics(steps):
    """rho, z1-z3 over the non-rattlers (a contact's class: its detected points, 1, 2 or
    >= 3), the same by force-carrying points, x0 (grains carrying no force), the grains with
    fewer than two force-carrying contacts (plates included) and P(Z) over force-carrying
    grain neighbours, as grainkit's packing statistics define them, over `steps`, the
    interactions of one or more steps: a pair carries force when its largest point's normal
    force averaged over them exceeds THRESHOLD * F0, and its points are the most it had in
    one step.

    Averaged over the equilibrium window because LMGC90's resting contacts chatter: a
    contact whose gap is slightly open at the start of a step carries nothing in that step
    and the whole load in a later one, so that on one step most grains of a packing that
    carries F0 on average can hold no force."""
    total, points, loaded = {}, {}, {}
    for key, rn in steps:
        pairs, inverse, count = np.unique(key, return_inverse=True, return_counts=True)
        force = np.zeros(len(pairs))
        np.maximum.at(force, inverse, rn)
        over = np.bincount(inverse, weights=(rn > THRESHOLD * F0), minlength=len(pairs))
        for k, c, f, o in zip(pairs.tolist(), count.tolist(), force.tolist(), over.tolist()):
            total[k] = total.get(k, 0.0) + f
            points[k] = max(points.get(k, 0), c)
            loaded[k] = max(loaded.get(k, 0), int(o))
    contacts = [0] * (GRAINS + 1)
    neighbours = [set() for _ in range(GRAINS + 1)]
    detected, loaded_points = [0, 0, 0], [0, 0, 0]
    for k, f in total.items():
        if f / max(len(steps), 1) <= THRESHOLD * F0:
            continue
        inter, a, b = k >> 42, (k >> 21) & ((1 << 21) - 1), k & ((1 << 21) - 1)
        for x in (a, b):
            if x <= GRAINS:
                contacts[x] += 1
        if inter == PRPRX and a <= GRAINS and b <= GRAINS:
            neighbours[a].add(b)
            neighbours[b].add(a)
            detected[min(points[k], 3) - 1] += 1
            loaded_points[min(max(loaded[k], 1), 3) - 1] += 1
    rattlers = sum(1 for i in range(1, GRAINS + 1) if contacts[i] == 0)
    below_two = sum(1 for i in range(1, GRAINS + 1) if contacts[i] < 2)
    active = max(GRAINS - rattlers, 1)
    z = [2.0 * c / active for c in detected]
    zmax = max(len(s) for s in neighbours[1:])
    connectivity = [0.0] * (zmax + 1)
    for s in neighbours[1:]:
        connectivity[len(s)] += 1.0 / GRAINS
    return {'solid_fraction': volume / (LX * LY * height()),
            'z1': z[0], 'z2': z[1], 'z3': z[2], 'z_lmgc90': z,
            'z_loaded': [2.0 * c / active for c in loaded_points],
            'rattler_fraction': rattlers / GRAINS,
            'rattler_fraction_below_two': below_two / GRAINS,
            'connectivity': connectivity}


def solve():
    """chipy.ExSolver's NLGS, step by step so that its iterations can be counted."""
    chipy.nlgs_3D_SetCheckType('Quad ', TOL, 1.0)
    chipy.nlgs_3D_ExPrep('Stored_Delassus_Loops         ')
    iterations = 0
    for _ in range(ITER_BLOCKS):
        chipy.nlgs_3D_ExIter(ITER_CHECK)
        iterations += ITER_CHECK
        if chipy.nlgs_3D_AfterIterCheck() == 0:
            break
    chipy.nlgs_3D_ExPost()
    return iterations


def points():
    return (chipy.inter_handler_3D_tgetNb(PRPRX) + chipy.inter_handler_3D_tgetNb(PRPLX))


window = max(1, math.ceil(WINDOW / DT - 1e-9))
forces, recent = [], []
rows = ['step,time,solid_fraction,z1,z2,z3,kinetic_ratio,bottom_force,top_force,height,'
        'points,nlgs_iterations']
step, t, equilibrium = 0, 0.0, False
total_points, total_iterations = 0, 0
mean = (0.0, 0.0)
clock = time.perf_counter()
while t < args.max_time - 0.5 * DT:
    chipy.IncrementStep()
    chipy.ComputeFext()
    chipy.ComputeBulk()
    chipy.ComputeFreeVelocity()
    chipy.SelectProxTactors()
    chipy.RecupRloc()
    iterations = solve()
    chipy.UpdateTactBehav()
    chipy.StockRloc()
    chipy.ComputeDof()
    chipy.UpdateStep()
    step, t = step + 1, t + DT
    n = points()
    total_points += n
    total_iterations += iterations
    forces = (forces + [wall_forces()])[-window:]
    recent = (recent + [interactions()])[-window:]
    k = kinetic_ratio()
    mean = (sum(f[0] for f in forces) / len(forces), sum(f[1] for f in forces) / len(forces))
    if step % max(args.csv_every, 1) == 0:
        s = statistics(recent[-1:])
        rows.append(f"{step},{t:.6f},{s['solid_fraction']:.6f},{s['z1']:.4f},{s['z2']:.4f},"
                    f"{s['z3']:.4f},{k:.6e},{forces[-1][0]:.4f},{forces[-1][1]:.4f},"
                    f"{height():.6f},{n},{iterations}")
    if not args.quiet and step % 500 == 0:
        print(f'step {step} t {t:.4f} K {k:.3e} bottom {mean[0]:.2f} top {mean[1]:.2f} N',
              flush=True)
    if (len(forces) == window and k < K_MAX and abs(mean[0] - F0) < F_TOL * F0
            and abs(mean[1] - F0) < F_TOL * F0):
        equilibrium = True
        break
wall = time.perf_counter() - clock

result = {'grains': GRAINS, 'equilibrium': equilibrium, 'time': t, 'steps': step}
# As `dem compress --json`: the last step's contacts, and under 'window' their loads averaged
# over the equilibrium window (LMGC90's resting contacts chatter: see statistics()).
result.update(statistics(recent[-1:]))
result['window'] = statistics(recent)
result.update({
    'wall_forces': list(mean), 'kinetic_ratio': kinetic_ratio(), 'mean_diameter': D,
    'force': F0, 'section': [LX, LY], 'dt': DT,
    'benchmark': {'wall_seconds': wall, 'seconds_per_step': wall / max(step, 1),
                  'contact_points_per_step': total_points / max(step, 1),
                  'nlgs_iterations_per_step': total_iterations / max(step, 1),
                  'threads': os.environ.get('OMP_NUM_THREADS')},
})
text = json.dumps(result, indent=1)
print(text)
for name, content in (('lmgc90_result.json', text + '\n'),
                      ('lmgc90_timeseries.csv', '\n'.join(rows) + '\n')):
    with open(name + '.tmp', 'w') as f:
        f.write(content)
    os.replace(name + '.tmp', name)
# LMGC90's own record of the final state (OUTBOX/DOF.LAST, OUTBOX/VlocRloc.LAST): what a
# restart reads, and a DOF.INI for `grainkit dem run` on the same configuration.
chipy.WriteLastDof()
chipy.WriteLastVlocRloc()
chipy.Finalize()
