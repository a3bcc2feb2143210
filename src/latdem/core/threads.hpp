#pragma once
// When a second thread pays: the one threshold the fused step, the step by
// passes, the force pass and the whole-array kicks all go by.
#include <cstddef>

namespace latdem {

/// Work runs on the OpenMP threads from this many particles on. Below it the
/// threads' synchronisation costs more than a second thread saves: on the
/// 2-core machine of docs/performance.md, where a cache line takes 217 ns
/// from one core to the other, a barrier 1.5 us and a parallel region 3 us,
/// two threads are 1.2x slower than one on the Section 4 plate (4681
/// particles, 18 us a step) and no faster at 18287 particles, 1.35x faster
/// at 1e5. Results never depend on it (the bands fix every sum's order).
inline constexpr std::size_t kThreadsPayFromParticles = 30000;

}  // namespace latdem
