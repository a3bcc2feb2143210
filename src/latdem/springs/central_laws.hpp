#pragma once
// The laws of a central connection element as every force pass calls them:
// its intact law, its rupture criterion and its law once broken, in one
// type per law, over the number type (double for one slot, simd::v8 for
// eight, core/lanes.hpp), as HOOMD-blue's bond evaluators are one type that
// its CPU and GPU loops instantiate. The passes (dem/spring_forces.cpp,
// dem/spring_runs.cpp, dem/indexed_springs.cpp) are templates over the law
// and are compiled for every law LATDEM_CENTRAL_LAWS lists; a model's law
// is SpringLawParameters::central_law, set from its row of the spring-model
// table (springs/spring_model.cpp).
//
// A law is a class template Law<T> with
//   static Law load<kRupture>(params, get)  its parameters for a slot (or
//       eight): get(params.field) for each field it reads, the rupture's
//       only where springs can break;
//   T force(T h), T energy(T h)             intact, for elongation h, m;
//   auto breaks(T h)                        whether an intact spring at h
//       breaks (a bool, or a lane mask for eight);
//   T force(T h, T broken), T energy(...)   across rupture, broken 0 or 1;
//   T released_energy(T h_before, T h)      what a break within a step
//       takes with it, so that velocity Verlet's energy balance closes.
// Each written in core/lanes.hpp's exact primitives, so one slot and eight
// give the same bits.
#include <stdexcept>
#include <type_traits>

#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/springs/spring_laws.hpp"

namespace latdem {

/// The paper's central spring (Eqs. 4, 25-27): F = K h; it breaks, once and
/// for ever, when its tension K h reaches its capacity R; broken, it pushes
/// back in compression only (re-contact).
template <class T>
struct BrittleLinearSpring {
  T stiffness;  ///< K, N/m
  T capacity;   ///< R, N; zero where springs cannot break

  /// p: the SpringLawParameters (springs/spring_law_parameters.hpp).
  template <bool kRupture, class Parameters, class Get>
  [[gnu::always_inline]] static BrittleLinearSpring load(const Parameters& p, Get&& get) {
    if constexpr (kRupture) {
      return {get(p.stiffness_normal), get(p.capacity)};
    } else {
      return {get(p.stiffness_normal), T{}};
    }
  }
  [[nodiscard]] constexpr T force(T h) const { return LinearSpring<T>{stiffness}.force(h); }
  [[nodiscard]] constexpr T energy(T h) const { return LinearSpring<T>{stiffness}.energy(h); }
  [[nodiscard]] constexpr auto breaks(T h) const { return TensileRupture<T>{capacity}.breaks(force(h)); }
  [[nodiscard]] constexpr T force(T h, T broken) const { return RupturedSpring<T>{stiffness, broken}.force(h); }
  [[nodiscard]] constexpr T energy(T h, T broken) const { return RupturedSpring<T>{stiffness, broken}.energy(h); }
  [[nodiscard]] constexpr T released_energy(T h_before, T h) const {
    return latdem::released_energy(stiffness, h_before, h);
  }
};

/// Every central law the passes are compiled for: X(type, CentralLaw name).
/// A new law is its type above and its line here.
#define LATDEM_CENTRAL_LAWS(X) X(BrittleLinearSpring, brittle_linear)

#define LATDEM_CENTRAL_LAW_NAME(LAW, NAME) NAME,
enum class CentralLaw { LATDEM_CENTRAL_LAWS(LATDEM_CENTRAL_LAW_NAME) };
#undef LATDEM_CENTRAL_LAW_NAME

/// f(std::type_identity<Law<T>>{}) for the type of `law`: how a pass that is
/// a template (not vector versions of named functions) picks its law.
template <class T, class F>
decltype(auto) with_central_law(CentralLaw law, F&& f) {
  switch (law) {
#define LATDEM_CENTRAL_LAW_CASE(LAW, NAME) \
  case CentralLaw::NAME:                   \
    return f(std::type_identity<LAW<T>>{});
    LATDEM_CENTRAL_LAWS(LATDEM_CENTRAL_LAW_CASE)
#undef LATDEM_CENTRAL_LAW_CASE
  }
  throw std::logic_error("unknown central law");
}

}  // namespace latdem
