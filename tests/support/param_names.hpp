#pragma once
// How parameterised tests print the engine's enums: by their case-file
// names, not as bytes ("GetParam() = 4-byte object <01-00 00-00>").
#include <ostream>
#include <string>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

inline std::string kinematics_label(Kinematics k) {
  return k == Kinematics::small ? "small" : "finite";
}

// Found by argument-dependent lookup: gtest calls PrintTo for GetParam().
inline void PrintTo(Kinematics k, std::ostream* os) {
  *os << kinematics_label(k);
}
inline void PrintTo(SpringModel m, std::ostream* os) {
  *os << spring_model_name(m);
}

}  // namespace latdem
