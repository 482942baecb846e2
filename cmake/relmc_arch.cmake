# RELMC_ARCH: the instruction set relmc is compiled for (GCC's -march). "native" (the default) uses everything the
# building CPU has; a named level such as x86-64-v3 (AVX2 + FMA) or x86-64-v4 (AVX-512) gives a binary that runs on
# every CPU of that level (clusters); "none" passes no -march (the compiler's default, x86-64 on Debian).
#
# Sets RELMC_ARCH_OPTIONS (compile options for every relmc target, exported to users of the package: its headers pass
# vector types by value, whose ABI depends on -march) and RELMC_CPU_FEATURES (the x86 features that -march enables
# beyond baseline x86-64, as __builtin_cpu_supports names), which engine/src/run/cpu_check.cpp verifies at start-up.
set(RELMC_ARCH "native" CACHE STRING "Instruction set to compile for (-march value: native, x86-64-v3, ...; none)")

set(RELMC_ARCH_OPTIONS "")
if(NOT RELMC_ARCH STREQUAL "none" AND NOT RELMC_ARCH STREQUAL "")
  set(RELMC_ARCH_OPTIONS "-march=${RELMC_ARCH}")
endif()

# Which features the compiler enables for that -march: its predefined macros (__AVX2__, __FMA__, ...), one per
# feature; each maps to the name __builtin_cpu_supports knows. Baseline x86-64 (SSE, SSE2) needs no check.
execute_process(COMMAND ${CMAKE_CXX_COMPILER} ${RELMC_ARCH_OPTIONS} -dM -E -x c++ /dev/null
                OUTPUT_VARIABLE _relmc_macros RESULT_VARIABLE _relmc_rc ERROR_VARIABLE _relmc_err)
if(NOT _relmc_rc EQUAL 0)
  message(FATAL_ERROR "RELMC_ARCH=${RELMC_ARCH}: ${CMAKE_CXX_COMPILER} ${RELMC_ARCH_OPTIONS} fails: ${_relmc_err}")
endif()
set(_relmc_feature_macros
  SSE3=sse3 SSSE3=ssse3 SSE4_1=sse4.1 SSE4_2=sse4.2 SSE4A=sse4a POPCNT=popcnt LAHF_SAHF=lahf_lm
  AVX=avx AVX2=avx2 FMA=fma FMA4=fma4 F16C=f16c BMI=bmi BMI2=bmi2 LZCNT=lzcnt ABM=abm MOVBE=movbe ADX=adx
  AES=aes PCLMUL=pclmul SHA=sha GFNI=gfni VAES=vaes VPCLMULQDQ=vpclmulqdq XSAVE=xsave AVXVNNI=avxvnni
  AVX512F=avx512f AVX512VL=avx512vl AVX512BW=avx512bw AVX512DQ=avx512dq AVX512CD=avx512cd
  AVX512VBMI=avx512vbmi AVX512VBMI2=avx512vbmi2 AVX512IFMA=avx512ifma AVX512VNNI=avx512vnni
  AVX512BITALG=avx512bitalg AVX512VPOPCNTDQ=avx512vpopcntdq AVX512BF16=avx512bf16
  AVX512VP2INTERSECT=avx512vp2intersect AVX512FP16=avx512fp16)
set(RELMC_CPU_FEATURES "")
set(RELMC_CPU_FEATURE_DEFINITIONS "")
foreach(pair IN LISTS _relmc_feature_macros)
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 macro)
  list(GET pair 1 name)
  if(_relmc_macros MATCHES "#define __${macro}__ 1")
    list(APPEND RELMC_CPU_FEATURES ${name})
    list(APPEND RELMC_CPU_FEATURE_DEFINITIONS RELMC_CPU_NEEDS_${macro})
  endif()
endforeach()

# relmc_cpu_check_properties(SOURCE FEATURES): compile SOURCE (engine/src/run/cpu_check.cpp) for baseline x86-64, with
# the list FEATURES (__builtin_cpu_supports names) to verify at start-up, in the current directory's targets.
function(relmc_cpu_check_properties source features)
  set(checks "")
  foreach(name IN LISTS features)
    string(APPEND checks "RELMC_FEATURE(\"${name}\") ")
  endforeach()
  set_source_files_properties(${source} PROPERTIES
    COMPILE_OPTIONS "-march=x86-64;-mtune=generic"
    COMPILE_DEFINITIONS "RELMC_CPU_FEATURES=${checks};RELMC_ARCH_NAME=\"${RELMC_ARCH}\"")
endfunction()
