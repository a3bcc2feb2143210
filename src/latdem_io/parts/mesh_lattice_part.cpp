#include "latdem_io/parts/mesh_lattice_part.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

namespace {

/// lattice.file (relative to the case file), read here, which makes the
/// specimen the mesh's bounding box, and/or lattice.element_size.
void read_mesh_lattice(TableReader& r, CaseSpec& c) {
  const std::filesystem::path case_dir = c.source.parent_path();
  if (!r.has(keys::file.name) && !r.has(keys::element_size.name)) {
    r.fail("",
           "give lattice.file (a Gmsh .msh or .geo file; a .geo may take lattice.element_size beside it) or "
           "lattice.element_size alone (m: Gmsh meshes the [domain] or [plate]'s rectangle)");
  }
  if (!r.has(keys::file.name)) {
    c.mesh_element_size =
        read_lattice_length(r, c, keys::element_size.name, "missing key: lattice.element_size (m)", "specimen");
    return;
  }
  if (c.domain) {
    throw CaseError(c.domain_origin.where, std::string(keys::domain.name),
                    "a mesh file (lattice.file) is the specimen's shape: remove [domain], or use "
                    "lattice.element_size to let Gmsh mesh the domain");
  }
  const std::filesystem::path file(r.string(keys::file.name));
  c.mesh_file = file.is_absolute() || case_dir.empty() ? file : case_dir / file;
  c.lattice_origin = origin_of(r, keys::file.name);
  // Beside a .geo, the size Gmsh meshes it at (coarser or finer than its own).
  std::optional<double> geo_size;
  if (r.has(keys::element_size.name)) {
    geo_size = r.number(keys::element_size.name);
    require_positive(r, keys::element_size.name, *geo_size);
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (extension != ".geo")
      r.fail(keys::element_size.name,
             fmt::format("'{}' is a mesh already: an element size re-meshes a .geo only (remove "
                         "lattice.element_size, or give the .geo the mesh was made from)",
                         file.string()));
  }
  try {
    c.mesh = std::make_shared<const MeshLattice>(read_gmsh_mesh(c.mesh_file, geo_size.value_or(0.0)));
  } catch (const MeshError& e) {
    r.fail(keys::file.name, e.what());
  }
  c.mesh_geo_size = geo_size;
  const auto& position = c.mesh->triangulation.position;
  Vec2 lo = position.front(), hi = position.front();
  for (const Vec2 p : position) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  c.lower_left = lo;
  c.length = hi.x - lo.x;
  c.height = hi.y - lo.y;
  c.spacing = c.mesh->mean_edge_length;
}

/// Its element size or file (absolute) into the resolved case's [lattice].
void write_mesh_lattice(toml::table& lattice, const CaseSpec& c) {
  // Absolute: the resolved case sits in the output folder, not beside the case.
  if (c.mesh_element_size)
    lattice.insert(keys::element_size.name, *c.mesh_element_size);
  else
    lattice.insert(keys::file.name, std::filesystem::absolute(c.mesh_file).lexically_normal().string());
  if (c.mesh_geo_size) lattice.insert(keys::element_size.name, *c.mesh_geo_size);
}

/// The mesh file's triangles, or Gmsh's mesh of the [domain] or [plate]'s rectangle.
Triangulation build_case_mesh_lattice(const CaseSpec& spec) {
  if (spec.mesh) return spec.mesh->triangulation;
  const DomainBoundary boundary = case_domain_boundary(spec);
  // Gmsh's triangles are about equilateral at the target size.
  const double nodes = domain_area(boundary) / (0.5 * std::sqrt(3.0) * *spec.spacing * *spec.spacing);
  require_memory_for(!(nodes <= 1e18) ? ~0ull : static_cast<std::uint64_t>(nodes), spec);  // nan too
  return mesh_domain(boundary, *spec.mesh_element_size, 0x3ffffff0ull).triangulation;
}

}  // namespace

const LatticePart mesh_lattice_part{read_mesh_lattice, write_mesh_lattice, build_case_mesh_lattice};

}  // namespace latdem::io
