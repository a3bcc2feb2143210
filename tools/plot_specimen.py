#!/usr/bin/python3
"""A specimen, its lattice and its stress, from a latdem result folder.

Reads the last (or the given) snapshot's vtu/triangles_NNNNNN.vtu, which
latdem writes in VTK's raw appended encoding, and draws two panels: the
lattice's triangles over the specimen (reference positions), and the same
triangles coloured by a stress measure, on a scale from the stresses of the
triangles that carry one (those with a broken edge drawn grey) with the
case's strength (σ0 or f_t) marked.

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
from run_info import STRENGTH_KEYS, read_case  # noqa: E402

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


def cracked_triangles(snapshot, corners):
    """Which triangles have a broken spring for an edge in this snapshot (from the
    spring file of the same number; none without one, as in an FEM run). Their
    stress is no stress of the material: it is E times the crack's opening over
    the triangle's size, hundreds of MPa in a 3 MPa concrete, and would set the
    colour scale if counted."""
    none = np.zeros(len(corners), dtype=bool)
    springs_path = snapshot.with_name(snapshot.name.replace("triangles_", "springs_"))
    if not springs_path.exists():
        return none
    springs = read_vtu(springs_path)
    n = len(springs["points"])
    if "broken" not in springs or n <= corners.max():
        return none
    ends = springs["connectivity"].reshape(-1, 2)[springs["broken"] != 0]

    def edge_key(i, j):  # one number per particle pair, either way round
        return np.minimum(i, j) * n + np.maximum(i, j)
    edges = edge_key(corners, np.roll(corners, -1, axis=1))
    return np.isin(edges, edge_key(ends[:, 0], ends[:, 1])).any(axis=1)


def material_strength(case):
    """('σ0' or 'f_t', MPa) of a fracture case with a strength, else None: the
    stress the specimen's springs break at, to set the colours against."""
    fr = case.get("fracture") or {}
    for key, symbol in STRENGTH_KEYS:
        if key in fr:
            return symbol, fr[key] / 1e6
    return None


def colour_limit(values, strength):
    """The colour scale's bound, MPa: the 99.5th percentile of |stress| over the
    triangles that carry one (the few highest saturate, so one hot triangle does
    not wash out the rest); where they are all zero (the first snapshot), the
    material's strength; 1 MPa where there is neither, for a field of zeros."""
    limit = float(np.percentile(np.abs(values), 99.5)) if len(values) else 0.0
    if limit > 0:
        return limit
    return strength[1] if strength is not None else 1.0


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
    case = read_case(folder)
    title = case.get("title") or folder.name
    counts = f"{len(reference)} particles, {len(triangles)} triangles"

    width = np.ptp(reference[:, 0]) * 1e3
    height = np.ptp(reference[:, 1]) * 1e3
    aspect = height / width
    fig, axes = plt.subplots(1, 2, figsize=(12, max(3.0, 6.0 * aspect + 1.2)), constrained_layout=True)
    mesh = PolyCollection(triangles, facecolors="none", edgecolors="0.35", linewidths=0.25)
    axes[0].add_collection(mesh)
    axes[0].set_title(f"lattice: {counts}", fontsize=10)
    values = last[field] / 1e6  # MPa
    cracked = cracked_triangles(snapshot, last["connectivity"].reshape(-1, 3))
    strength = material_strength(case)
    limit = colour_limit(values[~cracked], strength)
    diverging = field not in ("von_mises_stress",)
    coloured = PolyCollection(triangles[~cracked], array=values[~cracked], cmap="RdBu_r" if diverging else "viridis",
                              edgecolors="face", linewidths=0.1)
    coloured.set_clim(-limit if diverging else 0.0, limit)
    axes[1].add_collection(coloured)
    if cracked.any():
        axes[1].add_collection(PolyCollection(triangles[cracked], facecolors="0.6", edgecolors="0.6", linewidths=0.1))
    bar = fig.colorbar(coloured, ax=axes[1], label=f"{field.replace('_', ' ')} (MPa)", shrink=0.8,
                       extend="both" if diverging else "max")
    if strength is not None and strength[1] <= limit:
        bar.ax.axhline(strength[1], color="black", lw=1.2)
        bar.ax.text(1.05, strength[1], strength[0], transform=bar.ax.get_yaxis_transform(), fontsize=7,
                    va="bottom")
    index = int(re.search(r"(\d+)", snapshot.stem).group(1))
    notes = [f"snapshot {index} of 0-{len(snapshots) - 1}"]
    if strength is not None:
        notes.append(f"{strength[0]} = {strength[1]:.4g} MPa")
    if cracked.any():
        notes.append(f"{cracked.sum()} triangles with a broken edge in grey")
    axes[1].set_title(f"{field.replace('_', ' ')}\n" + ", ".join(notes), fontsize=9)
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
