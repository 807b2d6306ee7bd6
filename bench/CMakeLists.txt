# bench/: the speed-against-error harness (issue 4). photonfarm_bench renders every
# scene with every builder x estimator and writes CSVs; photonfarm_sweep times the
# stages against photons, pixels and triangles; photonfarm_stability renders the hard
# cases against their analytic or unscaled answers; bench/run adds the Mitsuba and
# Embree peers, the tables and the plots. See bench/README.md.
add_library(photonfarm_bench_common STATIC
  error_metrics.cpp references.cpp stage_rates.cpp csv_writer.cpp generated_scenes.cpp)
target_link_libraries(photonfarm_bench_common PUBLIC photonfarm_engine PRIVATE photonfarm_warnings)

add_executable(photonfarm_bench photonfarm_bench.cpp bench_config.cpp bench_run.cpp)
add_executable(photonfarm_sweep photonfarm_sweep.cpp)
add_executable(photonfarm_stability photonfarm_stability.cpp)
foreach(driver photonfarm_bench photonfarm_sweep photonfarm_stability)
  target_link_libraries(${driver} PRIVATE photonfarm_bench_common photonfarm_warnings)
  target_compile_definitions(${driver} PRIVATE PHOTONFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The smoke tests: the quick runs' correctness checks (analytic furnace and point
# light, finite pixels, the hard cases' bounds), no timing assertions. The sweep's
# report (fits and tables, standard-library Python) runs over its quick output.
if(PHOTONFARM_BUILD_TESTS)
  enable_testing()
  add_test(NAME BenchQuick
           COMMAND photonfarm_bench --quick --out ${CMAKE_BINARY_DIR}/bench-quick)
  add_test(NAME BenchSweepQuick
           COMMAND photonfarm_sweep --quick --out ${CMAKE_BINARY_DIR}/bench-sweep-quick)
  add_test(NAME BenchStabilityQuick
           COMMAND photonfarm_stability --quick --out ${CMAKE_BINARY_DIR}/bench-stability-quick)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME BenchGrowthReportQuick
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/growth.py
                     ${CMAKE_BINARY_DIR}/bench-sweep-quick --no-plots)
    set_tests_properties(BenchGrowthReportQuick PROPERTIES DEPENDS BenchSweepQuick)
    # progress.csv's usefulness and caustic-estimate columns on the sun room (issue 32).
    add_test(NAME BenchUsefulnessColumns
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report/check_usefulness.py
                     $<TARGET_FILE:photonfarm_bench> ${CMAKE_BINARY_DIR}/bench-usefulness)
  endif()
  set_tests_properties(BenchQuick BenchSweepQuick BenchStabilityQuick PROPERTIES LABELS bench TIMEOUT 600)
  if(Python3_Interpreter_FOUND)
    set_tests_properties(BenchGrowthReportQuick PROPERTIES LABELS bench TIMEOUT 60)
    set_tests_properties(BenchUsefulnessColumns PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endif()
