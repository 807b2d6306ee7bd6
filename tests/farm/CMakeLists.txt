# The lost-hosts farm test (lost_hosts.py): the server and three workers as hosts in
# network namespaces; one worker's link is cut and restored, another is killed, and
# the batch must finish with every frame rendered once. Label farm; needs root and
# iproute2 (skipped, exit 77, without them).
find_program(PHOTONFARM_PYTHON3 python3 REQUIRED)
add_test(NAME Farm.LostHosts COMMAND ${PHOTONFARM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/lost_hosts.py)
set_tests_properties(Farm.LostHosts PROPERTIES
  LABELS farm TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "PHOTONFARM_SERVER=$<TARGET_FILE:photonfarm-server>;PHOTONFARM_BIN=$<TARGET_FILE:photonfarm>;PHOTONFARM_SCENE=${PROJECT_SOURCE_DIR}/scenes/cornell_box.glb;PHOTONFARM_ARTIFACTS=${PROJECT_BINARY_DIR}/farm-artifacts")

# Faults at scale (fault_run_test.cpp): workers and the server killed, workers stopped
# past the lease, a busy store and (with root, on a tmpfs) a full disk, injected at
# random while small jobs run; every job done once and equal to the CLI's render. The
# quick run (12 faults) is part of the suite; fault-run beside this file is the long one.
photonfarm_add_test(fault_run_tests LABEL integration SOURCES fault_run_test.cpp)
target_link_libraries(fault_run_tests PRIVATE photonfarm_server)
add_dependencies(fault_run_tests photonfarm photonfarm-server)
