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


# The inputs a spring's capacity may come from ([fracture] keys) and their symbols.
STRENGTH_KEYS = (("strength", "σ0"), ("tensile_strength", "f_t"))


def energy_text(g_f):
    return f"G_F = {g_f:.4g} J/m²"


def softening_text(fr, energy_named=False):
    """', linear softening to G_F = 100 J/m²' (or 'over 0.05 mm'), '' for brittle
    springs; energy_named: the text before already gives G_F."""
    if fr.get("softening", "none") != "linear":
        return ""
    if "fracture_energy" in fr and not energy_named:
        return f", linear softening to {energy_text(fr['fracture_energy'])}"
    if "softening_length" in fr:
        return f", linear softening over {fr['softening_length'] * 1e3:.4g} mm"
    return ", linear softening"


def strength_text(case, long=False):
    """The strengths of a fracture case in words, or None without [fracture]:
    'σ0 = 62.5 MPa' (homogeneous); 'σ0 = 62.5 MPa, Gaussian sd 6.25 MPa'
    (long: '..., truncated to ±20 %'); 'Weibull σ0 = 62.5 MPa, m = 10';
    'f_t = 3 MPa' from a tensile strength; 'G_F = 100 J/m²' from a fracture
    energy alone; ', linear softening to G_F = ...' after softening springs."""
    fr = case.get("fracture")
    if fr is None:
        return None
    dist = fr.get("distribution", "homogeneous")
    given = [(key, symbol) for key, symbol in STRENGTH_KEYS if key in fr]
    if not given:
        # Capacities from the fracture energy alone; the distribution is a factor about 1.
        text = energy_text(fr["fracture_energy"]) if "fracture_energy" in fr else "strength not given"
        if dist == "gaussian":
            text += f", Gaussian factor within ±{fr.get('alpha', 0) * 100:.3g} %"
        elif dist == "weibull":
            text += f", Weibull factor m = {fr.get('weibull_modulus', '?'):g}"
        return text + softening_text(fr, energy_named="fracture_energy" in fr)
    key, symbol = given[0]
    value = f"{symbol} = {mpa(fr[key])}"
    if dist == "homogeneous":
        text = value
    elif dist == "gaussian":
        text = f"{value}, Gaussian sd {mpa(fr['standard_deviation'])}" if "standard_deviation" in fr \
            else f"{value}, Gaussian"
        if long and "alpha" in fr:
            text += f", truncated to ±{fr['alpha'] * 100:.3g} %"
    elif dist == "weibull":
        text = f"Weibull {value}, m = {fr.get('weibull_modulus', '?'):g}"
    else:
        text = f"{dist}, {value}"
    return text + softening_text(fr)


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


def moves(motion):
    """Whether a wall motion (the case file's forms) displaces the wall: a ramp, a
    table or a non-zero held displacement; "fixed", "free" and 0 do not."""
    if isinstance(motion, dict):
        return True
    return isinstance(motion, (int, float)) and not isinstance(motion, bool) and motion != 0


def holds(motion):
    """Whether a wall component is prescribed (and so carries a reaction): all but "free"."""
    return motion is not None and motion != "free"


def reaction_components(case):
    """The wall reactions that say how the specimen is loaded, as [(wall name, 'x' or 'y')]:
    each wall's reaction along the components it moves, and on a wall that does not
    move, along the axes the others move it (the paper's AB, held while CD pushes in
    x: AB's R_x; a bar's bottom, held while its top is pulled in y: the bottom's R_y).
    With no wall moving (a specimen under loads), every component the walls hold."""
    walls = case.get("walls", [])
    moving_axes = {axis for w in walls for axis in ("x", "y") if moves(w.get(f"u{axis}"))}
    components = []
    for w in walls:
        own = [axis for axis in ("x", "y") if moves(w.get(f"u{axis}"))]
        if not own:
            own = [axis for axis in ("x", "y")
                   if holds(w.get(f"u{axis}")) and (axis in moving_axes or not moving_axes)]
        components += [(w.get("name", "?"), axis) for axis in own]
    return components


# The outward normal of the specimen on the built-in node sets along its edges,
# as (axis, sign): the force the specimen exerts on a wall there points outward
# when it is compressed and inward when it is pulled.
OUTWARD_NORMALS = {"left": ("x", -1), "right": ("x", 1), "bottom": ("y", -1), "top": ("y", 1)}


def outward_sign(case, wall_name, axis):
    """+1 or -1: the sign that makes the wall's reaction along axis the
    compression of the specimen there; None where the wall's node set is not
    one of its edges along that axis."""
    for w in case.get("walls", []):
        if w.get("name") == wall_name:
            normal = OUTWARD_NORMALS.get(w.get("nodes"))
            return normal[1] if normal and normal[0] == axis else None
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
