// The Gmsh side of gmsh_mesh.hpp, built as its own shared module
// (liblatdem_gmsh.so) that latdem loads with dlopen the first time a case
// needs a mesh: libgmsh brings about 95 shared libraries (OpenCASCADE, FLTK,
// ...) whose start-up would otherwise cost every latdem process a few
// tenths of a second. gmsh_mesh.cpp finds and calls it; only the C-linkage
// entry points at the end are exported, and no exception crosses them.
#include "latdem_io/setup/gmsh_mesh.hpp"

#include <gmsh.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <numeric>
#include <system_error>
#include <unordered_map>
#include <utility>

namespace latdem {

namespace {

constexpr NodeId kUnused = std::numeric_limits<NodeId>::max();
constexpr std::size_t kMaxNodes = std::size_t{1} << 30;  // as the random lattice's bound

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

/// Gmsh's MAX_LC: it takes any mesh size above as this, so an element size
/// beyond it would mesh a domain of that scale in edges of 1e22 m, without end.
constexpr double kMaxElementSize = 1e22;

/// Refuses an element size Gmsh cannot honour (above kMaxElementSize), or one
/// that gives more than kMaxNodes nodes on `area` m^2 within `perimeter` m,
/// before Gmsh spends its time and memory on it.
void require_element_size(const std::string& context, double h, double area, double perimeter, double vertices,
                          double max_nodes, const char* where) {
  if (!(h < kMaxElementSize)) {
    throw MeshError(context + ": the element size " + number(h) + " m is above Gmsh's largest, " +
                    number(kMaxElementSize) + " m (it meshes at that size instead)");
  }
  const double estimate = 2.0 * area / (std::sqrt(3.0) * h * h) + perimeter / (2.0 * h) + vertices;
  const double limit = std::min(max_nodes, static_cast<double>(kMaxNodes));
  if (!(estimate <= limit)) {
    throw MeshError(context + ": element size " + number(h) + " m gives about " + number(estimate) + " nodes on " +
                    where + " of " + number(area) + " m^2; at most " + number(limit) +
                    " are allowed (element size >= about " + number(h * std::sqrt(estimate / std::max(limit, 1.0))) +
                    " m)");
  }
}

/// Gmsh's state is global and not thread-safe: one lock for every use.
std::mutex& gmsh_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// One use of Gmsh: the lock held, Gmsh initialized quiet (no terminal output,
/// no configuration files read, one thread) with its messages collected by
/// its logger, and finalized at the end. gmsh::initialize sets the calling
/// thread's OpenMP thread count to 1, LC_NUMERIC to "C" and raises the stack
/// limit: all three are put back.
class GmshSession {
 public:
  GmshSession() : lock_(gmsh_mutex()) {
    omp_threads_ = omp_get_max_threads();
    have_stack_limit_ = getrlimit(RLIMIT_STACK, &stack_limit_) == 0;
    const char* locale = std::setlocale(LC_NUMERIC, nullptr);
    numeric_locale_ = locale != nullptr ? locale : "C";
    try {
      gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
      initialized_ = true;
      gmsh::option::setNumber("General.Terminal", 0);
      // Errors are logged, never thrown: gmsh::initialize asks Gmsh to throw
      // from inside its .geo parser, which leaves the parser's input buffer
      // holding the rest of the bad file, and the next .geo read (in this
      // process, even after finalize) parses that first.
      gmsh::option::setNumber("General.AbortOnError", 0);
      gmsh::option::setNumber("General.Verbosity", 2);  // errors and warnings
      gmsh::option::setNumber("General.NumThreads", 1);
      gmsh::logger::start();
    } catch (...) {
      close();
      throw;
    }
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
  ~GmshSession() { close(); }

  /// Gmsh's errors logged since the session began, one per line ("Error: ..." without the prefix).
  [[nodiscard]] std::vector<std::string> errors() const {
    std::vector<std::string> log, out;
    try {
      gmsh::logger::get(log);
    } catch (...) {
      return out;
    }
    for (const std::string& line : log) {
      static const std::string prefix = "Error: ";
      if (line.compare(0, prefix.size(), prefix) == 0) out.push_back(line.substr(prefix.size()));
    }
    return out;
  }

 private:
  void close() noexcept {
    if (initialized_) {
      try {
        gmsh::logger::stop();
      } catch (...) {
      }
      try {
        gmsh::finalize();
      } catch (...) {
      }
      initialized_ = false;
    }
    omp_set_num_threads(omp_threads_);
    if (have_stack_limit_) setrlimit(RLIMIT_STACK, &stack_limit_);
    std::setlocale(LC_NUMERIC, numeric_locale_.c_str());
  }

  std::lock_guard<std::mutex> lock_;
  bool initialized_ = false;
  int omp_threads_ = 1;
  bool have_stack_limit_ = false;
  rlimit stack_limit_{};
  std::string numeric_locale_;
};

/// What Gmsh said about a failed call: the exception (Gmsh 4.8 throws the
/// error's text as a std::string) and the errors it logged.
std::string gmsh_failure(const GmshSession& session, const std::string& thrown) {
  std::vector<std::string> said = session.errors();
  if (!thrown.empty() && std::find(said.begin(), said.end(), thrown) == said.end()) said.insert(said.begin(), thrown);
  if (said.empty()) return "Gmsh gave no reason";
  std::string out;
  for (std::size_t k = 0; k < said.size() && k < 8; ++k) out += (k == 0 ? "" : "; ") + said[k];
  if (said.size() > 8) out += "; ... (" + std::to_string(said.size() - 8) + " more errors)";
  return out;
}

/// Runs a Gmsh call; any exception or logged error becomes a MeshError
/// "<context>: <problem>: <what Gmsh said>".
template <class Call>
void run_gmsh(const GmshSession& session, const std::string& context, const std::string& problem, Call&& call) {
  std::string thrown;
  bool failed = false;
  try {
    call();
  } catch (const std::string& s) {
    thrown = s, failed = true;
  } catch (const char* s) {
    thrown = s != nullptr ? s : "", failed = true;
  } catch (const std::exception& e) {
    thrown = e.what(), failed = true;
  } catch (...) {
    failed = true;
  }
  if (failed || !session.errors().empty())
    throw MeshError(context + ": " + problem + ": " + gmsh_failure(session, thrown));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "12 Quadrilateral 4, 3 Triangle 6"
std::string element_list(const std::vector<std::pair<std::string, std::size_t>>& kinds) {
  std::string out;
  for (const auto& [name, count] : kinds) out += (out.empty() ? "" : ", ") + std::to_string(count) + " " + name;
  return out;
}

/// The mesh now in Gmsh as a lattice; `context` starts every message.
MeshLattice lattice_from_gmsh(const GmshSession& session, const std::string& context) {
  // Element types: 3-node triangles, and lower-dimensional elements (ignored) only.
  std::vector<int> types;
  run_gmsh(session, context, "Gmsh cannot list its elements", [&] { gmsh::model::mesh::getElementTypes(types); });
  std::vector<std::pair<std::string, std::size_t>> solids, not_triangles, higher_order;
  constexpr int kTriangle3 = 2;  // Gmsh's element type of the 3-node triangle
  for (const int type : types) {
    std::string name;
    int dim = 0, order = 0, node_count = 0, primary = 0;
    std::vector<double> local;
    std::vector<std::size_t> tags, nodes;
    if (type == kTriangle3) continue;  // read below
    run_gmsh(session, context, "Gmsh cannot describe its elements", [&] {
      gmsh::model::mesh::getElementProperties(type, name, dim, order, node_count, local, primary);
      gmsh::model::mesh::getElementsByType(type, tags, nodes);
    });
    if (tags.empty()) continue;
    if (dim == 3) solids.emplace_back(name, tags.size());
    if (dim == 2 && name.rfind("Triangle", 0) != 0) not_triangles.emplace_back(name, tags.size());
    if ((dim == 1 || dim == 2) && order > 1) higher_order.emplace_back(name, tags.size());
  }
  if (!solids.empty()) {
    throw MeshError(context + " is not a 2D mesh: it has 3D elements (" + element_list(solids) +
                    "); latdem reads planar meshes of triangles (in a plane z = const, e.g. gmsh -2)");
  }
  const std::string order_fix = "set Mesh.ElementOrder = 1 (gmsh -2 -order 1)";
  if (!not_triangles.empty()) {
    throw MeshError(context + " has 2D elements that are not triangles (" + element_list(not_triangles) +
                    "); latdem needs first-order 3-node triangles: mesh without Recombine (no Recombine Surface, "
                    "Mesh.RecombineAll = 0, Mesh.SubdivisionAlgorithm = 0)" +
                    (higher_order.empty() ? std::string() : " and " + order_fix));
  }
  if (!higher_order.empty()) {
    throw MeshError(context + " has second- or higher-order elements (" + element_list(higher_order) +
                    "); latdem needs first-order 3-node triangles: " + order_fix);
  }

  std::vector<std::size_t> element_tags, triangle_tags;
  run_gmsh(session, context, "Gmsh cannot give its triangles",
           [&] { gmsh::model::mesh::getElementsByType(kTriangle3, element_tags, triangle_tags); });
  if (element_tags.empty()) {
    int dim = -1;
    run_gmsh(session, context, "Gmsh cannot give its dimension", [&] { dim = gmsh::model::getDimension(); });
    throw MeshError(context + " has no triangles (its model is " +
                    (dim < 0 ? std::string("empty") : std::to_string(dim) + "D") +
                    "); latdem needs a 2D mesh of first-order triangles");
  }

  std::vector<std::size_t> node_tags;
  std::vector<double> coord, parametric;
  run_gmsh(session, context, "Gmsh cannot give its nodes",
           [&] { gmsh::model::mesh::getNodes(node_tags, coord, parametric, -1, -1, false, false); });
  if (node_tags.size() > kMaxNodes) {
    throw MeshError(context + " has " + std::to_string(node_tags.size()) + " nodes; at most 2^30 are allowed");
  }
  std::unordered_map<std::size_t, std::size_t> index_of_tag;
  index_of_tag.reserve(node_tags.size());
  for (std::size_t k = 0; k < node_tags.size(); ++k) index_of_tag.emplace(node_tags[k], k);

  // Nodes the triangles use, in Gmsh's order; triangles over them, duplicates once.
  std::vector<NodeId> compact(node_tags.size(), kUnused);
  std::vector<std::array<NodeId, 3>> triangles;
  std::vector<std::size_t> triangle_tag;
  triangles.reserve(element_tags.size());
  for (std::size_t e = 0; e < element_tags.size(); ++e) {
    std::array<NodeId, 3> tri{};
    for (std::size_t c = 0; c < 3; ++c) {
      const auto found = index_of_tag.find(triangle_tags[3 * e + c]);
      if (found == index_of_tag.end()) {
        throw MeshError(context + ": triangle " + std::to_string(element_tags[e]) + " names node " +
                        std::to_string(triangle_tags[3 * e + c]) + ", which the mesh does not have");
      }
      tri[c] = static_cast<NodeId>(found->second);  // Gmsh's index for now
    }
    triangles.push_back(tri);
    triangle_tag.push_back(element_tags[e]);
  }
  {
    std::vector<std::size_t> order(triangles.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto sorted = [&](std::size_t k) {
      std::array<NodeId, 3> s = triangles[k];
      std::sort(s.begin(), s.end());
      return s;
    };
    std::vector<std::array<NodeId, 3>> keys(triangles.size());
    for (std::size_t k = 0; k < triangles.size(); ++k) keys[k] = sorted(k);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
    std::vector<std::uint8_t> keep(triangles.size(), 1);
    for (std::size_t k = 1; k < order.size(); ++k)
      if (keys[order[k]] == keys[order[k - 1]]) keep[order[k]] = 0;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < triangles.size(); ++k) {
      if (!keep[k]) continue;
      triangles[kept] = triangles[k];
      triangle_tag[kept++] = triangle_tag[k];
    }
    triangles.resize(kept);
    triangle_tag.resize(kept);
  }
  std::vector<std::size_t> gmsh_index;  // compact id -> Gmsh's index
  for (auto& tri : triangles) {
    for (NodeId& v : tri) {
      if (compact[v] == kUnused) {
        compact[v] = static_cast<NodeId>(gmsh_index.size());
        gmsh_index.push_back(v);
      }
      v = compact[v];
    }
  }

  // Positions: x, y of a plane z = const.
  std::vector<Vec2> position(gmsh_index.size());
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  Vec2 low{z_min, z_min}, high{z_max, z_max};
  for (std::size_t k = 0; k < gmsh_index.size(); ++k) {
    const double* x = &coord[3 * gmsh_index[k]];
    position[k] = {x[0], x[1]};
    z_min = std::min(z_min, x[2]);
    z_max = std::max(z_max, x[2]);
    low = {std::min(low.x, x[0]), std::min(low.y, x[1])};
    high = {std::max(high.x, x[0]), std::max(high.y, x[1])};
    if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
      throw MeshError(context + ": node " + std::to_string(node_tags[gmsh_index[k]]) +
                      " has a coordinate that is not finite");
  }
  const double extent = std::max(high.x - low.x, high.y - low.y);
  if (!(z_max - z_min <= 1e-10 * extent)) {
    throw MeshError(context + " is not a 2D mesh: its triangles' nodes are not in one plane z = const (z from " +
                    number(z_min) + " to " + number(z_max) + " m over an extent of " + number(extent) +
                    " m in x and y); latdem reads planar meshes in the x-y plane");
  }
  std::vector<NodeId> nodes;
  nodes.reserve(3 * triangles.size());
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto& tri = triangles[k];
    if (!(cross(position[tri[1]] - position[tri[0]], position[tri[2]] - position[tri[0]]) != 0.0)) {
      throw MeshError(context + ": triangle " + std::to_string(triangle_tag[k]) +
                      " has zero area in the x-y plane; latdem needs triangles of positive area");
    }
    nodes.insert(nodes.end(), tri.begin(), tri.end());
  }
  Triangulation gmsh_order;
  try {
    gmsh_order = triangulation_from_triangles(std::move(position), std::move(nodes));
  } catch (const std::invalid_argument& e) {
    throw MeshError(context + ": the triangles do not form a lattice: " + std::string(e.what()) +
                    " (in a mesh of several surfaces, they must share their nodes, not overlap)");
  }
  double total_length = 0.0;
  for (std::size_t s = 0; s < gmsh_order.spring_count(); ++s)
    total_length += norm(gmsh_order.position[gmsh_order.spring_j[s]] - gmsh_order.position[gmsh_order.spring_i[s]]);
  MeshLattice mesh;
  mesh.mean_edge_length = total_length / static_cast<double>(gmsh_order.spring_count());
  std::vector<NodeId> new_id;
  mesh.triangulation = renumbered_by_band(gmsh_order, mesh.mean_edge_length, new_id);

  // Physical groups as node sets in the new numbering.
  std::vector<std::pair<int, int>> groups;
  run_gmsh(session, context, "Gmsh cannot list its physical groups", [&] { gmsh::model::getPhysicalGroups(groups); });
  for (const auto& [dim, tag] : groups) {
    std::string name;
    std::vector<std::size_t> tags;
    std::vector<double> xyz;
    run_gmsh(session, context, "Gmsh cannot give physical group " + std::to_string(dim) + ":" + std::to_string(tag),
             [&, dim = dim, tag = tag] {
               gmsh::model::getPhysicalName(dim, tag, name);
               gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, tags, xyz);
             });
    if (name.empty()) name = std::to_string(dim) + ":" + std::to_string(tag);
    std::vector<NodeId>& set = mesh.node_groups[name];
    for (const std::size_t t : tags) {
      const auto found = index_of_tag.find(t);
      if (found == index_of_tag.end() || compact[found->second] == kUnused) continue;
      set.push_back(new_id[compact[found->second]]);
    }
  }
  for (auto& [name, set] : mesh.node_groups) {
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
  }
  return mesh;
}

/// Options every meshing uses: first-order triangles, one thread, a fixed algorithm and seed.
void set_meshing_options() {
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);
}

}  // namespace

