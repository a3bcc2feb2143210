#include "latdem_mpi/mpi_domain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace latdem::mpi {

namespace {

/// Message tags, one per kind of message, so that no two kinds in flight at
/// once can be matched for each other (a kind of two fields takes two).
enum Tag : int {
  kHalo = 0,  // u, then v
  kRegionHalo = 2,
  kUpperHalo = 4,  // v, then f
  kBrokenHalo = 6,
  kElementHalo = 7,
};

/// Doubles per break in the completion message: time, spring, force, energy
/// (a spring id is exact in a double).
constexpr std::size_t kBreakDoubles = 4;

int as_int(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("an MPI message of more than 2^31 elements");
  return static_cast<int>(n);
}

}  // namespace

BoundaryHalo boundary_halo(const LatticeModel& m, std::size_t b) {
  const BandSchedule& s = m.schedule;
  const NodeId cut = s.node_begin[b + 1];
  BoundaryHalo h{cut, cut, cut, cut};
  const auto touch = [&](NodeId n) {
    if (n < cut) {
      h.below_begin = std::min(h.below_begin, n);
    } else {
      h.above_end = std::max(h.above_end, static_cast<NodeId>(n + 1));
    }
  };
  for (std::size_t e = s.spring_last_row[b]; e < s.spring_begin[b + 1]; ++e) {
    touch(m.springs.node_i[e]);
    touch(m.springs.node_j[e]);
  }
  for (std::size_t t = s.triangle_last_row[b]; t < s.triangle_begin[b + 1]; ++t) {
    if (!m.area.empty())
      for (int k = 0; k < 3; ++k) touch(m.area.nodes[3 * t + static_cast<std::size_t>(k)]);
    if (!m.couplings.empty())
      for (int k = 0; k < 3; ++k) {
        const SpringId e = m.couplings.springs[3 * t + static_cast<std::size_t>(k)];
        touch(m.springs.node_i[e]);
        touch(m.springs.node_j[e]);
      }
  }
  return h;
}

