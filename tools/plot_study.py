#!/usr/bin/python3
"""Figures of a latdem study folder, like the paper's Figs. 4-7:
histories of u_E and q_E for each Poisson's ratio (every model against FEM),
and their time averages against Poisson's ratio.

Usage: tools/plot_study.py STUDY_DIR [PROBE] [WALL]   (writes STUDY_DIR/figures/*.png;
PROBE and WALL default to the study's own, from its study.toml)
"""
import csv
import json
import sys
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_info import model_name  # noqa: E402

# Each model's line; the labels are the readable names of tools/run_info.py
# (with the paper's equation where the paper has the model).
STYLE = {
    "fem": dict(color="0.55", lw=3.0, ls="-", marker="o", zorder=1),
    "k1": dict(color="tab:blue", lw=1.2, ls="--", marker="^", zorder=3, eq="Eq. 22"),
    "k2": dict(color="tab:orange", lw=1.2, ls="-.", marker="v", zorder=3, eq="Eq. 23"),
    "normal_shear": dict(color="tab:green", lw=1.4, ls=":", marker="s", zorder=4, eq="Eq. 24"),
    "central_area": dict(color="tab:red", lw=1.0, ls="-", marker="x", zorder=5),
    "triangle_springs": dict(color="tab:purple", lw=1.0, ls="--", marker="+", zorder=6),
}


def label(model):
    """'DEM, single spring K1 (Eq. 22)', 'FEM (linear triangles)', ..."""
    if model == "fem":
        return model_name(model)
    eq = STYLE.get(model, {}).get("eq")
    return f"DEM, {model_name(model)}" + (f" ({eq})" if eq else "")


def style(model, markers=True):
    st = dict(STYLE.get(model, dict(lw=1.2)))
    st.pop("eq", None)
    st["label"] = label(model)
    if not markers:
        st.pop("marker", None)
    return st


def read_history(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def histories(study, runs, column, ylabel, target):
    ratios = sorted({r["poisson_ratio"] for r in runs})
    cols = 3
    nrows = (len(ratios) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.0 * nrows), sharex=True, squeeze=False)
    for ax, nu in zip(axes.flat, ratios):
        for r in runs:
            if r["poisson_ratio"] != nu or r["refused"]:
                continue
            h = read_history(study / r["dir"] / "history.csv")
            ax.plot([t * 1e3 for t in h["time"]], [v * 1e3 for v in h[column]], **style(r["model"], markers=False))
        ax.set_title(f"ν = {nu:.2f}")
        ax.grid(alpha=0.3)
        ax.set_ylabel(ylabel)
    for ax in axes.flat[len(ratios):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time (ms)")
    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    ncol = min(len(labels), 3)
    legend_rows = (len(labels) + ncol - 1) // ncol
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.035 * legend_rows + 0.01, 1, 1))
    fig.savefig(target, dpi=120)
    plt.close(fig)
    print(f"wrote {target}")


def averages(table, column, ylabel, target, scale=1e3):
    fig, ax = plt.subplots(figsize=(6, 4))
    models = []
    for row in table:
        if row["model"] not in models:
            models.append(row["model"])
    for model in models:
        pts = [(float(r["poisson_ratio"]), float(r[column]) * scale) for r in table if r["model"] == model and r[column]]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], **style(model))
    ax.set_xlabel("Poisson's ratio ν")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(target, dpi=120)
    plt.close(fig)
    print(f"wrote {target}")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    study = Path(sys.argv[1])
    # The probe and wall the study tabulated (its study.toml, as latdem copied it), unless given.
    spec = {}
    if (study / "study.toml").exists():
        with open(study / "study.toml", "rb") as f:
            spec = tomllib.load(f)
    probe = sys.argv[2] if len(sys.argv) > 2 else spec.get("probe", "E")
    wall = sys.argv[3] if len(sys.argv) > 3 else spec.get("wall", "AB")
    runs = json.loads((study / "runs.json").read_text())
    with open(study / "table.csv", newline="") as f:
        table = list(csv.DictReader(f))
    out = study / "figures"
    out.mkdir(exist_ok=True)
    histories(study, runs, f"{probe}_ux", f"$u_{probe}$ (mm)", out / "fig4-uE-histories.png")
    averages(table, "uE_average", f"time average of $u_{probe}$ (mm)", out / "fig5-uE-average.png")
    histories(study, runs, f"{probe}_uy", f"$q_{probe}$ (mm)", out / "fig6-qE-histories.png")
    averages(table, "qE_average", f"time average of $q_{probe}$ (mm)", out / "fig7-qE-average.png")
    averages(table, "R_end", f"reaction on {wall} at the end (kN)", out / "reaction-end.png", scale=1e-3)
    averages(table, "R_average", f"time average of the reaction on {wall} (kN)", out / "reaction-average.png", scale=1e-3)


if __name__ == "__main__":
    main()
