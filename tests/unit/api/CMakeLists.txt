photonfarm_add_test(api_tests LABEL unit LIBS photonfarm_api
  SOURCES render_settings_test.cpp tile_set_test.cpp contract_test.cpp job_contract_test.cpp)
# api/openapi.yaml's copy of render_settings.schema.json (components/schemas/RenderSettings)
# is what scripts/sync-openapi-settings writes from the JSON, the one source.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME OpenApi.SettingsCopyIsCurrent
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/sync-openapi-settings --check)
set_tests_properties(OpenApi.SettingsCopyIsCurrent PROPERTIES LABELS unit TIMEOUT 60)
