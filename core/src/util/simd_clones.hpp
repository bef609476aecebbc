// Target clones for the per-sample loops the compiler vectorises (apply's,
// the phase pass of coverage and turn detection). Not installed.
//
// x86-64: an AVX2 clone next to the SSE2 baseline, picked once at load time
// (ifunc). No FMA is enabled in either, and each lane computes the same
// IEEE operations, so both clones give the same bits (tests/core/
// test_atan2.cpp checks apply's). Elsewhere (wasm, other CPUs) one version.
#pragma once

// ThreadSanitizer cannot run the clones' ifunc resolvers (they run before
// its runtime starts): a TSan build has one version.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define MAGCAL_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define MAGCAL_TSAN 1
#endif

#if defined(__x86_64__) && defined(__ELF__) && !defined(__EMSCRIPTEN__) && !defined(MAGCAL_TSAN) && \
    (defined(__clang__) ? __clang_major__ >= 14 : defined(__GNUC__) && __GNUC__ >= 8)
#define MAGCAL_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MAGCAL_SIMD_CLONES
#endif
