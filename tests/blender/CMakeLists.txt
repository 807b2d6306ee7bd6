# The Blender add-on (clients/blender) inside Blender as a Python module (bpy from PyPI,
# pinned in bpy-venv.sh, its wheel cached outside the build folder) against the real
# server and worker on loopback. Skipped (77) where PyPI has no bpy wheel for the
# platform; the first run downloads about 400 MB of wheels.
add_test(NAME Blender.AddonSubmitsAndWatches
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:photonfarm-server>
                 $<TARGET_FILE:photonfarm> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Blender.AddonSubmitsAndWatches PROPERTIES
  LABELS "integration;blender" TIMEOUT 900 SKIP_RETURN_CODE 77)
