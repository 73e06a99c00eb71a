// SPDX-License-Identifier: MIT
// Internal: HEADKIT_CPU_CLONES builds a hot function twice on x86-64, for the baseline
// (no -march=native in the default build) and for x86-64-v3 (AVX2 + FMA), and lets the
// loader pick by the CPU it runs on. Sanitizer builds keep one version.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HEADKIT_CPU_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define HEADKIT_CPU_CLONES
#endif
