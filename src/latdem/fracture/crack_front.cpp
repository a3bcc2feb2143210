#include "latdem/fracture/crack_front.hpp"

#include <cmath>
#include <vector>

namespace latdem {
namespace {

/// The active crack each crack is part of now, by id.
std::vector<CrackId> active_roots(const CrackTracker& tracker) {
  const auto cracks = tracker.cracks();
  std::vector<CrackId> root(cracks.size());
  // A merge keeps the lower id: a crack's root is resolved before it.
  for (std::size_t k = 0; k < cracks.size(); ++k)
    root[k] = cracks[k].merged_into == kNoCrack ? static_cast<CrackId>(k) : root[cracks[k].merged_into];
  return root;
}

struct ReachPoint {
  double time = 0.0;
  double reach = 0.0;
};

/// The reach after each of crack id's breaks (with those of the cracks it absorbed), in break order.
std::vector<ReachPoint> reach_history(const CrackTracker& tracker, CrackId id) {
  const std::vector<CrackId> root = active_roots(tracker);
  std::vector<ReachPoint> out;
  Vec2 first{};
  double reach = 0.0;
  for (const TipSample& s : tracker.samples()) {
    if (s.crack == kNoCrack || root[s.crack] != id) continue;
    if (out.empty()) first = s.position;
    reach = std::max(reach, norm(s.position - first));
    out.push_back({s.time, reach});
  }
  return out;
}

}  // namespace

std::optional<CrackFrontSpeed> crack_front_speed(const CrackTracker& tracker, CrackId id, double shortest_reach) {
  const std::vector<ReachPoint> history = reach_history(tracker, id);
  if (history.empty()) return std::nullopt;
  const double final_reach = history.back().reach;
  if (!(final_reach >= shortest_reach) || final_reach <= 0.0) return std::nullopt;
  // Least squares of reach on time over the middle of the run, about the means.
  double st = 0.0, sr = 0.0;
  std::size_t n = 0;
  double t0 = history.front().time, t10 = -1.0, t90 = t0;
  for (const ReachPoint& p : history) {
    if (p.reach < 0.1 * final_reach || p.reach > 0.9 * final_reach) continue;
    if (t10 < 0.0) t10 = p.time;
    st += p.time;
    sr += p.reach;
    ++n;
    t90 = p.time;
  }
  if (n < 3 || !(t90 > t10)) return std::nullopt;  // all at one time: no speed to fit
  const double mt = st / static_cast<double>(n), mr = sr / static_cast<double>(n);
  double stt = 0.0, str = 0.0;
  for (const ReachPoint& p : history) {
    if (p.reach < 0.1 * final_reach || p.reach > 0.9 * final_reach) continue;
    stt += (p.time - mt) * (p.time - mt);
    str += (p.time - mt) * (p.reach - mr);
  }
  if (!(stt > 0.0)) return std::nullopt;
  return CrackFrontSpeed{id, str / stt, final_reach, t90 - t0, n};
}

CrackId longest_reaching_crack(const CrackTracker& tracker) {
  // One pass over the breaks, each crack's reach from its own first break.
  const std::vector<CrackId> root = active_roots(tracker);
  std::vector<Vec2> first(root.size());
  std::vector<double> reach(root.size(), -1.0);
  for (const TipSample& s : tracker.samples()) {
    if (s.crack == kNoCrack) continue;
    const CrackId r = root[s.crack];
    if (reach[r] < 0.0) {
      first[r] = s.position;
      reach[r] = 0.0;
    }
    reach[r] = std::max(reach[r], norm(s.position - first[r]));
  }
  CrackId best = kNoCrack;
  for (std::size_t k = 0; k < reach.size(); ++k)
    if (reach[k] >= 0.0 && (best == kNoCrack || reach[k] > reach[best])) best = static_cast<CrackId>(k);
  return best;
}

}  // namespace latdem