namespace gmsh_module {

MeshLattice read_gmsh_mesh(const std::filesystem::path& file, double element_size) {
  const std::string context = "mesh file '" + file.string() + "'";
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw MeshError(context +
                    " does not exist; give the path of a .msh or .geo file (a relative path starts "
                    "where latdem runs)");
  }
  if (!std::filesystem::is_regular_file(status)) throw MeshError(context + " is not a regular file");
  if (!std::ifstream(file, std::ios::binary).good()) throw MeshError(context + " cannot be opened for reading");
  const std::string extension = lower(file.extension().string());
  if (extension != ".msh" && extension != ".geo") {
    throw MeshError(context + ": unknown extension '" + file.extension().string() +
                    "'; latdem reads .msh (a Gmsh mesh, any version Gmsh 4.8 reads, ASCII or binary) or .geo (a Gmsh "
                    "geometry, meshed in 2D)");
  }
  if (std::filesystem::file_size(file, ec) == 0 && !ec) throw MeshError(context + " is empty");
  if (element_size != 0.0 && extension == ".msh")
    throw MeshError(context + " is a mesh already: an element size re-meshes a .geo geometry only");
  if (element_size != 0.0 && !(std::isfinite(element_size) && element_size > 0.0))
    throw MeshError(context + ": the element size " + number(element_size) + " m is not finite and positive");

