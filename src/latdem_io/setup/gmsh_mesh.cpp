// Gmsh meshes through the shared module liblatdem_gmsh.so (gmsh_module.cpp),
// loaded the first time a case needs one, so that a latdem process that reads
// no mesh never loads libgmsh and its many libraries.
#include "latdem_io/setup/gmsh_mesh.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

namespace latdem {
namespace {

using ReadMesh = bool (*)(const std::filesystem::path*, double, MeshLattice*, std::string*) noexcept;
using MeshDomain = bool (*)(const DomainBoundary*, double, std::uint64_t, double, double, MeshLattice*,
                            std::string*) noexcept;

struct GmshModule {
  ReadMesh read_mesh = nullptr;
  MeshDomain mesh_domain = nullptr;
  std::string failure;  ///< why it could not be loaded, if it could not
};

/// Where the module may be, in order: $LATDEM_GMSH_MODULE; beside an
/// installed binary (PREFIX/bin/latdem -> PREFIX/lib/latdem); the install
/// prefix latdem was configured with; the build tree it was built in.
std::vector<std::filesystem::path> module_candidates() {
  std::vector<std::filesystem::path> candidates;
  if (const char* given = std::getenv("LATDEM_GMSH_MODULE"); given != nullptr && *given != '\0')
    candidates.emplace_back(given);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / LATDEM_GMSH_MODULE_RELATIVE);
  candidates.emplace_back(LATDEM_GMSH_MODULE_INSTALLED);
  candidates.emplace_back(LATDEM_GMSH_MODULE_BUILT);
  return candidates;
}

const GmshModule& gmsh_module() {
  static const GmshModule module = [] {
    GmshModule m;
    std::string tried;
    for (const auto& path : module_candidates()) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) {
        tried += "\n  " + path.string() + " (not there)";
        continue;
      }
      // RTLD_LOCAL: Gmsh's symbols stay out of the process's namespace.
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        tried += "\n  " + path.string() + " (" + dlerror() + ")";
        continue;
      }
      m.read_mesh = reinterpret_cast<ReadMesh>(dlsym(handle, "latdem_gmsh_read_mesh"));
      m.mesh_domain = reinterpret_cast<MeshDomain>(dlsym(handle, "latdem_gmsh_mesh_domain"));
      if (m.read_mesh != nullptr && m.mesh_domain != nullptr) return m;
      tried += "\n  " + path.string() + " (not latdem's Gmsh module)";
    }
    m.failure = "latdem's Gmsh module (" + std::string(LATDEM_GMSH_MODULE_NAME) +
                ", which needs Debian's libgmsh-dev) was not found; looked at:" + tried +
                "\n  (set LATDEM_GMSH_MODULE to its path)";
    return m;
  }();
  return module;
}

}  // namespace

MeshLattice read_gmsh_mesh(const std::filesystem::path& file, double element_size) {
  const GmshModule& module = gmsh_module();
  if (module.read_mesh == nullptr) throw MeshError("mesh file '" + file.string() + "': " + module.failure);
  MeshLattice mesh;
  std::string error;
  if (!module.read_mesh(&file, element_size, &mesh, &error)) throw MeshError(error);
  return mesh;
}

MeshLattice mesh_domain(const DomainBoundary& boundary, double element_size, std::uint64_t max_nodes) {
  const GmshModule& module = gmsh_module();
  if (module.mesh_domain == nullptr) throw MeshError("mesh_domain: " + module.failure);
  MeshLattice mesh;
  std::string error;
  if (!module.mesh_domain(&boundary, element_size, max_nodes, domain_area(boundary), domain_perimeter(boundary), &mesh,
                          &error))
    throw MeshError(error);
  return mesh;
}

const std::vector<NodeId>& mesh_node_group(const MeshLattice& mesh, const std::string& name) {
  const auto found = mesh.node_groups.find(name);
  if (found != mesh.node_groups.end()) return found->second;
  std::string known;
  for (const auto& [group, nodes] : mesh.node_groups) known += (known.empty() ? "" : ", ") + ("'" + group + "'");
  throw MeshError("the mesh has no physical group '" + name + "'; " +
                  (known.empty() ? std::string("it has no physical groups") : "its groups are " + known) +
                  " (an unnamed group is named dim:tag, e.g. 1:3)");
}

}  // namespace latdem
