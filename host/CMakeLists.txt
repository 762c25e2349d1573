# One static library per module (folder under src/), so a change stays in the folder
# that owns it; the obsctl executable is only the command-line front end.
function(obsctl_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${M_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/host/src)
  target_link_libraries(${name} PUBLIC ${M_DEPS} PRIVATE obsctl_warnings)
endfunction()

add_subdirectory(src/util)
add_subdirectory(src/symbolic)
add_subdirectory(src/solver)
add_subdirectory(src/verify)
add_subdirectory(src/lmi)
add_subdirectory(src/spec)
add_subdirectory(src/polytope)
add_subdirectory(src/synth)
add_subdirectory(src/io)
add_subdirectory(src/cli)
