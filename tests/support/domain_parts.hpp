#pragma once
// A specimen's primitives (domain.hpp) built in one line each, for tests.
#include <string>
#include <utility>
#include <vector>

#include "latdem/lattice/domain.hpp"

namespace latdem::test {

inline DomainPrimitive rectangle(Vec2 min, Vec2 max, bool cut = false, std::string name = "rectangle") {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::rectangle;
  p.cut = cut;
  p.min = min;
  p.max = max;
  p.name = std::move(name);
  return p;
}

inline DomainPrimitive disc(Vec2 centre, double radius, bool cut = false, std::string name = "disc") {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::disc;
  p.cut = cut;
  p.centre = centre;
  p.radius = radius;
  p.name = std::move(name);
  return p;
}

/// A notch is always cut.
inline DomainPrimitive notch(Vec2 from, Vec2 to, double width, std::string name = "notch") {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::notch;
  p.cut = true;
  p.from = from;
  p.to = to;
  p.width = width;
  p.name = std::move(name);
  return p;
}

inline DomainPrimitive polygon(std::vector<Vec2> vertices, bool cut = false, std::string name = "polygon") {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::polygon;
  p.cut = cut;
  p.vertices = std::move(vertices);
  p.name = std::move(name);
  return p;
}

}  // namespace latdem::test
