#!/usr/bin/python3
"""A specimen, its lattice and its stress, from a latdem result folder.

Reads the last (or the given) snapshot's vtu/triangles_NNNNNN.vtu, which
latdem writes in VTK's raw appended encoding, and draws two panels: the
lattice's triangles over the specimen (reference positions), and the same
triangles coloured by a stress measure.

Usage: tools/plot_specimen.py RESULT_DIR OUT.png [FIELD] [SNAPSHOT]
  FIELD: max_principal_stress (default), von_mises_stress, stress_xx, stress_yy, stress_xy
"""
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_info import read_case  # noqa: E402

TYPES = {"Float64": np.float64, "Int64": np.int64, "UInt8": np.uint8, "Int32": np.int32}


def read_vtu(path):
    """{name: array} of a latdem .vtu; 'points' and 'connectivity' included."""
    raw = Path(path).read_bytes()
    start = raw.index(b"<AppendedData")
    data = raw[raw.index(b"_", start) + 1:]
    header = raw[:start].decode()
    arrays = {}
    for m in re.finditer(r"<DataArray ([^>]*)/>", header):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        offset = int(attrs["offset"])
        size = int(np.frombuffer(data[offset:offset + 8], dtype="<u8")[0])
        values = np.frombuffer(data[offset + 8:offset + 8 + size], dtype=TYPES[attrs["type"]])
        components = int(attrs.get("NumberOfComponents", "1"))
        if components > 1:
            values = values.reshape(-1, components)
        arrays[attrs.get("Name", "points")] = values
    return arrays


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    folder, out = Path(sys.argv[1]), Path(sys.argv[2])
    field = sys.argv[3] if len(sys.argv) > 3 else "max_principal_stress"
    snapshots = sorted((folder / "vtu").glob("triangles_*.vtu"))
    if not snapshots:
        sys.exit(f"plot_specimen: no vtu/triangles_*.vtu in {folder} (run with output.vtu = true)")
    snapshot = snapshots[int(sys.argv[4])] if len(sys.argv) > 4 else snapshots[-1]
    last = read_vtu(snapshot)
    if field not in last:
        sys.exit(f"plot_specimen: no cell field '{field}' in {snapshot.name}")
    # Reference positions: the current points less the displacement.
    reference = last["points"][:, :2] - last["displacement"][:, :2]
    triangles = reference[last["connectivity"].reshape(-1, 3)] * 1e3  # mm
    title = read_case(folder).get("title") or folder.name
    counts = f"{len(reference)} particles, {len(triangles)} triangles"

    width = np.ptp(reference[:, 0]) * 1e3
    height = np.ptp(reference[:, 1]) * 1e3
    aspect = height / width
    fig, axes = plt.subplots(1, 2, figsize=(12, max(3.0, 6.0 * aspect + 1.2)), constrained_layout=True)
    mesh = PolyCollection(triangles, facecolors="none", edgecolors="0.35", linewidths=0.25)
    axes[0].add_collection(mesh)
    axes[0].set_title(f"lattice: {counts}", fontsize=10)
    values = last[field] / 1e6  # MPa
    limit = np.percentile(np.abs(values), 99.5) or 1.0
    diverging = field not in ("von_mises_stress",)
    coloured = PolyCollection(triangles, array=values, cmap="RdBu_r" if diverging else "viridis",
                              edgecolors="face", linewidths=0.1)
    coloured.set_clim(-limit if diverging else 0.0, limit)
    axes[1].add_collection(coloured)
    fig.colorbar(coloured, ax=axes[1], label=f"{field.replace('_', ' ')} (MPa)", shrink=0.8)
    index = int(re.search(r"(\d+)", snapshot.stem).group(1))
    axes[1].set_title(f"{field.replace('_', ' ')}, snapshot {index} of 0-{len(snapshots) - 1}", fontsize=10)
    for ax in axes:
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
    fig.suptitle(title, fontsize=11)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=150)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
