// Start-up check that the CPU has every instruction-set feature relmc was compiled for (RELMC_ARCH, see
// cmake/relmc_arch.cmake). Without it a binary built with -march=native or x86-64-v4 and copied to an older node dies
// with SIGILL at whichever instruction comes first; with it, it exits with a message naming what is missing.
//
// Why this file looks the way it does:
//  - CMakeLists.txt compiles it for baseline x86-64, whatever RELMC_ARCH is, so the check itself runs on any x86-64.
//    The features to check come from CMake as RELMC_CPU_FEATURES (its own -march would define none of __AVX2__...).
//  - It uses only C library calls: an inline C++ library function instantiated here could be merged by the linker
//    with a copy compiled for RELMC_ARCH elsewhere, and run before the check.
//  - It is a constructor of priority 101 (the first one applications may use), so it runs before every default-priority
//    constructor of the program's own code, and before main. The linker keeps it (the engine is a static library)
//    through -Wl,--undefined=relmc_check_cpu, which CMakeLists.txt adds to everything that links relmc::engine.
#include <stdio.h>
#include <stdlib.h>

#ifndef RELMC_CPU_FEATURES
#define RELMC_CPU_FEATURES
#endif
#ifndef RELMC_ARCH_NAME
#define RELMC_ARCH_NAME "unknown"
#endif

extern "C" __attribute__((constructor(101))) void relmc_check_cpu() noexcept
{
    __builtin_cpu_init(); // required before __builtin_cpu_supports in code that runs before constructors
    const char* missing[64];
    int n_missing = 0;
#define RELMC_FEATURE(name)                                                                                            \
    if (!__builtin_cpu_supports(name) && n_missing < 64) missing[n_missing++] = name;
    RELMC_CPU_FEATURES
#undef RELMC_FEATURE
    if (n_missing == 0) return;
    fputs("relmc: this program was built for RELMC_ARCH=" RELMC_ARCH_NAME " but this CPU lacks", stderr);
    for (int k = 0; k < n_missing; ++k) fprintf(stderr, " %s", missing[k]);
    fputs(
        ".\nrelmc: rebuild it on this machine, or for the oldest CPU it must run on, e.g. cmake -DRELMC_ARCH=x86-64-v3"
        " (README, \"Architecture\").\n",
        stderr);
    exit(EXIT_FAILURE);
}
