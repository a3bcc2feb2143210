"""What a latdem result folder says about its run, in words, for legends,
titles and tables: read from the folder's resolved-case.toml (the case as
run, every default filled in) and summary.json, never assumed.

Python 3.11 standard library only (tomllib); imported by the tools beside it.
"""
import json
import math
import tomllib
from pathlib import Path

# Readable names of the spring models (springs.model) and of the FEM reference.
MODEL_NAMES = {
    "k1": "single spring K1",
    "k2": "single spring K2",
    "normal_shear": "normal + shear springs",
    "central_area": "central springs + area term",
    "triangle_springs": "triangle springs (edge couplings)",
    "fem": "FEM (linear triangles)",
}


def model_name(model):
    """'k1' -> 'single spring K1'; an unknown identifier is returned as is."""
    return MODEL_NAMES.get(model, model)


def read_case(run_dir):
    """The run's resolved-case.toml as a dict."""
    path = Path(run_dir) / "resolved-case.toml"
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise SystemExit(f"{path}: not found (is {run_dir} a latdem result folder?)")


def read_summary(run_dir):
    """The run's summary.json as a dict, or None while the run has not ended."""
    path = Path(run_dir) / "summary.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())


def mpa(pa):
    """250e6 -> '250 MPa', 62.5e6 -> '62.5 MPa', 6.25e6 -> '6.25 MPa'."""
    return f"{pa * 1e-6:.4g} MPa"


def run_model(case):
    """'fem' for the FEM reference, else the spring model identifier."""
    if case.get("solver", "dem") == "fem":
        return "fem"
    return case.get("springs", {}).get("model", "?")


def strength_kind(case):
    """'homogeneous', 'heterogeneous' (random strengths) or None (no [fracture])."""
    fr = case.get("fracture")
    if fr is None:
        return None
    return "homogeneous" if fr.get("distribution", "homogeneous") == "homogeneous" else "heterogeneous"


def strength_text(case, long=False):
    """The strengths of a fracture case in words, or None without [fracture]:
    'σ0 = 62.5 MPa' (homogeneous); 'σ0 = 62.5 MPa, Gaussian sd 6.25 MPa'
    (long: '..., truncated to ±20 %'); 'Weibull σ0 = 62.5 MPa, m = 10'."""
    fr = case.get("fracture")
    if fr is None:
        return None
    dist = fr.get("distribution", "homogeneous")
    if "fracture_energy" in fr:
        # Capacities from the fracture energy; the distribution is a factor about 1.
        text = f"G_F = {fr['fracture_energy']:.4g} J/m²"
        if dist == "gaussian":
            text += f", Gaussian factor within ±{fr.get('alpha', 0) * 100:.3g} %"
        elif dist == "weibull":
            text += f", Weibull factor m = {fr.get('weibull_modulus', '?'):g}"
        return text
    s0 = fr["strength"]
    if dist == "homogeneous":
        return f"σ0 = {mpa(s0)}"
    if dist == "gaussian":
        text = f"σ0 = {mpa(s0)}, Gaussian sd {mpa(fr['standard_deviation'])}" if "standard_deviation" in fr \
            else f"σ0 = {mpa(s0)}, Gaussian"
        if long and "alpha" in fr:
            text += f", truncated to ±{fr['alpha'] * 100:.3g} %"
        return text
    if dist == "weibull":
        return f"Weibull σ0 = {mpa(s0)}, m = {fr.get('weibull_modulus', '?'):g}"
    return f"{dist}, σ0 = {mpa(s0)}"


def fracture_label(case, long=False):
    """'homogeneous, σ0 = 62.5 MPa' or 'heterogeneous, σ0 = 62.5 MPa, Gaussian sd 6.25 MPa'."""
    return f"{strength_kind(case)}, {strength_text(case, long)}"


def defect_text(defect):
    """One [[defects]] entry in words, lengths in mm."""
    kind = defect.get("kind")
    if kind == "hole":
        (cx, cy), r = defect["centre"], defect["radius"]
        return f"hole r = {r * 1e3:.3g} mm at ({cx * 1e3:.4g}, {cy * 1e3:.4g}) mm"
    if kind == "slit":
        (x0, y0), (x1, y1) = defect["from"], defect["to"]
        return f"slit ({x0 * 1e3:.4g}, {y0 * 1e3:.4g})–({x1 * 1e3:.4g}, {y1 * 1e3:.4g}) mm"
    if kind == "weak_zone":
        return f"weak zone × {defect.get('factor', '?'):g}"
    return str(kind)


def wall_stop(case):
    """(time, wall name, end displacement) of the first wall that moves at a constant
    velocity to an end displacement and stops there, or None."""
    for w in case.get("walls", []):
        for comp in ("ux", "uy"):
            m = w.get(comp)
            if isinstance(m, dict) and m.get("velocity") and "end_displacement" in m:
                return m["end_displacement"] / m["velocity"], w.get("name", "?"), m["end_displacement"]
    return None


def kinematics(case):
    return case.get("springs", {}).get("kinematics", "small")


def poisson_ratio(case):
    return case.get("material", {}).get("poisson_ratio")


def nu_text(nu):
    return f"ν = {nu:.3g}" if nu is not None and math.isfinite(nu) else "ν = ?"


def describe(case):
    """The facts that tell runs apart, each in words, in a fixed order:
    [('model', ...), ('kinematics', ...), ('nu', ...), ('strength', ...), ('defects', ...)]."""
    items = [("model", model_name(run_model(case)))]
    if run_model(case) != "fem":
        items.append(("kinematics", f"{kinematics(case)} kinematics"))
    items.append(("nu", nu_text(poisson_ratio(case))))
    if case.get("fracture") is not None:
        items.append(("strength", fracture_label(case)))
    defects = case.get("defects", [])
    if defects:
        items.append(("defects", ", ".join(defect_text(d) for d in defects)))
    return items


def split_common(cases):
    """For several runs: (common text, [text that tells each run apart]).
    Facts shared by every run go to the common text (a title), the others to
    each run's own text (a legend entry)."""
    described = [describe(c) for c in cases]
    keys = []
    for d in described:
        keys += [k for k, _ in d if k not in keys]
    common, differing = [], []
    for k in keys:
        values = [dict(d).get(k) for d in described]
        (common if len(cases) > 1 and all(v == values[0] for v in values) else differing).append(k)
    own = []
    for d in described:
        dd = dict(d)
        own.append(", ".join(dd[k] for k in differing if dd.get(k)) or "run")
    first = dict(described[0])
    return ", ".join(first[k] for k in common if first.get(k)), own
