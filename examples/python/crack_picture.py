"""A fracture run from Python, its cracks drawn from the arrays: every
spring between its particles' reference positions, the broken ones coloured
by when they broke (recorded by a break callback as the run goes), like the
paper's Figs. 9-10. Usage: crack_picture.py [OUT.png] [KEY=VALUE ...]
(the full case: 17 076 particles, 577 000 steps, about a minute on one core).
At the paper's sigma_0 = 250 MPa nothing breaks (docs/fracture.md says why),
so the example runs at a quarter of it, where latdem's plate splits."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

import latdem  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "crack.png"
QUARTER_STRENGTH = ["fracture.strength=62.5e6", "fracture.standard_deviation=6.25e6"]
case = latdem.load_case(str(Path(__file__).parents[2] / "cases/plate-fracture-heterogeneous.toml"),
                        QUARTER_STRENGTH + sys.argv[2:])
sim = case.build()
broke_at = np.full(sim.spring_count, np.nan)
sim.on_break(lambda s, b: broke_at.__setitem__(b.spring, b.time))
sim.run()

x = sim.reference_position
springs = np.stack([x[sim.spring_i], x[sim.spring_j]], axis=1)
broken = sim.broken.astype(bool)
fig, ax = plt.subplots(figsize=(10, 3.2))
ax.add_collection(LineCollection(springs[~broken], colors="0.85", linewidths=0.3))
cracks = LineCollection(springs[broken], array=1e3 * broke_at[broken], cmap="plasma", linewidths=1.6)
ax.add_collection(cracks)
fig.colorbar(cracks, ax=ax, label="break time (ms)")
ax.set_aspect("equal")
ax.autoscale()
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_title(f"{case.title}: {broken.sum()} broken springs by t = {1e3 * sim.time:.2f} ms")
fig.tight_layout()
fig.savefig(out, dpi=150)
print(f"{broken.sum()} broken springs, first at {1e3 * np.nanmin(broke_at):.4f} ms; wrote {out}")