  GmshSession session;
  run_gmsh(session, context,
           extension == ".msh" ? "Gmsh cannot read it (not a Gmsh mesh, or truncated)" : "Gmsh cannot read it",
           [&] { gmsh::open(file.string()); });
  int dim = -1;
  run_gmsh(session, context, "Gmsh cannot give its dimension", [&] { dim = gmsh::model::getDimension(); });
  if (extension == ".msh" && dim < 0)
    throw MeshError(context + ": Gmsh finds no mesh in it; it is not a Gmsh mesh file (.msh)");
  if (extension == ".geo") {
    if (dim == 3) {
      throw MeshError(context +
                      " is not a 2D geometry: it has volumes; latdem meshes planar surfaces in the x-y "
                      "plane");
    }
    if (dim < 2) {
      throw MeshError(context + " has no surface to mesh (its geometry is " +
                      (dim < 0 ? std::string("empty") : std::to_string(dim) + "D") +
                      "); latdem meshes a .geo's plane surfaces in 2D");
    }
    if (element_size > 0.0) {
      // Its bounding box bounds its area: refuse a size that would mesh it
      // in more nodes than any lattice may have, before Gmsh tries.
      double x0 = 0.0, y0 = 0.0, z0 = 0.0, x1 = 0.0, y1 = 0.0, z1 = 0.0;
      run_gmsh(session, context, "Gmsh cannot give its bounding box",
               [&] { gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1); });
      require_element_size(context, element_size, (x1 - x0) * (y1 - y0), 2.0 * ((x1 - x0) + (y1 - y0)), 0.0,
                           static_cast<double>(kMaxNodes), "its bounding box");
    }
    run_gmsh(session, context, "Gmsh failed to mesh it in 2D", [&] {
      set_meshing_options();
      if (element_size > 0.0) {
        // The case's size everywhere, instead of the sizes the file gives its points.
        gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
        gmsh::option::setNumber("Mesh.MeshSizeMin", element_size);
        gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
      }
      gmsh::model::mesh::generate(2);
    });
  }
  return lattice_from_gmsh(session, context);
}

