# bench/: the speed-against-error harness (issue 4). photonfarm_bench renders every
# scene with every builder x estimator and writes CSVs; bench/run adds the Mitsuba
# peer, the tables and the plots. See bench/README.md.
add_executable(photonfarm_bench
  photonfarm_bench.cpp bench_config.cpp bench_run.cpp error_metrics.cpp references.cpp
  stage_rates.cpp csv_writer.cpp)
target_link_libraries(photonfarm_bench PRIVATE photonfarm_engine photonfarm_warnings)
target_compile_definitions(photonfarm_bench PRIVATE PHOTONFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The smoke test: the quick run's correctness checks (analytic furnace and point light,
# finite pixels), no timing assertions, no Python.
if(PHOTONFARM_BUILD_TESTS)
  enable_testing()
  add_test(NAME BenchQuick
           COMMAND photonfarm_bench --quick --out ${CMAKE_BINARY_DIR}/bench-quick)
  set_tests_properties(BenchQuick PROPERTIES LABELS bench TIMEOUT 600)
endif()