namespace {

/// The springs of band `band`'s inside pass (both ends in the band, its
/// last row's too) that the triangle terms of crossing(boundary) read.
std::vector<SpringId> crossing_triangle_springs(const LatticeModel& m, std::size_t boundary, std::size_t band) {
  const BandSchedule& s = m.schedule;
  std::vector<SpringId> ids;
  const auto in_band = [&](NodeId n) { return n >= s.node_begin[band] && n < s.node_begin[band + 1]; };
  const auto take = [&](SpringId e) {
    if (in_band(m.springs.node_i[e]) && in_band(m.springs.node_j[e])) ids.push_back(e);
  };
  for (std::size_t t = s.triangle_last_row[boundary]; t < s.triangle_begin[boundary + 1]; ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (!m.area.empty()) take(m.area.springs[3 * t + k]);
      if (!m.couplings.empty()) take(m.couplings.springs[3 * t + k]);
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace

MpiDomain::MpiDomain(MPI_Comm comm, const LatticeModel& model, std::vector<NodeId> watched)
    : comm_(comm), watched_(std::move(watched)), watched_u_(watched_.size()) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (model.schedule.empty()) throw std::invalid_argument("this model has no bands to share among ranks");
  bands_ = model.schedule.bands();
  first_ = slab_bands(model.schedule, size_);
  node_begin_ = model.schedule.node_begin;
  spring_begin_ = model.schedule.spring_begin;
  find_halos(model);
}

MpiDomain::MpiDomain(MPI_Comm comm, const LatticeModel& window, const BandSchedule& whole, NodeId window_begin,
                     std::vector<NodeId> watched, std::vector<std::pair<std::uint64_t, std::uint64_t>> whole_springs)
    : comm_(comm),
      node_offset_(window_begin),
      window_(true),
      whole_springs_(std::move(whole_springs)),
      watched_(std::move(watched)),
      watched_u_(watched_.size()) {
  std::size_t held = 0;
  for (const auto& [first, end] : whole_springs_) {
    whole_springs_before_.push_back(held);
    held += end - first;
  }
  if (held != window.springs.size()) throw std::invalid_argument("a window's spring ranges must name its springs");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (whole.empty() || window.schedule.bands() != whole.bands())
    throw std::invalid_argument("a window's bands must be the whole lattice's");
  bands_ = whole.bands();
  first_ = slab_bands(whole, size_);
  node_begin_ = whole.node_begin;
  spring_begin_ = whole.spring_begin;
  if (window.schedule.node_begin[first_band()] + window_begin != node_begin_of(rank_) ||
      window.schedule.node_begin[end_band()] + window_begin != node_begin_of(rank_ + 1))
    throw std::invalid_argument("a rank's window must hold its slab");
  spring_offset_ = spring_begin_of(rank_) - window.schedule.spring_begin[first_band()];
  find_halos(window);
}

std::optional<std::size_t> MpiDomain::local_spring(std::uint64_t whole) const {
  if (whole_springs_.empty()) return static_cast<std::size_t>(whole);
  // The last range starting at or below it.
  const auto it = std::upper_bound(whole_springs_.begin(), whole_springs_.end(), whole,
                                   [](std::uint64_t w, const auto& range) { return w < range.first; });
  if (it == whole_springs_.begin()) return std::nullopt;
  const auto k = static_cast<std::size_t>(it - whole_springs_.begin()) - 1;
  if (whole >= whole_springs_[k].second) return std::nullopt;
  return whole_springs_before_[k] + static_cast<std::size_t>(whole - whole_springs_[k].first);
}

std::uint64_t MpiDomain::whole_spring(std::size_t local) const {
  if (whole_springs_.empty()) return local;
  // The last range whose first spring is at or below it in the window.
  const auto it = std::upper_bound(whole_springs_before_.begin(), whole_springs_before_.end(), local);
  const auto k = static_cast<std::size_t>(it - whole_springs_before_.begin()) - 1;
  return whole_springs_[k].first + (local - whole_springs_before_[k]);
}

void MpiDomain::find_halos(const LatticeModel& model) {
  if (first_band() > 0) below_ = boundary_halo(model, first_band() - 1);
  if (end_band() < bands_) above_ = boundary_halo(model, end_band() - 1);
  if (!model.springs.capacity.empty() && (!model.area.empty() || !model.couplings.empty())) {
    if (first_band() > 0) {
      flags_to_below_ = crossing_triangle_springs(model, first_band() - 1, first_band());
      flags_from_below_ = crossing_triangle_springs(model, first_band() - 1, first_band() - 1);
    }
    if (end_band() < bands_) {
      flags_to_above_ = crossing_triangle_springs(model, end_band() - 1, end_band() - 1);
      flags_from_above_ = crossing_triangle_springs(model, end_band() - 1, end_band());
    }
  }
  counts_.resize(static_cast<std::size_t>(size_));
  displacements_.resize(static_cast<std::size_t>(size_));
}

MpiDomain::MpiDomain(MPI_Comm comm, const BandSchedule& partition, std::span<const NodeId> element_nodes,
                     std::vector<NodeId> watched, std::optional<NodeId> window_begin)
    : comm_(comm),
      node_offset_(window_begin.value_or(0)),
      window_(window_begin.has_value()),
      watched_(std::move(watched)),
      watched_u_(watched_.size()) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (partition.empty()) throw std::invalid_argument("this lattice has no bands to share among ranks");
  bands_ = partition.bands();
  first_ = slab_bands(partition, size_);
  node_begin_ = partition.node_begin;
  spring_begin_.assign(bands_ + 1, 0);  // no springs: elements
  counts_.resize(static_cast<std::size_t>(size_));
  displacements_.resize(static_cast<std::size_t>(size_));
  std::vector<NodeId> rank_begin;  // of ranks 1, 2, ...: a particle's rank is how many it reaches
  for (int r = 1; r < size_; ++r) rank_begin.push_back(node_begin_of(r));
  const auto owner = [&](NodeId n) {
    return static_cast<int>(std::upper_bound(rank_begin.begin(), rank_begin.end(), n) - rank_begin.begin());
  };
  // Owners by the whole mesh's ids; the lists in this rank's.
  const auto [begin, end] = owned_nodes(rank_);
  // Rank r reads the u of every particle of every element with a particle of
  // its own; each side finds both lists from the same elements.
  std::vector<NodeId> lists[4];  // send below, receive below, send above, receive above
  int last_owner = 0;
  for (std::size_t e = 0; 3 * e < element_nodes.size(); ++e) {
    const NodeId* v = &element_nodes[3 * e];
    const NodeId lowest = std::min({v[0], v[1], v[2]}) + node_offset_;
    const int lo = owner(lowest);
    if (lo < last_owner) throw std::invalid_argument("elements not sorted by their lowest particle");
    last_owner = lo;
    int hi = lo;
    for (int k = 0; k < 3; ++k) hi = std::max(hi, owner(v[k] + node_offset_));
    if (hi > lo + 1) throw std::invalid_argument("an element spans more than two ranks' slabs");
    if (lo != rank_ && hi != rank_) continue;
    elements_.push_back(static_cast<std::uint32_t>(e));
    if (lo == hi) continue;
    // An element across the boundary between ranks lo and hi = lo + 1: each reads the other's particles.
    for (int k = 0; k < 3; ++k) {
      const bool mine = v[k] + node_offset_ >= begin && v[k] + node_offset_ < end;
      if (rank_ == hi) lists[mine ? 0 : 1].push_back(v[k]);
      if (rank_ == lo) lists[mine ? 2 : 3].push_back(v[k]);
    }
  }
  for (auto& l : lists) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  send_below_ = std::move(lists[0]);
  receive_below_ = std::move(lists[1]);
  send_above_ = std::move(lists[2]);
  receive_above_ = std::move(lists[3]);
}

void MpiDomain::exchange_element_halo(std::span<Vec2> u) {
  ++halo_rounds_;
  const double start = MPI_Wtime();
  std::vector<double>&out_below = element_out_below_, &out_above = element_out_above_;
  std::vector<double>&in_below = element_in_below_, &in_above = element_in_above_;
  in_below.resize(2 * receive_below_.size());
  in_above.resize(2 * receive_above_.size());
  const auto pack = [&](const std::vector<NodeId>& nodes, std::vector<double>& out) {
    out.clear();
    for (const NodeId n : nodes) out.insert(out.end(), {u[n].x, u[n].y});
  };
  pack(send_below_, out_below);
  pack(send_above_, out_above);
  requests_.clear();
  std::vector<MPI_Request>& requests = requests_;
  const auto post = [&](std::vector<double>& out, std::vector<double>& in, int peer) {
    if (!out.empty()) send(out.data(), as_int(out.size()), MPI_DOUBLE, peer, kElementHalo, requests.emplace_back());
    if (!in.empty())
      MPI_Irecv(in.data(), as_int(in.size()), MPI_DOUBLE, peer, kElementHalo, comm_, &requests.emplace_back());
  };
  if (rank_ > 0) post(out_below, in_below, rank_ - 1);
  if (rank_ + 1 < size_) post(out_above, in_above, rank_ + 1);
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  requests.clear();
  const auto unpack = [&](const std::vector<NodeId>& nodes, const std::vector<double>& in) {
    for (std::size_t k = 0; k < nodes.size(); ++k) u[nodes[k]] = {in[2 * k], in[2 * k + 1]};
  };
  unpack(receive_below_, in_below);
  unpack(receive_above_, in_above);
  halo_wait_s_ += MPI_Wtime() - start;
}

void MpiDomain::complete_watched(std::span<const Vec2> u) {
  const auto [begin, end] = owned_nodes(rank_);
  send_.clear();
  for (const NodeId n : watched_) {
    const bool mine = n >= begin && n < end;
    send_.push_back(mine ? u[n - node_offset_].x : 0.0);
    send_.push_back(mine ? u[n - node_offset_].y : 0.0);
  }
  sum_owned_terms(send_);
  for (std::size_t k = 0; k < watched_.size(); ++k) watched_u_[k] = {send_[2 * k], send_[2 * k + 1]};
}

NodeId MpiDomain::node_begin_of(int rank) const {
  return node_begin_[first_[static_cast<std::size_t>(rank)]];
}

std::size_t MpiDomain::spring_begin_of(int rank) const {
  return spring_begin_[first_[static_cast<std::size_t>(rank)]];
}

void MpiDomain::send(const void* data, int count, MPI_Datatype type, int peer, int tag, MPI_Request& request) {
  MPI_Isend(data, count, type, peer, tag, comm_, &request);
  int size = 0;
  MPI_Type_size(type, &size);
  neighbour_bytes_ += static_cast<std::uint64_t>(count) * static_cast<std::uint64_t>(size);
}

void MpiDomain::post_nodes(bool receive, std::initializer_list<std::span<Vec2>> fields, NodeId begin, NodeId end,
                           int peer, int tag) {
  if (end <= begin) return;
  const int count = as_int(2 * static_cast<std::size_t>(end - begin));
  for (const std::span<Vec2> field : fields) {
    double* data = &field[begin].x;
    MPI_Request& r = requests_.emplace_back();
    if (receive) {
      MPI_Irecv(data, count, MPI_DOUBLE, peer, tag, comm_, &r);
    } else {
      send(data, count, MPI_DOUBLE, peer, tag, r);
    }
    ++tag;
  }
}

void MpiDomain::start_halo(std::span<Vec2> u, std::span<Vec2> v) {
  ++halo_rounds_;
  requests_.clear();
  const auto post = [&](bool receive, NodeId begin, NodeId end, int peer) {
    post_nodes(receive, {u, v}, begin, end, peer, kHalo);
  };
  if (first_band() > 0) {
    post(true, below_.below_begin, below_.below_end, rank_ - 1);
    post(false, below_.above_begin, below_.above_end, rank_ - 1);
  }
  if (end_band() < bands_) {
    post(true, above_.above_begin, above_.above_end, rank_ + 1);
    post(false, above_.below_begin, above_.below_end, rank_ + 1);
  }
}

void MpiDomain::start_region_halo(std::span<double> region_h, const IndexedSprings& springs) {
  // Boundary b's crossing is computed by both its ranks: each sends the
  // part its own inside pass measured (below: D_hi(b); above: D_lo(b + 1)).
  const auto post = [&](bool receive, RegionPart part, int peer) {
    if (part.slots == 0) return;
    MPI_Request& r = requests_.emplace_back();
    double* data = region_h.data() + part.offset;
    if (receive) {
      MPI_Irecv(data, as_int(part.slots), MPI_DOUBLE, peer, kRegionHalo, comm_, &r);
    } else {
      send(data, as_int(part.slots), MPI_DOUBLE, peer, kRegionHalo, r);
    }
  };
  if (first_band() > 0) {
    post(true, region_below(springs, first_band() - 1), rank_ - 1);
    post(false, region_above(springs, first_band() - 1), rank_ - 1);
  }
  if (end_band() < bands_) {
    post(true, region_above(springs, end_band() - 1), rank_ + 1);
    post(false, region_below(springs, end_band() - 1), rank_ + 1);
  }
}

void MpiDomain::start_broken_halo(std::span<std::uint8_t> broken) {
  broken_ = broken;
  const auto post = [&](const std::vector<SpringId>& out, std::vector<std::uint8_t>& out_flags,
                        const std::vector<SpringId>& in, std::vector<std::uint8_t>& in_flags, int peer) {
    out_flags.resize(out.size());
    for (std::size_t k = 0; k < out.size(); ++k) out_flags[k] = broken[out[k]];
    in_flags.resize(in.size());
    if (!out.empty()) send(out_flags.data(), as_int(out.size()), MPI_BYTE, peer, kBrokenHalo, requests_.emplace_back());
    if (!in.empty())
      MPI_Irecv(in_flags.data(), as_int(in.size()), MPI_BYTE, peer, kBrokenHalo, comm_, &requests_.emplace_back());
  };
  if (first_band() > 0) post(flags_to_below_, flags_out_below_, flags_from_below_, flags_in_below_, rank_ - 1);
  if (end_band() < bands_) post(flags_to_above_, flags_out_above_, flags_from_above_, flags_in_above_, rank_ + 1);
}

void MpiDomain::start_broken_slot_halo(std::span<std::uint8_t> broken_slot, std::span<std::uint8_t> broken,
                                       const IndexedSprings& springs) {
  broken_slot_ = broken_slot;
  broken_ = broken;
  indexed_ = &springs;
  slots_in_.clear();
  const auto post = [&](std::size_t out_begin, std::size_t out_end, std::size_t in_begin, std::size_t in_end,
                        int peer) {
    if (out_end > out_begin)
      send(broken_slot.data() + out_begin, as_int(out_end - out_begin), MPI_BYTE, peer, kBrokenHalo,
           requests_.emplace_back());
    if (in_end > in_begin) {
      MPI_Irecv(broken_slot.data() + in_begin, as_int(in_end - in_begin), MPI_BYTE, peer, kBrokenHalo, comm_,
                &requests_.emplace_back());
      slots_in_.emplace_back(in_begin, in_end);
    }
  };
  const IndexedSprings& s = springs;
  // Boundary b's crossing reads D_hi(b), of inside(b), and D_lo(b + 1), of inside(b + 1).
  if (first_band() > 0) {
    const std::size_t g0 = first_band(), b = g0 - 1;
    post(s.band_begin[g0], s.inside_begin[g0], s.deferred_begin[b], s.crossing_begin[b], rank_ - 1);
  }
  if (end_band() < bands_) {
    const std::size_t b = end_band() - 1;
    post(s.deferred_begin[b], s.crossing_begin[b], s.band_begin[b + 1], s.inside_begin[b + 1], rank_ + 1);
  }
}

void MpiDomain::progress() {
  int done = 0;
  if (!requests_.empty()) MPI_Testall(static_cast<int>(requests_.size()), requests_.data(), &done, MPI_STATUSES_IGNORE);
  if (done != 0) requests_.clear();
}

void MpiDomain::finish_halo() {
  const double start = MPI_Wtime();
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  halo_wait_s_ += MPI_Wtime() - start;
  requests_.clear();
  if (indexed_ != nullptr) {
    for (const auto& [begin, end] : slots_in_)
      for (std::size_t k = begin; k < end; ++k) broken_[indexed_->spring_of_slot[k]] = broken_slot_[k];
    indexed_ = nullptr;
    broken_ = {};
    return;
  }
  if (broken_.empty()) return;
  for (std::size_t k = 0; k < flags_from_below_.size(); ++k) broken_[flags_from_below_[k]] = flags_in_below_[k];
  for (std::size_t k = 0; k < flags_from_above_.size(); ++k) broken_[flags_from_above_[k]] = flags_in_above_[k];
  broken_ = {};
}

void MpiDomain::complete_step(std::span<ForceWorkspace::Slot> slots, std::span<Vec2> band_reactions, std::size_t stride,
                              std::span<double> load_work_terms, std::span<const Vec2> u) {
  const double start = MPI_Wtime();
  // What rank r owns, in the order it is packed: its bands' inside slots,
  // its crossing slots (the boundary above each of its bands but the last
  // band's), its bands' reactions, its watched particles' u.
  const auto owned_slots = [&](int r, auto&& visit) {
    const std::size_t g0 = first_[static_cast<std::size_t>(r)], g1 = first_[static_cast<std::size_t>(r) + 1];
    for (std::size_t b = g0; b < g1; ++b) visit(slots[b]);
    for (std::size_t b = g0; b < g1 && b + 1 < bands_; ++b) visit(slots[bands_ + b]);
  };
  const auto owns_node = [&](int r, NodeId n) { return n >= node_begin_of(r) && n < node_begin_of(r + 1); };
  // Every rank's log names the breaks by the whole lattice's ids. A window's
  // own springs are the whole's less spring_offset, but its halo rows' are
  // not (their springs out of the window are missing between them), and the
  // triangles' elements may record a halo spring's break: each by its range.
  if (window_) {
    owned_slots(rank_, [&](ForceWorkspace::Slot& s) {
      for (SpringBreak& b : s.breaks) b.spring = static_cast<SpringId>(whole_spring(b.spring));
    });
  }
  send_.clear();
  owned_slots(rank_, [&](const ForceWorkspace::Slot& s) {
    send_.push_back(s.energy);
    send_.push_back(s.softening_dissipation);
    send_.push_back(static_cast<double>(s.breaks.size()));
    for (const SpringBreak& b : s.breaks) send_.insert(send_.end(), {b.time, double(b.spring), b.force, b.energy});
  });
  for (std::size_t k = first_band() * stride; k < end_band() * stride; ++k) {
    send_.push_back(band_reactions[k].x);
    send_.push_back(band_reactions[k].y);
  }
  for (std::size_t k = 0; k < watched_.size(); ++k) {
    if (!owns_node(rank_, watched_[k])) continue;
    watched_u_[k] = u[watched_[k] - node_offset_];
    send_.push_back(watched_u_[k].x);
    send_.push_back(watched_u_[k].y);
  }
  gather_all(send_, receive_);  // rank r's part from displacements_[r]
  sum_owned_terms(load_work_terms);
  for (int r = 0; r < size_; ++r) {
    if (r == rank_) continue;
    const double* p = receive_.data() + displacements_[static_cast<std::size_t>(r)];
    owned_slots(r, [&](ForceWorkspace::Slot& s) {
      s.energy = *p++;
      s.softening_dissipation = *p++;
      const auto n = static_cast<std::size_t>(*p++);
      s.breaks.resize(n);
      for (SpringBreak& b : s.breaks) {
        b = {p[0], static_cast<std::uint32_t>(p[1]), p[2], p[3]};
        p += kBreakDoubles;
      }
    });
    const std::size_t g0 = first_[static_cast<std::size_t>(r)], g1 = first_[static_cast<std::size_t>(r) + 1];
    for (std::size_t k = g0 * stride; k < g1 * stride; ++k) {
      band_reactions[k] = {p[0], p[1]};
      p += 2;
    }
    for (std::size_t k = 0; k < watched_.size(); ++k) {
      if (!owns_node(r, watched_[k])) continue;
      watched_u_[k] = {p[0], p[1]};
      p += 2;
    }
  }
  completion_s_ += MPI_Wtime() - start;
}

namespace {

/// The MPI operation that adds exact sums (ExactSum::Words): exact, so
/// commutative and associative, and the reduction's tree does not matter.
void add_exact_sums(void* in, void* inout, int* count, MPI_Datatype*) {
  auto* a = static_cast<ExactSum::Words*>(in);
  auto* b = static_cast<ExactSum::Words*>(inout);
  for (int k = 0; k < *count; ++k) {
    ExactSum sum = ExactSum::of_words(b[k]);
    sum.add(ExactSum::of_words(a[k]));
    b[k] = sum.words();
  }
}

}  // namespace

double MpiDomain::exact_sum(const ExactSum& own) {
  // The type and the operation once per process, as MPI's own are.
  static const auto type_and_op = [] {
    MPI_Datatype type;
    MPI_Type_contiguous(static_cast<int>(sizeof(ExactSum::Words)), MPI_BYTE, &type);
    MPI_Type_commit(&type);
    MPI_Op op;
    MPI_Op_create(add_exact_sums, 1, &op);
    return std::pair{type, op};
  }();
  ExactSum::Words total;
  MPI_Allreduce(&own.words(), &total, 1, type_and_op.first, type_and_op.second, comm_);
  return ExactSum::of_words(total).rounded();
}

void MpiDomain::sum_owned_terms(std::span<double> terms) {
  // Each term is nonzero on one rank at most: the sum is that term, exactly.
  if (!terms.empty()) MPI_Allreduce(MPI_IN_PLACE, terms.data(), as_int(terms.size()), MPI_DOUBLE, MPI_SUM, comm_);
}

void MpiDomain::exchange_upper_halo(std::span<Vec2> v, std::span<Vec2> f) {
  requests_.clear();
  if (end_band() < bands_) post_nodes(true, {v, f}, above_.above_begin, above_.above_end, rank_ + 1, kUpperHalo);
  if (first_band() > 0) post_nodes(false, {v, f}, below_.above_begin, below_.above_end, rank_ - 1, kUpperHalo);
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  requests_.clear();
}

bool MpiDomain::any(bool mine) {
  int v = mine ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, comm_);
  return v != 0;
}

