# The benchmark's own metrics (bench/error_metrics.h), without a GPU.
photonfarm_add_test(bench_unit_tests LABEL unit SOURCES error_metrics_test.cpp LIBS photonfarm_bench_common)
target_include_directories(bench_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
