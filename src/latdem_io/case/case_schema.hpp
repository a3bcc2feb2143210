#pragma once
// The case file's keys, each described once: its table, name, type, unit,
// default, allowed values and meaning. The loader reads every key by its
// entry's name, the resolved-case writer writes by it, `latdem keys` prints
// the entries and a test holds docs/case-files.md to them. The checks
// themselves (and their messages) stay in the loader; `allowed` says in words
// what they accept. Where the allowed words are an enum's (case_names.hpp,
// spring_models()), a test checks that `allowed` lists that table's words.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "latdem_io/case/case_key.hpp"
// The case parts and lattice parts describe their own keys: each kind's
// keys::... are in its header, listed in case_keys() with the rest.
#include "latdem_io/parts/clipped_hex_lattice_part.hpp"
#include "latdem_io/parts/initial_velocity_part.hpp"
#include "latdem_io/parts/load_part.hpp"
#include "latdem_io/parts/mesh_lattice_part.hpp"
#include "latdem_io/parts/random_lattice_part.hpp"
#include "latdem_io/parts/wall_part.hpp"

namespace latdem::io {

namespace keys {

// ---- top level --------------------------------------------------------------
inline constexpr CaseKey title{"",
                               "title",
                               "string",
                               "-",
                               "optional, `\"\"`",
                               "any",
                               "Free text, printed by `run` and `check`, stored in `summary.json` and "
                               "`resolved-case.toml`."};
inline constexpr CaseKey solver{"",
                                "solver",
                                "string",
                                "-",
                                "optional, `\"dem\"`",
                                "`\"dem\"`, `\"fem\"`, `\"static\"`",
                                "`\"dem\"`: the lattice of particles and springs. `\"fem\"`: the linear-triangle "
                                "finite-element reference on the same nodes. `\"static\"`: the lattice's equilibrium "
                                "(small kinematics, no inertia) under the walls and loads as they are at the end "
                                "time, solved directly; with [fracture], sequentially linear analysis "
                                "(docs/statics.md)."};
inline constexpr CaseKey plate{"", "plate", "table", "-", "required", "", "The plate."};
inline constexpr CaseKey domain{
    "", "domain", "table", "-", "optional", "", "A specimen of any shape instead of `[plate]`'s rectangle."};
inline constexpr CaseKey lattice{"", "lattice", "table", "-", "required", "", "The particle lattice."};
inline constexpr CaseKey material{"", "material", "table", "-", "required", "", "The material."};
inline constexpr CaseKey springs{
    "", "springs", "table", "-", "optional; all its keys have defaults", "", "Spring model and kinematics."};
inline constexpr CaseKey time{"", "time", "table", "-", "required", "", "Time step and duration."};
inline constexpr CaseKey fracture{
    "", "fracture", "table", "-", "optional, no fracture", "", "Spring strengths: springs break."};
inline constexpr CaseKey stop{"",
                              "stop",
                              "table",
                              "-",
                              "optional, run to the end time",
                              "",
                              "End a breaking run once the specimen has failed (needs `[fracture]`)."};
inline constexpr CaseKey defects{
    "", "defects", "array of tables", "-", "optional, none", "", "Holes, slits and weak zones."};
inline constexpr CaseKey node_sets{
    "", "node_sets", "table", "-", "optional", "", "Named node sets beside the built-in ones."};
// (walls, loads, initial_velocities: in their case parts' headers, parts/)
inline constexpr CaseKey probes{
    "", "probes", "array of tables", "-", "optional, none", "", "Particles whose displacement is recorded."};
inline constexpr CaseKey output{
    "", "output", "table", "-", "optional; all its keys have defaults", "", "Output folder and intervals."};

// ---- [plate] ----------------------------------------------------------------
inline constexpr CaseKey length{"plate", "length", "number", "m", "required", "> 0", "H, the extent along x."};
inline constexpr CaseKey height{"plate", "height", "number", "m", "required", "> 0", "B, the extent along y."};
inline constexpr CaseKey thickness{
    "plate", "thickness", "number", "m", "required", "> 0", "s. Enters the particle mass and every spring constant."};

// ---- [domain] ---------------------------------------------------------------
inline constexpr CaseKey parts{"domain",
                               "parts",
                               "array of tables",
                               "-",
                               "required, at least one",
                               "",
                               "The parts, added to or cut from one another in order."};

// ---- [[domain.parts]] -------------------------------------------------------
inline constexpr CaseKey part_kind{"domain.parts[]",
                                   "kind",
                                   "string",
                                   "-",
                                   "required",
                                   "`\"polygon\"`, `\"rectangle\"`, `\"disc\"`, `\"notch\"`",
                                   "The part's shape; each takes the keys below that name it."};
inline constexpr CaseKey part_cut{"domain.parts[]",
                                  "cut",
                                  "boolean",
                                  "-",
                                  "`false`",
                                  "`true`, `false`; `false` for the first part",
                                  "`true`: subtract the part; `false`: add it."};
inline constexpr CaseKey part_vertices{"domain.parts[]",
                                       "vertices",
                                       "array of [x, y]",
                                       "m",
                                       "required for polygon",
                                       "3 or more finite points, a simple polygon",
                                       "`\"polygon\"`: its vertices, either orientation."};
inline constexpr CaseKey part_min{"domain.parts[]",
                                  "min",
                                  "[x, y]",
                                  "m",
                                  "required for rectangle",
                                  "finite",
                                  "`\"rectangle\"`: its lower left corner."};
inline constexpr CaseKey part_max{"domain.parts[]",
                                  "max",
                                  "[x, y]",
                                  "m",
                                  "required for rectangle",
                                  "above and right of `min`",
                                  "`\"rectangle\"`: its upper right corner."};
inline constexpr CaseKey part_centre{"domain.parts[]",         "centre", "[x, y]", "m", "required for disc", "finite",
                                     "`\"disc\"`: its centre."};
inline constexpr CaseKey part_radius{"domain.parts[]",         "radius", "number", "m", "required for disc", "> 0",
                                     "`\"disc\"`: its radius."};
inline constexpr CaseKey part_from{"domain.parts[]",
                                   "from",
                                   "[x, y]",
                                   "m",
                                   "required for notch",
                                   "finite",
                                   "`\"notch\"`: one end of its centre line."};
inline constexpr CaseKey part_to{"domain.parts[]",
                                 "to",
                                 "[x, y]",
                                 "m",
                                 "required for notch",
                                 "apart from `from`",
                                 "`\"notch\"`: the other end of its centre line."};
inline constexpr CaseKey part_width{"domain.parts[]",
                                    "width",
                                    "number",
                                    "m",
                                    "required for notch",
                                    "> 0",
                                    "`\"notch\"`: the width of the slot around the segment from → to."};

// ---- [lattice] --------------------------------------------------------------
inline constexpr CaseKey subdivisions{"lattice",
                                      "subdivisions",
                                      "integer",
                                      "-",
                                      "hex on [plate] at angle 0: one of `subdivisions`, `spacing`",
                                      "2 ... 100 000 000",
                                      "nx, the number of spacings along an even row."};
inline constexpr CaseKey spacing{"lattice",
                                 "spacing",
                                 "number",
                                 "m",
                                 "hex on [plate] at angle 0: one of `subdivisions`, `spacing`; required for random "
                                 "and for hex at an angle or on a [domain]",
                                 "> 0 and <= `plate.length` / 2 (hex on [plate]); otherwise <= half the specimen's "
                                 "smaller side",
                                 "L, the nearest-neighbour distance (random: the mean spring length)."};
inline constexpr CaseKey rows{"lattice",
                              "rows",
                              "integer",
                              "-",
                              "as many as fit in `plate.height`",
                              "2 ... 1e8; the rows may overshoot B by less than one row spacing",
                              "The number of node rows (hex on [plate] at angle 0 only)."};
inline constexpr CaseKey bands{"lattice",
                               "bands",
                               "integer",
                               "-",
                               "about 64: `rows` / 64 rows a band, at least 2 (hex on [plate]); 1/64 of the particles",
                               "1 ... 1e8",
                               "How many bands the step sweeps the lattice in: threads and MPI ranks (one rank a band "
                               "at most) share it by bands. The bands fix the order in which a particle sums its "
                               "forces: any thread or rank count gives the same bits for the same bands, other "
                               "bands may differ in the last bits."};
inline constexpr CaseKey boundary{"lattice",
                                  "boundary",
                                  "string",
                                  "-",
                                  "`\"paper\"` (hex on [plate] at angle 0), else `\"consistent\"`",
                                  "`\"paper\"`, `\"consistent\"`; only `\"consistent\"` off the regular lattice",
                                  "How the free edges' masses and springs are treated."};
inline constexpr CaseKey lattice_kind{"lattice",
                                      "kind",
                                      "string",
                                      "-",
                                      "`\"hex\"`",
                                      "`\"hex\"`, `\"random\"`, `\"mesh\"`",
                                      "`\"hex\"`: the regular lattice. `\"random\"`: a seeded random lattice. "
                                      "`\"mesh\"`: a Gmsh mesh's triangles."};
// (angle, origin, file, element_size, seed: in their lattice parts' headers, parts/)

// ---- [material] -------------------------------------------------------------
inline constexpr CaseKey youngs_modulus{"material", "youngs_modulus", "number", "Pa", "required", "> 0", "E."};
inline constexpr CaseKey poisson_ratio{"material",
                                       "poisson_ratio",
                                       "number",
                                       "-",
                                       "required",
                                       "-1 < nu < 0.5",
                                       "nu. Further limited by the spring model (see [springs])."};
inline constexpr CaseKey density{"material",
                                 "density",
                                 "number",
                                 "kg/m^3",
                                 "required",
                                 "> 0",
                                 "rho. The particle mass is rho s times the particle's area."};
inline constexpr CaseKey plane{"material",
                               "plane",
                               "string",
                               "-",
                               "`\"stress\"`",
                               "`\"stress\"`, `\"strain\"`",
                               "Plane stress, or plane strain (through the plane-stress-equivalent E' and nu')."};

// ---- [springs] --------------------------------------------------------------
inline constexpr CaseKey model{
    "springs",
    "model",
    "string",
    "-",
    "`\"k1\"` on the hex plate; `\"triangle_springs\"` on random, mesh and turned or clipped hex lattices",
    "`\"k1\"`, `\"k2\"`, `\"normal_shear\"`, `\"central_area\"`, `\"triangle_springs\"`",
    "The spring model."};
inline constexpr CaseKey kinematics{"springs",
                                    "kinematics",
                                    "string",
                                    "-",
                                    "`\"small\"`",
                                    "`\"small\"`, `\"finite\"`",
                                    "How a spring measures its elongation."};

// ---- [time] -----------------------------------------------------------------
inline constexpr CaseKey dt{"time",
                            "dt",
                            "number or `\"auto\"`",
                            "s",
                            "required",
                            "> 0 and <= the stability bound",
                            "The time step. `\"auto\"` uses `safety` times the stability bound."};
inline constexpr CaseKey safety{"time",
                                "safety",
                                "number",
                                "-",
                                "`0.5`",
                                "0 < safety <= 1; with `dt = \"auto\"` only",
                                "The fraction of the stability bound used by `dt = \"auto\"`."};
inline constexpr CaseKey steps{"time",        "steps",           "integer", "-", "one of `steps`, `end_time`",
                               "1 ... 10^12", "Number of steps."};
inline constexpr CaseKey end_time{"time",
                                  "end_time",
                                  "number",
                                  "s",
                                  "one of `steps`, `end_time`",
                                  "> 0",
                                  "Duration; the run ends at the first step at or after it."};
inline constexpr CaseKey damping{"time",
                                 "damping",
                                 "number",
                                 "1/s",
                                 "`0`",
                                 ">= 0",
                                 "c of a mass-proportional viscous force -c m_i v_i on every particle."};

// ---- [fracture] -------------------------------------------------------------
inline constexpr CaseKey strength{"fracture",
                                  "strength",
                                  "number",
                                  "Pa",
                                  "one of `strength`, `tensile_strength`, `fracture_energy`; linear: a strength",
                                  "> 0",
                                  "σ0: the strength (homogeneous), the mean (gaussian) or the scale (weibull); "
                                  "R = σ0 A_eff."};
inline constexpr CaseKey fracture_energy{
    "fracture",
    "fracture_energy",
    "number",
    "J/m^2",
    "one of `strength`, `tensile_strength`, `fracture_energy`; linear: or `softening_length`",
    "> 0",
    "G_F: R = √(2 K e), e the energy the spring's share of a crack is worth (docs/fracture.md), times the "
    "spring's strength factor drawn about 1."};
inline constexpr CaseKey tensile_strength{
    "fracture",
    "tensile_strength",
    "number",
    "Pa",
    "one of `strength`, `tensile_strength`, `fracture_energy`; linear: a strength",
    "> 0",
    "f_t: R = K l f_t / E′, so that every spring reaches R at the uniaxial strain of f_t along it (E′ = E, or "
    "E/(1−ν²) in plane strain); the distribution draws f_t like σ0."};
inline constexpr CaseKey softening{
    "fracture",
    "softening",
    "string",
    "-",
    "`\"none\"`",
    "`\"none\"`, `\"linear\"`, `\"bilinear\"`, `\"exponential\"` (the last two: `triangle_springs`)",
    "How a spring loses its force at its capacity R: at once, or along a softening curve over a critical "
    "elongation (docs/fracture.md)."};
inline constexpr CaseKey criterion{
    "fracture",
    "criterion",
    "string",
    "-",
    "`\"rankine\"` for softening `triangle_springs`, else `\"spring\"`",
    "`\"spring\"`, `\"energy\"`, `\"rankine\"` (the last two: softening `triangle_springs`)",
    "What starts a spring's rupture or softening: its own tension K h at R; the principal stress of its "
    "triangles, resolved on it, at f_t; or the energy its damage releases (docs/fracture.md)."};
inline constexpr CaseKey compressive_strength{
    "fracture",
    "compressive_strength",
    "number",
    "Pa",
    "none (no cap)",
    "> `tensile_strength`; `criterion = \"rankine\"` only",
    "f_c of the Mohr–Coulomb cap on Rankine's criterion: a spring also starts to soften where "
    "m σ1 − σ2 ≥ f_c, m = (1 + sin φ)/(1 − sin φ), so that a crushed region splits along the load."};
inline constexpr CaseKey friction_angle{"fracture",
                                        "friction_angle",
                                        "number",
                                        "degrees",
                                        "30",
                                        "[0, 90); with `compressive_strength`",
                                        "φ of the Mohr–Coulomb cap."};
inline constexpr CaseKey softening_length{"fracture",
                                          "softening_length",
                                          "number",
                                          "m",
                                          "linear: one of `fracture_energy`, `softening_length`",
                                          "> 0; linear only",
                                          "The elongation past the peak R/K over which the force goes to nothing."};
inline constexpr CaseKey teeth{"fracture",
                               "teeth",
                               "integer",
                               "-",
                               "40",
                               "[2, 1000]; `solver = \"static\"` with softening `triangle_springs`",
                               "Rots' saw-tooth: the linear teeth that replace each spring's softening curve in a "
                               "sequentially linear analysis, each jump dropping the force by the same amount; they "
                               "take the spring's energy exactly (docs/statics.md)."};
inline constexpr CaseKey distribution{"fracture",
                                      "distribution",
                                      "string",
                                      "-",
                                      "`\"homogeneous\"`",
                                      "`\"homogeneous\"`, `\"gaussian\"`, `\"weibull\"`",
                                      "How strengths are drawn."};
inline constexpr CaseKey alpha{"fracture",
                               "alpha",
                               "number",
                               "-",
                               "required for gaussian",
                               "[0, 1); gaussian only",
                               "Strengths are kept within [(1−α)σ0, (1+α)σ0]."};
inline constexpr CaseKey standard_deviation{"fracture",
                                            "standard_deviation",
                                            "number",
                                            "Pa",
                                            "gaussian: α·σ0/2",
                                            "> 0; gaussian with a strength (Pa)",
                                            "Of the Gaussian before truncation."};
inline constexpr CaseKey weibull_modulus{"fracture",
                                         "weibull_modulus",
                                         "number",
                                         "-",
                                         "required for weibull",
                                         "> 0; weibull only",
                                         "Shape m: P(σ < x) = 1 − exp(−(x/σ0)^m)."};
inline constexpr CaseKey fracture_seed{"fracture",
                                       "seed",
                                       "integer",
                                       "-",
                                       "`1`",
                                       ">= 0",
                                       "Each spring's strength is a pure function of (seed, spring id)."};

// ---- [stop] -----------------------------------------------------------------
inline constexpr CaseKey stop_load_fraction{
    "stop",
    "load_fraction",
    "number",
    "-",
    "optional, none",
    "in (0, 1)",
    "End the run once a spring has broken and the load, |R| of `stop.wall`, has fallen below this fraction "
    "of its peak (the post-peak curve down to it is kept)."};
inline constexpr CaseKey stop_wall{"stop",
                                   "wall",
                                   "string",
                                   "-",
                                   "the first wall that moves",
                                   "a wall's `name`",
                                   "The wall whose reaction is the load of `load_fraction`."};
inline constexpr CaseKey stop_breaks{"stop",
                                     "breaks",
                                     "integer",
                                     "-",
                                     "optional, none",
                                     ">= 1",
                                     "End the run once this many springs have broken in it."};
inline constexpr CaseKey stop_crack_spans{
    "stop",
    "crack_spans",
    "boolean",
    "-",
    "`false`",
    "`true`, `false`",
    "End the run once cracks span the specimen: it is in two pieces or more of at least 1 % of its triangles "
    "each, a piece being triangles of intact springs joined across their shared springs (looked at on history "
    "rows)."};

// ---- [[defects]] ------------------------------------------------------------
inline constexpr CaseKey defect_kind{"defects[]",
                                     "kind",
                                     "string",
                                     "-",
                                     "required",
                                     "`\"hole\"`, `\"slit\"`, `\"weak_zone\"`",
                                     "The defect; each takes the keys below that name it."};
inline constexpr CaseKey defect_centre{
    "defects[]", "centre", "[x, y]", "m", "required for hole", "finite", "`\"hole\"`: its centre."};
inline constexpr CaseKey defect_radius{"defects[]",
                                       "radius",
                                       "number",
                                       "m",
                                       "required for hole",
                                       "> 0",
                                       "`\"hole\"`: the particles within it are removed."};
inline constexpr CaseKey defect_from{
    "defects[]", "from", "[x, y]", "m", "required for slit", "finite", "`\"slit\"`: one end of the segment."};
inline constexpr CaseKey defect_to{"defects[]",
                                   "to",
                                   "[x, y]",
                                   "m",
                                   "required for slit",
                                   "apart from `from`",
                                   "`\"slit\"`: the other end; the springs crossing it start broken."};
inline constexpr CaseKey defect_box{"defects[]",
                                    "box",
                                    "table { min, max }",
                                    "m",
                                    "weak_zone: one of `box`, `circle`",
                                    "`max` not below `min` in x or y",
                                    "`\"weak_zone\"`: the zone, a box."};
inline constexpr CaseKey defect_circle{"defects[]",
                                       "circle",
                                       "table { centre, radius }",
                                       "m",
                                       "weak_zone: one of `box`, `circle`",
                                       "radius > 0",
                                       "`\"weak_zone\"`: the zone, a disc."};
inline constexpr CaseKey defect_factor{"defects[]",
                                       "factor",
                                       "number",
                                       "-",
                                       "required for weak_zone",
                                       ">= 0",
                                       "`\"weak_zone\"`: multiplies the strength of every spring inside."};

// ---- [node_sets] ------------------------------------------------------------
inline constexpr CaseKey node_set_entry{
    "node_sets",
    "NAME",
    "string or table",
    "-",
    "optional",
    "a built-in set's name, `{ box = { min, max } }`, `{ circle = { centre, radius } }`, `{ segment = { from, to, "
    "tolerance } }`, `{ arc = { centre, radius, from_degrees, to_degrees, tolerance } }`",
    "A node set named NAME (letters, digits, `_`, `-`; not a built-in name): the forms below."};

// ---- [[walls]] --------------------------------------------------------------
// The wall part's (parts/wall_part.hpp), with its top-level key.

// ---- [[loads]] --------------------------------------------------------------
// The load part's (parts/load_part.hpp), with its top-level key.

// ---- [[initial_velocities]] -------------------------------------------------
// The initial velocity part's (parts/initial_velocity_part.hpp), with its
// top-level key.

// ---- [[probes]] -------------------------------------------------------------
inline constexpr CaseKey probe_name{"probes[]",
                                    "name",
                                    "string",
                                    "-",
                                    "required",
                                    "letters, digits, `_`, `-`; unique among probes",
                                    "Names the probe's columns."};
inline constexpr CaseKey at{"probes[]",
                            "at",
                            "array [x, y]",
                            "m",
                            "required",
                            "inside the specimen's bounding box (tolerance 1e-9 max(length, height))",
                            "The point of interest."};
inline constexpr CaseKey on{"probes[]",
                            "on",
                            "string",
                            "-",
                            "`\"all\"`",
                            "a node set, not empty",
                            "The set searched for the particle nearest to `at`."};

// ---- [output] ---------------------------------------------------------------
inline constexpr CaseKey dir{"output",
                             "dir",
                             "string",
                             "-",
                             "`\"results/<case file name without extension>\"`",
                             "not empty",
                             "The output folder, relative to the folder latdem is started in."};
inline constexpr CaseKey history_interval{
    "output", "history_interval", "number", "s", "about 1000 rows per run", "> 0", "Time between `history.csv` rows."};
inline constexpr CaseKey snapshot_interval{"output",
                                           "snapshot_interval",
                                           "number",
                                           "s",
                                           "`0`",
                                           ">= 0",
                                           "Time between VTU snapshots; 0: the first and the last state only."};
inline constexpr CaseKey vtu{"output",
                             "vtu",
                             "boolean",
                             "-",
                             "`true`",
                             "`true`, `false`",
                             "Whether VTU snapshots and PVD collections are written."};

}  // namespace keys

/// Where a key of a plain table is: "springs.model", "title" (not for the
/// keys of arrays of tables, whose paths hold an index: walls[0].ux).
std::string dotted_name(const CaseKey& key);
/// Every key, in the order docs/case-files.md presents them.
std::span<const CaseKey> case_keys();
/// The tables of case_keys(), each once, in their order ("" is the top level).
std::vector<std::string_view> case_tables();
/// The keys of one table, in order.
std::vector<CaseKey> table_keys(std::string_view table);
/// How a table is headed: "Top level", "[lattice]", "[[walls]]", "[[domain.parts]]".
std::string table_heading(std::string_view table);
/// How a key is written in its table's Key column: `dt`, `[plate]`, `[[walls]]`.
std::string key_cell(const CaseKey& key);
/// One table's keys as a Markdown section: "## HEADING", then the table
/// | Key | Type | Unit | Required / default | Allowed | Meaning |.
std::string keys_markdown(std::string_view table);
/// The same as plain text for a terminal `width` columns wide: each key on
/// a line with its type, unit, default and allowed values, its meaning
/// wrapped and indented below it; no Markdown markup.
std::string keys_plain(std::string_view table, std::size_t width);
/// The table a `latdem keys TABLE` argument names: "material", "[material]",
/// "walls", "[[walls]]", "walls[]", "top" (the top level); nullopt if none.
std::optional<std::string_view> find_case_table(std::string_view argument);

}  // namespace latdem::io
