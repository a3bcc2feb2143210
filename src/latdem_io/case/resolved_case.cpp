#include "latdem_io/case/resolved_case.hpp"

#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/parts/initial_velocity_part.hpp"
#include "latdem_io/parts/lattice_part.hpp"
#include "latdem_io/parts/load_part.hpp"
#include "latdem_io/parts/wall_part.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <sstream>

namespace latdem::io {

toml::array toml_point(Vec2 p) {
  return toml::array{p.x, p.y};
}

toml::array toml_rows(const std::vector<double>& t, const std::vector<double>& v) {
  toml::array out;
  for (std::size_t k = 0; k < t.size(); ++k) out.push_back(toml::array{t[k], v[k]});
  return out;
}

namespace {

std::string_view edge_name(LatticeEdge e) {
  switch (e) {
    case LatticeEdge::left:
      return "left";
    case LatticeEdge::right:
      return "right";
    case LatticeEdge::bottom:
      return "bottom";
    case LatticeEdge::top:
      return "top";
  }
  return "?";
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

/// toml++ writes every float with 17 significant digits (0.33 becomes
/// 0.33000000000000002). The shortest text that reads back to the same
/// double (std::to_chars) says the same and is what the user wrote. Strings
/// and comments are copied as they are.
std::string with_shortest_floats(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::size_t k = 0;
  const auto copy_until = [&](std::string_view end, std::size_t from) {
    const std::size_t stop = text.find(end, from);
    const std::size_t next = stop == std::string_view::npos ? text.size() : stop + end.size();
    out.append(text.substr(k, next - k));
    k = next;
  };
  while (k < text.size()) {
    const char c = text[k];
    if (text.substr(k, 3) == "\"\"\"" || text.substr(k, 3) == "'''") {
      copy_until(text.substr(k, 3), k + 3);
    } else if (c == '\'') {
      copy_until("'", k + 1);
    } else if (c == '"') {
      std::size_t e = k + 1;
      while (e < text.size() && text[e] != '"') e += text[e] == '\\' ? 2 : 1;
      copy_until("\"", std::min(e, text.size()));
    } else if (c == '#') {
      copy_until("\n", k);
    } else if ((is_digit(c) || (c == '-' && k + 1 < text.size() && is_digit(text[k + 1]))) &&
               (k == 0 || std::strchr(" \t=[,", text[k - 1]) != nullptr)) {
      std::size_t e = k;
      while (e < text.size() && (std::isalnum(static_cast<unsigned char>(text[e])) || std::strchr(".+-_", text[e])))
        ++e;
      const std::string_view token = text.substr(k, e - k);
      double value = 0.0;
      const auto parsed = std::from_chars(token.data(), token.data() + token.size(), value);
      const bool is_float =
          token.find_first_of(".eE") != std::string_view::npos && token.find_first_of("_xob") == std::string_view::npos;
      if (is_float && parsed.ec == std::errc() && parsed.ptr == token.data() + token.size()) {
        std::array<char, 32> buffer{};
        const auto written = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
        const std::string_view shortest(buffer.data(), static_cast<std::size_t>(written.ptr - buffer.data()));
        out.append(shortest);
        if (shortest.find_first_of(".e") == std::string_view::npos) out.append(".0");  // stays a TOML float
      } else {
        out.append(token);
      }
      k = e;
    } else {
      out.push_back(c);
      ++k;
    }
  }
  return out;
}

/// One [[domain.parts]] as the case file writes it.
toml::table domain_part(const DomainPrimitive& p) {
  toml::table t;
  switch (p.kind) {
    case DomainPrimitive::Kind::polygon: {
      toml::array vertices;
      for (const Vec2 v : p.vertices) vertices.push_back(toml_point(v));
      t.insert(keys::part_kind.name, "polygon");
      t.insert(keys::part_vertices.name, std::move(vertices));
      break;
    }
    case DomainPrimitive::Kind::rectangle:
      t.insert(keys::part_kind.name, "rectangle");
      t.insert(keys::part_min.name, toml_point(p.min));
      t.insert(keys::part_max.name, toml_point(p.max));
      break;
    case DomainPrimitive::Kind::disc:
      t.insert(keys::part_kind.name, "disc");
      t.insert(keys::part_centre.name, toml_point(p.centre));
      t.insert(keys::part_radius.name, p.radius);
      break;
    case DomainPrimitive::Kind::notch:
      t.insert(keys::part_kind.name, "notch");
      t.insert(keys::part_from.name, toml_point(p.from));
      t.insert(keys::part_to.name, toml_point(p.to));
      t.insert(keys::part_width.name, p.width);
      break;
  }
  t.insert(keys::part_cut.name, p.cut);
  return t;
}

}  // namespace

std::string resolved_case_toml(const CaseSpec& c, const BuiltCase& b) {
  toml::table root;
  if (!c.title.empty()) root.insert(keys::title.name, c.title);
  root.insert(keys::solver.name, case_name(kSolverNames, c.solver));
  if (c.domain || c.mesh) {
    root.insert(keys::plate.name, toml::table{{keys::thickness.name, c.thickness}});
  }
  if (c.domain) {
    toml::array parts;
    for (const DomainPrimitive& p : c.domain->parts) parts.push_back(domain_part(p));
    root.insert(keys::domain.name, toml::table{{keys::parts.name, std::move(parts)}});
  } else if (!c.mesh) {
    root.insert(
        keys::plate.name,
        toml::table{{keys::length.name, c.length}, {keys::height.name, c.height}, {keys::thickness.name, c.thickness}});
  }
  toml::table lattice;
  lattice.insert(keys::lattice_kind.name, case_name(kLatticeKindNames, c.lattice_kind));
  if (is_triangulated(c))
    lattice_part(c).write(lattice, c);
  else if (c.subdivisions)
    lattice.insert(keys::subdivisions.name, *c.subdivisions);
  else
    lattice.insert(keys::spacing.name, *c.spacing);
  if (c.rows) lattice.insert(keys::rows.name, *c.rows);
  if (c.bands) lattice.insert(keys::bands.name, *c.bands);
  lattice.insert(keys::boundary.name, case_name(kBoundaryNames, c.boundary));
  root.insert(keys::lattice.name, std::move(lattice));
  root.insert(keys::material.name, toml::table{{keys::youngs_modulus.name, c.material.youngs_modulus},
                                               {keys::poisson_ratio.name, c.material.poisson_ratio},
                                               {keys::density.name, c.material.density},
                                               {keys::plane.name, case_name(kPlaneNames, c.material.plane)}});
  root.insert(keys::springs.name, toml::table{{keys::model.name, std::string(spring_model_name(c.spring_model))},
                                              {keys::kinematics.name, case_name(kKinematicsNames, c.kinematics)}});
  // The step actually used, whatever the case asked for ("auto" included).
  root.insert(keys::time.name,
              toml::table{{keys::dt.name, b.setup.dt}, {keys::steps.name, b.steps}, {keys::damping.name, c.damping}});
  if (c.fracture.enabled) {
    const StrengthSpec& st = c.fracture.strength;
    toml::table f;
    const bool factor = c.fracture.fracture_energy && c.fracture.softening == Softening::none;
    if (!factor) f.insert(c.fracture.tensile ? keys::tensile_strength.name : keys::strength.name, st.mean);
    if (c.fracture.fracture_energy) f.insert(keys::fracture_energy.name, *c.fracture.fracture_energy);
    if (c.fracture.softening != Softening::none) {
      f.insert(keys::softening.name, case_name(kSofteningNames, c.fracture.softening));
      if (c.fracture.softening_length) f.insert(keys::softening_length.name, *c.fracture.softening_length);
      if (c.solver == Solver::statics && c.spring_model == SpringModel::triangle_springs)
        f.insert(keys::teeth.name, c.fracture.teeth.value_or(FractureSpec::kDefaultTeeth));
    }
    const RuptureCriterion criterion = rupture_criterion(c.fracture, c.spring_model == SpringModel::triangle_springs);
    if (c.fracture.criterion || criterion != RuptureCriterion::spring)
      f.insert(keys::criterion.name, case_name(kCriterionNames, criterion));
    if (c.fracture.compressive_strength) {
      f.insert(keys::compressive_strength.name, *c.fracture.compressive_strength);
      f.insert(keys::friction_angle.name, c.fracture.friction_angle);
    }
    f.insert(keys::distribution.name, case_name(kDistributionNames, st.distribution));
    switch (st.distribution) {
      case StrengthDistribution::homogeneous:
        break;
      case StrengthDistribution::gaussian:
        f.insert(keys::alpha.name, st.alpha);
        // With a fracture energy the deviation is alpha/2 of the factor, not a key.
        if (!factor) f.insert(keys::standard_deviation.name, st.standard_deviation);
        break;
      case StrengthDistribution::weibull:
        f.insert(keys::weibull_modulus.name, st.weibull_modulus);
        break;
    }
    f.insert(keys::fracture_seed.name, static_cast<std::int64_t>(st.seed));
    root.insert(keys::fracture.name, std::move(f));
  }
  if (!c.defects.empty()) {
    toml::array defects;
    for (const auto& d : c.defects) {
      switch (d.kind) {
        case DefectSpec::Kind::hole:
          defects.push_back(toml::table{{keys::defect_kind.name, "hole"},
                                        {keys::defect_centre.name, toml_point(d.centre)},
                                        {keys::defect_radius.name, d.radius}});
          break;
        case DefectSpec::Kind::slit:
          defects.push_back(toml::table{{keys::defect_kind.name, "slit"},
                                        {keys::defect_from.name, toml_point(d.from)},
                                        {keys::defect_to.name, toml_point(d.to)}});
          break;
        case DefectSpec::Kind::weak_zone: {
          toml::table t{{keys::defect_kind.name, "weak_zone"}, {keys::defect_factor.name, d.factor}};
          if (d.box)
            t.insert(keys::defect_box.name,
                     toml::table{{"min", toml_point(d.box_min)}, {"max", toml_point(d.box_max)}});
          else
            t.insert(keys::defect_circle.name, toml::table{{keys::defect_centre.name, toml_point(d.centre)},
                                                           {keys::defect_radius.name, d.radius}});
          defects.push_back(std::move(t));
          break;
        }
      }
    }
    root.insert(keys::defects.name, std::move(defects));
  }
  if (!c.node_sets.empty()) {
    toml::table sets;
    for (const auto& s : c.node_sets) {
      switch (s.kind) {
        case NodeSetSpec::Kind::edge:
          sets.insert(s.name, std::string(edge_name(s.edge)));
          break;
        case NodeSetSpec::Kind::all:
          sets.insert(s.name, "all");
          break;
        case NodeSetSpec::Kind::box:
          sets.insert(
              s.name,
              toml::table{{"box", toml::table{{"min", toml_point(s.box_min)}, {"max", toml_point(s.box_max)}}}});
          break;
        case NodeSetSpec::Kind::circle:
          sets.insert(s.name,
                      toml::table{{"circle", toml::table{{"centre", toml_point(s.centre)}, {"radius", s.radius}}}});
          break;
        case NodeSetSpec::Kind::boundary:
          sets.insert(s.name, "boundary");
          break;
        case NodeSetSpec::Kind::segment: {
          toml::table segment{{"from", toml_point(s.from)}, {"to", toml_point(s.to)}};
          if (s.tolerance > 0.0) segment.insert("tolerance", s.tolerance);
          sets.insert(s.name, toml::table{{"segment", std::move(segment)}});
          break;
        }
        case NodeSetSpec::Kind::arc: {
          toml::table arc{{"centre", toml_point(s.centre)},
                          {"radius", s.radius},
                          {"from_degrees", s.from_degrees},
                          {"to_degrees", s.to_degrees}};
          if (s.tolerance > 0.0) arc.insert("tolerance", s.tolerance);
          sets.insert(s.name, toml::table{{"arc", std::move(arc)}});
          break;
        }
      }
    }
    root.insert(keys::node_sets.name, std::move(sets));
  }
  write_walls(root, c);
  write_initial_velocities(root, c);
  write_loads(root, c);
  if (!c.probes.empty()) {
    toml::array probes;
    for (const auto& p : c.probes)
      probes.push_back(
          toml::table{{keys::probe_name.name, p.name}, {keys::at.name, toml_point(p.at)}, {keys::on.name, p.on}});
    root.insert(keys::probes.name, std::move(probes));
  }
  if (c.stop.any()) {
    toml::table stop;
    if (c.stop.load_fraction) {
      stop.insert(keys::stop_load_fraction.name, *c.stop.load_fraction);
      stop.insert(keys::stop_wall.name, c.stop.wall);
    }
    if (c.stop.breaks) stop.insert(keys::stop_breaks.name, *c.stop.breaks);
    if (c.stop.crack_spans) stop.insert(keys::stop_crack_spans.name, true);
    root.insert(keys::stop.name, std::move(stop));
  }
  root.insert(keys::output.name,
              toml::table{{keys::dir.name, c.output_dir.string()},
                          {keys::history_interval.name, static_cast<double>(b.history_every) * b.setup.dt},
                          {keys::snapshot_interval.name, static_cast<double>(b.snapshot_every) * b.setup.dt},
                          {keys::vtu.name, c.write_vtu}});

  std::ostringstream out;
  out << "# latdem resolved case: the case as run, defaults filled in. SI units (m, kg, s, N, Pa).\n"
      << fmt::format("# source: {}\n", c.source.string())
      << (!b.hex_rows ? fmt::format("# lattice: {}, mean spacing L = {:.10g} m, {} particles, {} springs, {} "
                                    "triangles\n",
                                    lattice_kind_name(c.lattice_kind), b.spacing, b.counts.nodes, b.counts.springs,
                                    b.counts.triangles)
                      : fmt::format("# lattice: nx = {}, L = {:.10g} m, {} rows, {} particles, {} springs, {} "
                                    "triangles\n",
                                    b.hex_rows->geometry.subdivisions, b.spacing, b.hex_rows->geometry.rows,
                                    b.counts.nodes, b.counts.springs, b.counts.triangles))
      << fmt::format("# stability bound dt_crit = {:.10g} s; dt = {:.10g} s ({:.4g} of it)\n", b.dt_bound, b.setup.dt,
                     b.setup.dt / b.dt_bound);
  for (const auto& p : b.probes) {
    out << fmt::format("# probe {}: node {} at ({:.10g}, {:.10g}) m\n", p.name, p.node, p.position.x, p.position.y);
  }
  std::ostringstream body;
  body << toml::toml_formatter(root);
  out << "\n" << with_shortest_floats(body.str()) << "\n";
  return out.str();
}

}  // namespace latdem::io
