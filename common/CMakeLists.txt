# Portable C11 shared with the firmware: the same sources are also built by
# avr-gcc (see tests/common/avr_check.sh), so nothing here may depend on the host.
add_library(obsctl_common_protocol STATIC
  protocol/obsctl_cobs.c
  protocol/obsctl_crc16.c
  protocol/obsctl_protocol.c)
target_include_directories(obsctl_common_protocol PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(obsctl_common_protocol PRIVATE obsctl_warnings)
