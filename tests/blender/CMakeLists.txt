# The Blender add-on (clients/blender).
#   Blender.LightUnits: its light conversion (lights.py) without Blender.
#   Blender.LightPortals: its light portals (portals.py) without Blender.
#   Blender.AddonSubmitsAndWatches, Blender.LightsMatchCycles: the add-on inside Blender
#   as a Python module (bpy from PyPI, pinned in bpy-venv.sh, its wheels cached outside
#   the build folder) against the real server and worker on loopback, once for each bpy
#   in BPY_VERSIONS (4.2.23 keeps the plain names). Each is skipped (77) where this
#   machine cannot install that bpy (no wheel for the platform, no CPython of the
#   version it is built for: bpy-venv.sh says which); the first run downloads about
#   400 MB of wheels a version. One at a time (RESOURCE_LOCK): each loads a Blender.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Blender.LightUnits COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/light_units_test.py)
set_tests_properties(Blender.LightUnits PROPERTIES LABELS "unit;blender")
# Blender.LightPortals: Cycles' light portals as PHOTONFARM_light_portals (portals.py),
# without Blender: the corners, and a portal added to the sun room loads in `photonfarm
# info` as the generated sun_room_portal.gltf does.
add_test(NAME Blender.LightPortals COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/portals_test.py
         $<TARGET_FILE:photonfarm> ${PROJECT_SOURCE_DIR})
set_tests_properties(Blender.LightPortals PROPERTIES LABELS "integration;blender")

set(BPY_VERSIONS 4.2.23 5.0.1 5.2.6)  # the same list as bpy-venv.sh's
foreach(version IN LISTS BPY_VERSIONS)
  set(suffix "")
  if(NOT version STREQUAL "4.2.23")
    set(suffix ".bpy-${version}")
  endif()
  foreach(pair "AddonSubmitsAndWatches;submit_test.py" "LightsMatchCycles;lights_test.py")
    list(GET pair 0 name)
    list(GET pair 1 script)
    add_test(NAME Blender.${name}${suffix}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:photonfarm-server>
                     $<TARGET_FILE:photonfarm> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${version} ${script})
    set_tests_properties(Blender.${name}${suffix} PROPERTIES
      LABELS "integration;blender" TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK blender)
  endforeach()
endforeach()
