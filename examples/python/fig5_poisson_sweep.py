"""The paper's Fig. 5: the time average of u_E against nu, three spring models beside the FEM on the
same nodes, 20 runs in one latdem.study over the cores. Usage: fig5_poisson_sweep.py [OUT.png] [--small]
[--set KEY=VALUE ...]; --small: 40 subdivisions and 3000 steps, a few seconds (the full runs: 19 s)."""
import argparse
from pathlib import Path

import matplotlib; matplotlib.use("Agg")  # noqa: E702
import matplotlib.pyplot as plt
import latdem

cli = argparse.ArgumentParser(description="Fig. 5: <u_E> against nu for K1, K2, normal+shear and the FEM.")
cli.add_argument("out", nargs="?", default="fig5-uE-average.png")
cli.add_argument("--small", action="store_true", help="a coarse lattice and 3000 steps: a few seconds")
cli.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="as latdem run --set")
args = cli.parse_args()
case = latdem.load_case(str(Path(__file__).parents[2] / "cases/plate-elastic.toml"),
                        (["lattice.subdivisions=40", "time.steps=3000"] if args.small else []) + args.set)
nus, models = [0.10, 0.20, 0.25, 0.30, 0.33], ["k1", "k2", "normal_shear", "fem"]
runs = {(m, nu): [f"material.poisson_ratio={nu}", "solver=fem" if m == "fem" else f"springs.model={m}"]
        for m in models for nu in nus}
u = dict(zip(runs, latdem.study(case, list(runs.values()))["probes.E.time_average.ux"]))
for m in models:
    plt.plot(nus, [1e3 * u[m, nu] for nu in nus], marker="o", label=m)
plt.xlabel("Poisson's ratio ν"), plt.ylabel("time average of $u_E$ (mm)"), plt.legend(), plt.tight_layout(), plt.savefig(args.out, dpi=120)
print(" ".join(f"{m}:" + ",".join(f"{1e3 * u[m, nu]:.6g}" for nu in nus) for m in models))
