#pragma once
// A case file, parsed and checked key by key but not yet built into a
// lattice: every value in SI units, defaults filled in.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/time_function.hpp"
#include "latdem/fracture/spring_strength.hpp"
#include "latdem/lattice/domain.hpp"
#include "latdem/lattice/node_set.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/setup/gmsh_mesh.hpp"

namespace latdem::io {

/// Where a value came from, for errors raised after parsing (empty node set, probe off the plate, dt too large).
struct KeyOrigin {
  std::string where;  ///< "file:line" or "--set ..."
  std::string key;    ///< dotted key path
};

struct NodeSetSpec {
  enum class Kind { edge, all, box, circle, boundary, segment, arc };
  std::string name;
  Kind kind = Kind::all;
  LatticeEdge edge = LatticeEdge::left;
  Vec2 box_min, box_max;                        ///< m
  Vec2 centre;                                  ///< m
  double radius = 0.0;                          ///< m
  Vec2 from, to;                                ///< segment, m
  double from_degrees = 0.0, to_degrees = 0.0;  ///< arc
  double tolerance = 0.0;                       ///< segment, arc: m; 0 = half the lattice spacing
  KeyOrigin origin;
};

/// How a wall component moves; nullopt in WallSpec means "free".
struct MotionSpec {
  TimeFunction function;
  std::string text;  ///< as the case file said it, for resolved-case.toml
};

struct WallSpec {
  std::string name;
  std::string nodes;  ///< node set name
  std::optional<TimeFunction> ux, uy;
  KeyOrigin origin, nodes_origin;
};

struct LoadSpec {
  std::string name;
  std::string nodes;
  Vec2 force_per_node;  ///< N
  /// Instead of force_per_node: a traction, Pa, on the boundary edges between
  /// the set's particles, each particle taking its tributary length.
  std::optional<Vec2> traction;
  TimeFunction factor = TimeFunction::constant(1.0);
  KeyOrigin origin, nodes_origin;
};

/// [[initial_velocities]]: a velocity at t = 0 on a node set.
struct InitialVelocitySpec {
  std::string nodes;
  Vec2 velocity;  ///< m/s
  KeyOrigin nodes_origin;
};

struct ProbeSpec {
  std::string name;
  Vec2 at;                 ///< m
  std::string on = "all";  ///< node set searched for the nearest node
  KeyOrigin origin, at_origin, on_origin;
};

/// How a spring loses its force once its tension reaches its capacity.
enum class Softening {
  none,         ///< at once (the paper's brittle spring)
  linear,       ///< linearly over a critical elongation (linear_softening.hpp, softening_curve.hpp)
  bilinear,     ///< Petersson's bilinear curve (softening_curve.hpp; triangle_springs)
  exponential,  ///< Cornelissen, Hordijk & Reinhardt's (softening_curve.hpp; triangle_springs)
};

/// What starts a spring's rupture or softening (docs/fracture.md).
enum class RuptureCriterion {
  spring,   ///< its own tension K h reaches R (the paper's)
  energy,   ///< softening triangle springs: the energy its damage releases (damage_criterion.hpp)
  rankine,  ///< softening triangle springs: its triangles' principal stress, resolved on it, reaches f_t
};

/// Spring rupture (docs/model.md section 5): strengths and how they are drawn.
struct FractureSpec {
  bool enabled = false;
  Softening softening = Softening::none;
  /// Empty: the default of the law (rankine for softening triangle springs, spring otherwise).
  std::optional<RuptureCriterion> criterion;
  KeyOrigin criterion_origin;
  /// The rankine criterion's Mohr-Coulomb cap: f_c (Pa) and the friction angle (degrees).
  std::optional<double> compressive_strength;
  double friction_angle = 30.0;
  KeyOrigin compressive_origin;
  /// Linear softening: the elongation past the peak over which the force
  /// goes, m (instead of fracture_energy).
  std::optional<double> softening_length;
  KeyOrigin softening_origin;
  /// Rots' saw-tooth (solver = "static", softening triangle springs): the
  /// teeth of each spring's curve (fracture/saw_tooth.hpp); empty: kDefaultTeeth.
  std::optional<int> teeth;
  KeyOrigin teeth_origin;
  static constexpr int kDefaultTeeth = 40;
  /// G_F, J/m^2: each spring's capacity from the energy it takes with it
  /// (fracture_energy.hpp) times its strength factor, `strength` then being
  /// that factor's distribution about 1. Empty: R = sigma_0 A_eff (Eq. 25).
  /// With linear softening R = sigma_0 A_eff still, and G_F sets how far
  /// the spring softens.
  std::optional<double> fracture_energy;
  /// The strength is given as `tensile_strength` f_t: R = K l f_t / E', the
  /// force at which the spring's strain is the uniaxial strain at f_t
  /// (instead of `strength`'s R = sigma_0 A_eff).
  bool tensile = false;
  StrengthSpec strength;
  KeyOrigin origin;
};

/// The criterion a fracture section's springs use: the given one, or its
/// law's default (rankine for softening triangle springs, spring otherwise).
inline RuptureCriterion rupture_criterion(const FractureSpec& f, bool triangle_springs) {
  if (f.criterion) return *f.criterion;
  return f.softening != Softening::none && triangle_springs ? RuptureCriterion::rankine : RuptureCriterion::spring;
}

/// [stop]: when a breaking run has failed and may end before its end time.
/// Each condition is looked at after every step (crack_spans on history
/// steps); the first met ends the run with status "stopped".
struct StopSpec {
  /// End once a spring has broken and |R| of the wall `wall` has fallen below
  /// this fraction of its peak.
  std::optional<double> load_fraction;
  std::string wall;  ///< the load's wall; empty: the first wall that moves
  /// End once this many springs have broken during the run.
  std::optional<std::int64_t> breaks;
  /// End once the specimen is in two rigid pieces of >= 1 % of its triangles each (CaseRun::specimen_in_pieces).
  bool crack_spans = false;
  KeyOrigin origin;
  [[nodiscard]] bool any() const { return load_fraction || breaks || crack_spans; }
};

/// The paper's "imitated defect" and its kin.
struct DefectSpec {
  enum class Kind { hole, slit, weak_zone };
  Kind kind = Kind::hole;
  Vec2 centre;            ///< hole, circular weak zone, m
  double radius = 0.0;    ///< m
  Vec2 from, to;          ///< slit ends, m
  bool box = false;       ///< weak zone: box (true) or circle
  Vec2 box_min, box_max;  ///< m
  double factor = 1.0;    ///< weak zone: strength multiplier
  KeyOrigin origin;
};

/// Which discretisation runs the case: the lattice DEM, or the linear-triangle
/// FEM reference on the same nodes (the paper's ANSYS comparison).
/// dem: the lattice stepped in time; fem: the FEM reference on its nodes,
/// stepped in time; statics: the lattice's equilibrium at the end time
/// (static_equilibrium.hpp), its springs as the DEM's.
enum class Solver { dem, fem, statics };

/// Whether the solver runs the lattice's springs (the DEM's or the static solve).
inline bool uses_lattice_springs(Solver s) {
  return s != Solver::fem;
}

/// How the specimen is covered: the paper's regular hexagonal lattice (on
/// [plate]'s rectangle its own fast path; at an angle or on a [domain],
/// clipped_hex_lattice.hpp), a seeded random point set and its Delaunay
/// triangulation (random_lattice.hpp), or the triangles of a Gmsh mesh
/// (gmsh_mesh.hpp), read from a file or made from the domain.
enum class LatticeKind { hex, random, mesh };
/// The case file's word for a lattice kind (the table: case_names.hpp).
const char* lattice_kind_name(LatticeKind kind);

struct CaseSpec {
  std::filesystem::path source;
  std::string title;
  Solver solver = Solver::dem;

