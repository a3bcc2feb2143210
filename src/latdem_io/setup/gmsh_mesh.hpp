#pragma once
// Gmsh meshes as lattices: the nodes and first-order triangles of a 2D Gmsh
// mesh, read from a file (.msh, or a .geo that Gmsh meshes) or generated from
// a domain's boundary at a target element size, with the mesh's physical
// groups as named node sets. Gmsh (libgmsh, 4.8) does the reading and the
// meshing; it is global state, so every call holds one process-wide lock,
// initializes Gmsh and finalizes it again, and Gmsh prints nothing.
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/lattice/domain.hpp"
#include "latdem/lattice/triangulation.hpp"

namespace latdem {

/// A Gmsh mesh as a lattice: its corner nodes and 3-node triangles (renumbered by band, see
/// renumbered_by_band, with band_width = the mean edge length), and its physical groups
/// (of any dimension: points, curves, surfaces) as named node sets, node ids in the new numbering, sorted.
struct MeshLattice {
  Triangulation triangulation;
  std::map<std::string, std::vector<NodeId>>
      node_groups;                // physical name -> nodes; an unnamed group is "dim:tag", e.g. "1:3"
  double mean_edge_length = 0.0;  // m
};

/// Thrown for every mesh problem; what() names the file and says what is wrong and what is allowed.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads a .msh (any version Gmsh 4.8 reads, ASCII or binary) or meshes a .geo in 2D.
/// Refuses: a missing/unreadable file; a file Gmsh cannot parse or that is truncated; a mesh that is
/// not 2D (3D elements, or nodes off one plane z = const); no triangles; quadrangles or second-order
/// elements (say how to get first-order triangles: Mesh.ElementOrder = 1, no Recombine); nodes that no
/// triangle uses are dropped (points used only by physical groups of points keep their group only if the
/// node is in a triangle; say nothing for unused geometry points).
///
/// In detail, MeshError (its message starting "mesh file '<file>'") for: a path that does not exist,
/// is not a regular file or cannot be opened; an extension other than .msh or .geo (any case); a
/// file Gmsh cannot parse (Gmsh's own error, e.g. "line 3: syntax error", in the message) or that
/// ends before its data do (Gmsh: "Could not read nodes" / "Could not read elements"; a file cut
/// after its last element, missing only "$EndElements", is complete and read); a .geo with volumes
/// (3D) or without surfaces, or one Gmsh fails to mesh; 3D elements (tetrahedra, hexahedra, prisms,
/// pyramids); triangle nodes whose z differs by more than 1e-10 of the mesh's in-plane extent;
/// quadrangles or other 2D elements that are not 3-node triangles; elements of order above 1; no
/// triangles at all; a triangle of zero area (in x, y); an edge shared by more than two triangles
/// (overlapping surfaces). Triangles with the same three nodes (a .msh v2 file writes a surface's
/// triangles once per physical group) count once. A physical group whose nodes are all dropped (a
/// physical point at a node no triangle uses) stays, empty. Groups of different dimensions with the
/// same name are joined. A .geo is meshed as mesh_domain does (one thread, its own options kept).
/// Positions are the file's x and y, in metres. `element_size` > 0 (m): a .geo is meshed at that
/// size everywhere (Mesh.MeshSizeMin = Mesh.MeshSizeMax = it, the sizes its points give ignored),
/// to coarsen or refine it from the case; MeshError for a .msh, which is meshed already.
MeshLattice read_gmsh_mesh(const std::filesystem::path& file, double element_size = 0.0);

/// Meshes a domain's boundary loops (DomainBoundary from domain.hpp: each outer loop counter-clockwise
/// followed by its clockwise holes) with Gmsh's 2D mesher at a target element size (m), first-order
/// triangles, deterministic (one thread, a fixed algorithm, named in the comment). Refuses a size that
/// is not finite and positive or one that would give more than `max_nodes` nodes (estimate from
/// area / size^2 before meshing).
///
/// The algorithm is Gmsh's Frontal-Delaunay (Mesh.Algorithm = 6) on one thread with Gmsh's fixed
/// random seed (Mesh.RandomSeed = 1), so two calls give bitwise the same lattice. Every loop vertex
/// is a node (vertices at one position are one node) with the element size as its mesh size, and
/// Mesh.MeshSizeMax = the element size; loop edges longer than that are cut into pieces of about
/// the size. node_groups holds "boundary": every node on a loop.
/// The node estimate is that of equilateral triangles of side h, 2 A / (sqrt(3) h^2) + P / (2 h)
/// + (number of loop vertices), A the area and P the perimeter of the loops.
/// MeshError (its message starting "mesh_domain:") for: an element size that is not finite and
/// positive; no loops; a loop with fewer than 3 vertices, a non-finite vertex or an edge of zero
/// length; a first loop that is not counter-clockwise; loops enclosing no area; an estimate above
/// max_nodes (the message says the smallest element size allowed); a failure of Gmsh's mesher.
MeshLattice mesh_domain(const DomainBoundary& boundary, double element_size, std::uint64_t max_nodes);

/// The nodes of a named group; MeshError naming the group and listing the known names when unknown.
const std::vector<NodeId>& mesh_node_group(const MeshLattice& mesh, const std::string& name);

}  // namespace latdem
