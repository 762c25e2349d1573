# Portable C11 shared with the firmware: the same sources are also built by
# avr-gcc (see tests/common/avr_check.sh), so nothing here may depend on the host.
add_library(obsctl_common_protocol STATIC
  protocol/obsctl_cobs.c
  protocol/obsctl_crc16.c
  protocol/obsctl_protocol.c)
target_include_directories(obsctl_common_protocol PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(obsctl_common_protocol PRIVATE obsctl_warnings)

# ---- the loop (common/loop), compiled against a header generated from the robot spec
# at build time, in float (as on the chip) and in double (the reference). Both link
# into one program: every external name carries _float or _double (obsctl_loop_names.h).
set(OBSCTL_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
set(OBSCTL_GENERATED_SPEC ${PROJECT_SOURCE_DIR}/specs/flexible_joint.toml CACHE FILEPATH
    "Spec whose obsctl_gains.h the host loop libraries are built against")
add_custom_command(
  OUTPUT ${OBSCTL_GENERATED_DIR}/obsctl_gains.h ${OBSCTL_GENERATED_DIR}/gains.json
  COMMAND $<TARGET_FILE:obsctl> synth ${OBSCTL_GENERATED_SPEC} -o ${OBSCTL_GENERATED_DIR} > ${OBSCTL_GENERATED_DIR}.log
  DEPENDS obsctl ${OBSCTL_GENERATED_SPEC}
  COMMENT "obsctl synth ${OBSCTL_GENERATED_SPEC} -> generated/obsctl_gains.h"
  VERBATIM)
add_custom_target(obsctl_generated_header DEPENDS ${OBSCTL_GENERATED_DIR}/obsctl_gains.h)

# Float results must be bit-identical to avr-gcc's: no fused multiply-add contraction.
add_library(obsctl_common_sin_table STATIC loop/obsctl_sin_table.c loop/obsctl_sin_table_data.c)
target_include_directories(obsctl_common_sin_table PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_compile_options(obsctl_common_sin_table PRIVATE -ffp-contract=off)
target_link_libraries(obsctl_common_sin_table PRIVATE obsctl_warnings m)

foreach(real float double)
  add_library(obsctl_loop_${real} STATIC loop/obsctl_loop.c loop/obsctl_noise.c)
  add_dependencies(obsctl_loop_${real} obsctl_generated_header)
  target_include_directories(obsctl_loop_${real} PUBLIC
    ${PROJECT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/common/loop ${OBSCTL_GENERATED_DIR})
  target_compile_options(obsctl_loop_${real} PRIVATE -ffp-contract=off)
  target_link_libraries(obsctl_loop_${real} PUBLIC obsctl_common_sin_table m PRIVATE obsctl_warnings)
endforeach()
# PRIVATE: a program links both, and each user says which one it includes.
target_compile_definitions(obsctl_loop_double PRIVATE OBSCTL_REAL_DOUBLE)
# The float step, whatever the spec's firmware.arithmetic: the fixed-point step is built at
# run time by the reference (reference::Precision::Fixed), with formats sized for the spec.
# PUBLIC, so that its users see the same step whatever the spec says.
target_compile_definitions(obsctl_loop_float PUBLIC OBSCTL_ARITHMETIC=OBSCTL_ARITHMETIC_FLOAT)

# The fixed-point primitives (multiply, saturating add, sine) on their own, for their tests.
add_library(obsctl_common_fixed STATIC loop/obsctl_fixed_sin.c)
target_include_directories(obsctl_common_fixed PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(obsctl_common_fixed PRIVATE obsctl_warnings)