/// area and perimeter: domain_area and domain_perimeter of the boundary
/// (computed by the caller: they live with CGAL's code, outside this module).
MeshLattice mesh_domain(const DomainBoundary& boundary, double element_size, std::uint64_t max_nodes, double area,
                        double perimeter) {
  const std::string context = "mesh_domain";
  if (!(std::isfinite(element_size) && element_size > 0.0))
    throw MeshError(context + ": the element size " + number(element_size) + " m is not finite and positive");
  if (boundary.loops.empty()) throw MeshError(context + ": the domain has no boundary loops");
  std::size_t vertices = 0;
  for (std::size_t l = 0; l < boundary.loops.size(); ++l) {
    const auto& loop = boundary.loops[l];
    if (loop.size() < 3) {
      throw MeshError(context + ": boundary loop " + std::to_string(l) + " has " + std::to_string(loop.size()) +
                      " vertices; a loop needs at least 3");
    }
    for (std::size_t k = 0; k < loop.size(); ++k) {
      if (!(std::isfinite(loop[k].x) && std::isfinite(loop[k].y)))
        throw MeshError(context + ": boundary loop " + std::to_string(l) + " has a vertex that is not finite");
      if (loop[k].x == loop[(k + 1) % loop.size()].x && loop[k].y == loop[(k + 1) % loop.size()].y)
        throw MeshError(context + ": boundary loop " + std::to_string(l) + " has an edge of zero length at vertex " +
                        std::to_string(k));
    }
    vertices += loop.size();
  }
  const auto signed_area = [](const std::vector<Vec2>& loop) {
    double twice = 0.0;
    for (std::size_t k = 0; k < loop.size(); ++k) twice += cross(loop[k], loop[(k + 1) % loop.size()]);
    return 0.5 * twice;
  };
  if (!(signed_area(boundary.loops[0]) > 0.0))
    throw MeshError(context +
                    ": the first boundary loop is not counter-clockwise (outer loops run "
                    "counter-clockwise, each followed by its clockwise holes)");
  if (!(area > 0.0))
    throw MeshError(context +
                    ": the boundary loops enclose no area (outer loops run counter-clockwise, holes "
                    "clockwise)");
  const double h = element_size;
  require_element_size(context, h, area, perimeter, static_cast<double>(vertices), static_cast<double>(max_nodes),
                       "a domain");

  GmshSession session;
  run_gmsh(session, context, "Gmsh failed to mesh the domain", [&] {
    gmsh::model::add("domain");
    std::map<std::pair<double, double>, int> point_at;
    std::vector<int> curve_loops, all_lines;
    for (const auto& loop : boundary.loops) {
      std::vector<int> points, lines;
      for (const Vec2 v : loop) {
        auto [at, fresh] = point_at.try_emplace({v.x, v.y}, 0);
        if (fresh) at->second = gmsh::model::geo::addPoint(v.x, v.y, 0.0, h);
        points.push_back(at->second);
      }
      for (std::size_t k = 0; k < points.size(); ++k)
        lines.push_back(gmsh::model::geo::addLine(points[k], points[(k + 1) % points.size()]));
      curve_loops.push_back(gmsh::model::geo::addCurveLoop(lines));
      all_lines.insert(all_lines.end(), lines.begin(), lines.end());
    }
    // Each counter-clockwise loop with the clockwise loops after it as its holes.
    std::vector<int> wires;
    const auto add_surface = [&] {
      if (!wires.empty()) gmsh::model::geo::addPlaneSurface(wires);
      wires.clear();
    };
    for (std::size_t l = 0; l < boundary.loops.size(); ++l) {
      if (signed_area(boundary.loops[l]) > 0.0) add_surface();
      wires.push_back(curve_loops[l]);
    }
    add_surface();
    gmsh::model::geo::synchronize();
    gmsh::model::setPhysicalName(1, gmsh::model::addPhysicalGroup(1, all_lines), "boundary");
    set_meshing_options();
    gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay
    gmsh::option::setNumber("Mesh.RandomSeed", 1);
    gmsh::option::setNumber("Mesh.ElementOrder", 1);
    gmsh::option::setNumber("Mesh.RecombineAll", 0);
    gmsh::option::setNumber("Mesh.MeshSizeMax", h);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::model::mesh::generate(2);
  });
  return lattice_from_gmsh(session, context);
}

}  // namespace gmsh_module
}  // namespace latdem

// The module's interface (gmsh_mesh.cpp declares the same): C linkage so that
// dlsym finds them by these names; every failure comes back as a message.
extern "C" __attribute__((visibility("default"))) bool latdem_gmsh_read_mesh(const std::filesystem::path* file,
                                                                             double element_size,
                                                                             latdem::MeshLattice* out,
                                                                             std::string* error) noexcept {
  try {
    *out = latdem::gmsh_module::read_gmsh_mesh(*file, element_size);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "mesh file '" + file->string() + "': Gmsh failed";
  }
  return false;
}

extern "C" __attribute__((visibility("default"))) bool latdem_gmsh_mesh_domain(
    const latdem::DomainBoundary* boundary, double element_size, std::uint64_t max_nodes, double area, double perimeter,
    latdem::MeshLattice* out, std::string* error) noexcept {
  try {
    *out = latdem::gmsh_module::mesh_domain(*boundary, element_size, max_nodes, area, perimeter);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "mesh_domain: Gmsh failed";
  }
  return false;
}
