"""A fracture run from Python, its cracks drawn from the arrays: every
spring between its particles' reference positions, the broken ones coloured
by when they broke (recorded by a break callback as the run goes), like the
paper's Figs. 9-10. At the paper's sigma_0 = 250 MPa nothing breaks
(docs/fracture.md says why), so the example runs at a quarter of it, where
latdem's plate splits.

Usage: crack_picture.py [OUT.png] [--small] [--set KEY=VALUE ...]
The full case: 17 076 particles, 577 000 steps, about a minute on one core.
--small: 1126 particles and a larger hole, about a second."""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

import latdem  # noqa: E402

parser = argparse.ArgumentParser(description="The heterogeneous fracture plate's cracks, drawn from Python.")
parser.add_argument("out", nargs="?", default="crack.png", help="the picture (default: crack.png)")
parser.add_argument("--small", action="store_true", help="a reduced plate that breaks in about a second")
parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="as latdem run --set")
args = parser.parse_args()

case = latdem.load_case(str(Path(__file__).parents[2] / "cases/plate-fracture-heterogeneous.toml"))
case["fracture.strength"] = 62.5e6  # a quarter of sigma_0
case["fracture.standard_deviation"] = 6.25e6
if args.small:
    # 60 subdivisions and 19 rows (L = 6.667 mm), a hole of 2.5 L on the middle row, 9 rows up,
    # and weaker springs, so that the coarse plate splits by 2.5 ms; a larger step, as it may.
    case["lattice.subdivisions"] = 60
    case["lattice.rows"] = 19
    case["defects[0]"] = {"kind": "hole", "centre": [0.2, 0.05196152422706632], "radius": 0.0167}
    case["fracture.strength"] = 40e6
    case["fracture.standard_deviation"] = 4e6
    case["time.end_time"] = 2.5e-3
    case["time.safety"] = 0.1
for assignment in args.set:
    case.set(assignment)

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
fig.savefig(args.out, dpi=150)
print(f"{broken.sum()} broken springs by t = {1e3 * sim.time:.2f} ms, first at {1e3 * np.nanmin(broke_at):.4f} ms; "
      f"wrote {args.out}")