double MpiDomain::max(double mine) {
  MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return mine;
}

std::uint64_t MpiDomain::min(std::uint64_t mine) {
  MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_UINT64_T, MPI_MIN, comm_);
  return mine;
}

void MpiDomain::gather_all(std::span<const double> mine, std::vector<double>& all) {
  const int count = as_int(mine.size());
  MPI_Allgather(&count, 1, MPI_INT, counts_.data(), 1, MPI_INT, comm_);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    displacements_[static_cast<std::size_t>(r)] = as_int(total);
    total += static_cast<std::size_t>(counts_[static_cast<std::size_t>(r)]);
  }
  all.resize(total);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts_.data(), displacements_.data(), MPI_DOUBLE, comm_);
}

std::size_t MpiDomain::halo_bytes_per_step() const {
  if (!elements_.empty()) return (send_below_.size() + send_above_.size()) * sizeof(Vec2);  // the FEM: u
  std::size_t nodes = 0;
  if (first_band() > 0) nodes += below_.above_end - below_.above_begin;
  if (end_band() < bands_) nodes += above_.below_end - above_.below_begin;
  return nodes * 2 * sizeof(Vec2);  // u and v
}

int MpiDomain::halo_messages_per_step() const {
  if (!elements_.empty()) return (send_below_.empty() ? 0 : 1) + (send_above_.empty() ? 0 : 1);
  return 2 * ((first_band() > 0 ? 1 : 0) + (end_band() < bands_ ? 1 : 0));
}

}  // namespace latdem::mpi

