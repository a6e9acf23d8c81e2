// Function multi-versioning for the hot stress loops: GCC compiles the marked function for
// AVX-512 (x86-64-v4), AVX2 + FMA (x86-64-v3) and the baseline, and picks one when the program
// loads, by the CPU it runs on. The binary stays portable; no -march=native needed.
// (Off under the sanitizers, whose instrumentation does not mix with ifunc resolvers.)
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define DEPOSTRESS_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DEPOSTRESS_SIMD_CLONES
#endif
