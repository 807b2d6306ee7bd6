photonfarm_add_test(common_tests LABEL unit LIBS photonfarm_common nlohmann_json::nlohmann_json
  SOURCES log_test.cpp sha256_test.cpp backoff_test.cpp)
