"""LAMMPS peer of ``loosejam bench dem``'s frictional line (run in LAMMPS's own Python).

Usage: ``PYTHON lammps_peer.py DATA STEPS DT MU GAMMA SKIN`` with PYTHON an interpreter
that has the PyPI ``lammps`` wheel (GRANULAR package) and its MPI libraries on
LD_LIBRARY_PATH; ``loosejam bench dem --lammps PYTHON`` writes DATA (the minimised
standard system, ``atom_style sphere``, densities giving m = 1) and runs this script.
It imports nothing from loosejam (the wheel lives in its own virtual environment).

The model, mapped from the engine's (docs/dem.md, "Friction"): ``pair_style
granular`` with ``hertz k_n 0`` (F_n = k_n a delta, a = sqrt(R_eff delta)), so
k_n = eps sigma^(-5/2) / sqrt(R_eff) per type pair; ``tangential mindlin k_t 0 mu``
(spring history, k_t a, rotated and rescaled, Coulomb truncation) with
k_t = stiffness_ratio (3/2) k_n; ``damping mass_velocity`` with 0 (no contact damping);
``fix nve/sphere``; ``fix viscous GAMMA`` and ``fix viscous/sphere GAMMA`` (the engine's
viscous_damping with gamma_rot = gamma). Prints ``lammps_friction_ns_per_particle_step=``
(thread CPU time of ``run STEPS``, setup excluded, over N x STEPS) and the number of
neighbour-list builds.
"""

from __future__ import annotations

import sys
import time


def main(argv: list[str]) -> None:
    """Run the peer (see the module docstring)."""
    from lammps import lammps

    data, steps, dt, mu, gamma, skin = argv[0], int(argv[1]), *map(float, argv[2:6])
    ratio = 2.0 / 7.0
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.command("units lj")
    lmp.command("atom_style sphere")
    lmp.command("boundary p p p")
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_data {data}")
    lmp.command("pair_style granular")
    diam = {}
    with open(data) as fh:
        for line in fh:
            if line.startswith("# type_diameter"):
                _, _, t, d = line.split()
                diam[int(t)] = float(d)
    for a in diam:
        for b in diam:
            if b < a:
                continue
            sig = 0.5 * (diam[a] + diam[b])
            reff = 0.25 * diam[a] * diam[b] / sig
            kn = sig**-2.5 / reff**0.5
            kt = ratio * 1.5 * kn
            lmp.command(f"pair_coeff {a} {b} hertz {kn!r} 0.0 tangential mindlin {kt!r} 0.0 "
                        f"{mu!r} damping mass_velocity")
    lmp.command("fix 1 all nve/sphere")
    lmp.command(f"fix 2 all viscous {gamma!r}")
    lmp.command(f"fix 3 all viscous/sphere {gamma!r}")
    lmp.command(f"neighbor {skin!r} bin")
    lmp.command("neigh_modify delay 0 every 1 check yes")
    lmp.command(f"timestep {dt!r}")
    lmp.command("run 0")
    n = lmp.get_natoms()
    t0 = time.thread_time()
    lmp.command(f"run {steps} pre no post no")
    cpu = time.thread_time() - t0
    print(f"lammps_friction_ns_per_particle_step={cpu / (n * steps) * 1e9:.2f}")
    lmp.close()


if __name__ == "__main__":
    main(sys.argv[1:])