  double length = 0.0;  ///< H, m (with a [domain] or a mesh file: its bounding box's width)
  double height = 0.0;  ///< B, m (with a [domain] or a mesh file: its bounding box's height)
  Vec2 lower_left;      ///< the bounding box's lower left corner, m ((0, 0) for [plate])
  /// The specimen's shape when it is not [plate]'s rectangle [0, H] x [0, B].
  std::optional<Domain> domain;
  KeyOrigin domain_origin;
  /// Where each domain part was given: the --set that changed it, else its line.
  std::vector<std::string> domain_part_where;
  double thickness = 0.0;  ///< s, m

  LatticeKind lattice_kind = LatticeKind::hex;
  std::uint64_t lattice_seed = 0;           ///< random lattices: the seed of the point set
  double lattice_angle = 0.0;               ///< hex lattices: the first lattice direction, degrees from +x
  Vec2 lattice_node;                        ///< hex lattices off the fast path: one lattice node, m
  std::filesystem::path mesh_file;          ///< mesh lattices read from a file (absolute, or relative to the cwd)
  std::optional<double> mesh_element_size;  ///< mesh lattices Gmsh makes from the domain: target size, m
  std::optional<double> mesh_geo_size;      ///< a .geo file meshed at this size (lattice.element_size beside it), m
  /// The mesh file's lattice, read when the case is loaded (its bounding box
  /// and physical groups are part of the case's checks).
  std::shared_ptr<const MeshLattice> mesh;
  std::optional<int> subdivisions;  ///< nx
  std::optional<double> spacing;    ///< L, m
  std::optional<int> rows;          ///< node rows; default: as many as fit in the height
  std::optional<int> bands;         ///< bands of the step's sweep; default: about 64
  BoundaryTreatment boundary = BoundaryTreatment::paper;
  KeyOrigin lattice_origin;

  Material material;
  KeyOrigin poisson_origin;
  SpringModel spring_model = SpringModel::k1;
  /// springs.model was not given: the lattice's default (k1 on the hex plate, triangle_springs elsewhere).
  bool spring_model_defaulted = false;
  Kinematics kinematics = Kinematics::small;
  KeyOrigin spring_origin;

  std::optional<double> dt;  ///< s; nullopt = auto (safety * bound)
  double dt_safety = 0.5;
  KeyOrigin dt_origin;
  std::optional<std::int64_t> steps;
  std::optional<double> end_time;  ///< s
  double damping = 0.0;            ///< 1/s

  FractureSpec fracture;
  StopSpec stop;
  std::vector<DefectSpec> defects;

  std::vector<NodeSetSpec> node_sets;
  std::vector<WallSpec> walls;
  std::vector<LoadSpec> loads;
  std::vector<ProbeSpec> probes;
  std::vector<InitialVelocitySpec> initial_velocities;

  std::filesystem::path output_dir;
  double history_interval = 0.0;   ///< s
  double snapshot_interval = 0.0;  ///< s; 0 = first and last state only
  bool write_vtu = true;
};

/// Reads and checks a case file, applying `overrides` ("key.path=value", as
/// given to --set) first. Throws CaseError.
CaseSpec load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
/// Same from text; `source_name` stands for the file in messages.
CaseSpec parse_case(std::string_view text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

/// Whether the case's lattice reaches the engine as a triangulation (any
/// lattice but the regular one on [plate]'s rectangle at angle 0): then only
/// per-triangle spring models, consistent masses and node sets by geometry.
bool is_triangulated(const CaseSpec& c);

/// The built-in node set names: left, right, bottom, top, all.
const std::vector<std::string>& builtin_node_set_names();

}  // namespace latdem::io