namespace latdem::mpi {

std::size_t MpiDomain::completion_doubles_per_step(std::size_t walls) const {
  if (!elements_.empty()) return 0;  // the FEM sums owned terms instead
  const std::size_t bands = end_band() - first_band();
  const std::size_t crossings = end_band() < bands_ ? bands : bands - 1;
  // energy, softening dissipation and break count per slot; the reactions
  // (the Simulation's stride: walls + 4 entries a band), 2 doubles each.
  return 3 * (bands + crossings) + 2 * (walls + 4) * bands;
}

std::string MpiDomain::time_report(double loop_seconds) {
  double most[3] = {
      halo_wait_s_, completion_s_,
      halo_rounds_ == 0 ? 0.0 : static_cast<double>(neighbour_bytes_) / static_cast<double>(halo_rounds_)};
  MPI_Reduce(rank_ == 0 ? MPI_IN_PLACE : most, most, 3, MPI_DOUBLE, MPI_MAX, 0, comm_);
  return fmt::format(
      "mpi         of the {:.3f} s step loop, a rank waited at most {:.3f} s for its halos and spent {:.3f} s "
      "completing steps (waiting for the slowest included); it sent its neighbours at most {:.0f} B a step "
      "(halos, measured over {} exchanges)",
      loop_seconds, most[0], most[1], most[2], halo_rounds_);
}

std::string MpiDomain::describe(std::size_t walls) const {
  const std::size_t flags = flags_to_below_.size() + flags_to_above_.size();
  const int flag_messages = (flags_to_below_.empty() ? 0 : 1) + (flags_to_above_.empty() ? 0 : 1);
  return fmt::format(
      "{} ranks; rank {}: bands {}-{} of {} ({} particles), halo {} B in {} messages a step{}, {} B to "
      "the completion's all-gather",
      size_, rank_, first_band(), end_band() - 1, bands_, node_begin_of(rank_ + 1) - node_begin_of(rank_),
      halo_bytes_per_step(), halo_messages_per_step(),
      flags == 0 ? std::string() : fmt::format(" (and {} B of broken flags in {})", flags, flag_messages),
      sizeof(double) * completion_doubles_per_step(walls));
}

}  // namespace latdem::mpi
