# module campaign: `obsctl campaign`, Monte Carlo runs of the design on the host reference,
# sharded over processes, merged into one deterministic summary.
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/driver/obsctl_campaign_driver.c)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${driver})
file(READ ${driver} OBSCTL_CAMPAIGN_DRIVER)
string(FIND "${OBSCTL_CAMPAIGN_DRIVER}" ")obsctl_src\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${driver} contains the raw-string delimiter")
endif()
configure_file(driver_source.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/driver_source.cpp @ONLY)
obsctl_module(obsctl_campaign
  SOURCES campaign_file.cpp draw.cpp record.cpp shard.cpp threads.cpp tally.cpp engine.cpp firmware_engine.cpp certificate.cpp
          merge.cpp ${CMAKE_CURRENT_BINARY_DIR}/driver_source.cpp
  DEPS obsctl_reference obsctl_firmware_build obsctl_codegen obsctl_firmware_file obsctl_run obsctl_io obsctl_synth obsctl_spec obsctl_util nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The simavr backend builds the firmware from this tree (firmware_engine.hpp).
target_compile_definitions(obsctl_campaign PRIVATE OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
