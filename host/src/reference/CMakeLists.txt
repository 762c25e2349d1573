# The host reference of `obsctl simulate`: the loop of common/ compiled at run time for
# the spec and gains given (any spec, not only the one the build knows), plus the
# continuous-time integration that shows the discretisation error on its own.
set(loop_dir ${PROJECT_SOURCE_DIR}/common)
set(entries
  "${loop_dir}/obsctl_real.h|obsctl_real.h"
  "${loop_dir}/obsctl_vocabulary.h|obsctl_vocabulary.h"
  "${CMAKE_CURRENT_SOURCE_DIR}/driver/obsctl_ref_driver.c|obsctl_ref_driver.c")
set(embedded ${CMAKE_CURRENT_SOURCE_DIR}/embed_sources.cmake ${loop_dir}/obsctl_real.h ${loop_dir}/obsctl_vocabulary.h
  ${CMAKE_CURRENT_SOURCE_DIR}/driver/obsctl_ref_driver.c)
file(GLOB loop_files CONFIGURE_DEPENDS ${loop_dir}/loop/*.c ${loop_dir}/loop/*.h)
foreach(f ${loop_files})
  get_filename_component(name ${f} NAME)
  list(APPEND entries "${f}|loop/${name}")
  list(APPEND embedded ${f})
endforeach()
set(generated ${CMAKE_CURRENT_BINARY_DIR}/loop_sources.cpp)
add_custom_command(OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -DOUT=${generated} "-DENTRIES=${entries}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_sources.cmake
  DEPENDS ${embedded}
  COMMENT "Embedding common/loop sources for obsctl simulate"
  VERBATIM)

obsctl_module(obsctl_reference
  SOURCES ${generated} temp_dir.cpp c_compiler.cpp shared_library.cpp discrete_reference.cpp
          noise_signal.cpp dopri5.cpp continuous_reference.cpp hil_halves.cpp
  DEPS obsctl_trajectory obsctl_codegen obsctl_spec ${CMAKE_DL_LIBS})
