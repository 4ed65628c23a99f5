#!/usr/bin/env python3
"""Akantu's explicit lumped-mass solver on a gmsh mesh: the reference of
`tearpath bench solver` (same mesh, same material, bottom fixed, same initial
displacement field, same number of steps, one thread).

Prints `element_steps_per_s=<n>` (median of --reps) as its last line.
Material: E = 14.2 GPa, nu = 0.35, rho = 2400 kg/m^3, plane strain (as the Rust bench).
Initial field: u = a (y/H) (sin(pi x/W), cos(pi x/W)), a = 1e-4 H.
"""
import argparse
import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

try:
    import akantu as aka
    import numpy as np
except ImportError as e:  # reported by the shell script
    print(f"bench_akantu.py: cannot import akantu/numpy: {e}", file=sys.stderr)
    sys.exit(3)

MATERIAL = """
material elastic [
    name = bench
    rho = 2400
    E = 14.2e9
    nu = 0.35
    Plane_Stress = false
]
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--safety", type=float, default=0.7)
    args = ap.parse_args()

    with tempfile.NamedTemporaryFile("w", suffix=".dat", delete=False) as f:
        f.write(MATERIAL)
        mat_file = f.name
    aka.parseInput(mat_file)
    mesh = aka.Mesh(2)
    mesh.read(args.mesh)
    model = aka.SolidMechanicsModel(mesh)
    model.initFull(_analysis_method=aka._explicit_lumped_mass)
    model.applyBC(aka.FixedValue(0.0, aka._x), "bottom")
    model.applyBC(aka.FixedValue(0.0, aka._y), "bottom")
    dt = args.safety * model.getStableTimeStep()
    model.setTimeStep(dt)
    n_tri = mesh.getNbElement(type=aka._triangle_3)

    x = mesh.getNodes()
    lo, hi = x.min(axis=0), x.max(axis=0)
    w, h = hi[0] - lo[0], hi[1] - lo[1]
    amp = 1e-4 * h
    xi = (x[:, 0] - lo[0]) / w
    eta = (x[:, 1] - lo[1]) / h
    u0 = np.zeros_like(x)
    u0[:, 0] = amp * eta * np.sin(np.pi * xi)
    u0[:, 1] = amp * eta * np.cos(np.pi * xi)

    def reset():
        model.getDisplacement()[:] = u0
        model.getVelocity()[:] = 0.0
        model.getAcceleration()[:] = 0.0

    print(f"akantu {aka.__version__}: {n_tri} triangles, dt = {dt:.4e} s "
          f"(safety {args.safety} x getStableTimeStep)")
    reset()
    for _ in range(min(args.steps, 20)):
        model.solveStep()
    rates = []
    for _ in range(args.reps):
        reset()
        t0 = time.perf_counter()
        for _ in range(args.steps):
            model.solveStep()
        s = time.perf_counter() - t0
        rates.append(n_tri * args.steps / s)
    e_kin = model.getEnergy("kinetic")
    e_pot = model.getEnergy("potential")
    print(f"akantu reps: {' '.join(f'{r:.3e}' for r in rates)}; "
          f"final E_kin {e_kin:.4e} J/m, E_pot {e_pot:.4e} J/m")
    print(f"element_steps_per_s={statistics.median(rates):.0f}")


if __name__ == "__main__":
    main()
