rlrepro_module(nn DEPS rlrepro_core)
# The GEMM kernel and the FMA peak loop keep the machine's AVX-512, which the rest of an AVX-512
# build leaves out (top-level CMakeLists.txt): their zmm code gives the bits of their AVX2 code.
if(RLREPRO_NATIVE_HAS_AVX512F)
  set_source_files_properties(gemm.cpp fma_peak.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
endif()
