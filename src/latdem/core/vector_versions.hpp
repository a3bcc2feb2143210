#pragma once
// LATDEM_VECTOR_VERSIONS before a function compiles it for AVX-512, AVX2 and
// baseline x86-64, and the loader picks the best the CPU has (GCC's function
// multiversioning): one portable binary that uses the machine's widest
// vectors. Files that use it are built with -ffp-contract=off, so no version
// forms fused multiply-adds the others do not, and every version gives the
// same bits. Elsewhere (another compiler or CPU) it expands to nothing.
//
// An OpenMP region is outlined into a function of its own that is not
// cloned: put the marked function inside the region, not around it.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(LATDEM_NO_TARGET_CLONES)
#define LATDEM_VECTOR_VERSIONS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define LATDEM_VECTOR_VERSIONS
#endif
