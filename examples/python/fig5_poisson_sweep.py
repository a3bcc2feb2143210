"""The paper's Fig. 5: the time average of u_E against nu, three spring models beside the FEM on the
same nodes, 20 runs in one latdem.study over the cores. Usage: fig5_poisson_sweep.py [OUT.png] [KEY=VALUE ...]"""
import sys
from pathlib import Path

import matplotlib; matplotlib.use("Agg")  # noqa: E702
import matplotlib.pyplot as plt
import latdem

out, extra = (sys.argv[1] if len(sys.argv) > 1 else "fig5-uE-average.png"), sys.argv[2:]
nus, models = [0.10, 0.20, 0.25, 0.30, 0.33], ["k1", "k2", "normal_shear", "fem"]
runs = {(m, nu): extra + [f"material.poisson_ratio={nu}", "solver=fem" if m == "fem" else f"springs.model={m}"]
        for m in models for nu in nus}
u = dict(zip(runs, latdem.study(str(Path(__file__).parents[2] / "cases/plate-elastic.toml"), list(runs.values()))
             ["probes.E.time_average.ux"]))
for m in models:
    plt.plot(nus, [1e3 * u[m, nu] for nu in nus], marker="o", label=m)
plt.xlabel("Poisson's ratio ν"), plt.ylabel("time average of $u_E$ (mm)"), plt.legend(), plt.tight_layout(), plt.savefig(out, dpi=120)
print(" ".join(f"{m}:" + ",".join(f"{1e3 * u[m, nu]:.6g}" for nu in nus) for m in models))
