# Benchmark programs. Each part adds its own bench/<part>.cmake fragment.
file(GLOB ERSA_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${ERSA_BENCH_FRAGMENTS})
  include(${fragment})
endforeach()
