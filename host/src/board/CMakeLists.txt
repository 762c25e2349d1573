# obsctl board: a virtual Arduino (ATmega328P with its bootloader) on a pseudo-terminal.
obsctl_module(obsctl_board
  SOURCES intel_hex.cpp board_profile.cpp flash_image.cpp
  DEPS obsctl_run obsctl_simavr obsctl_util obsctl_spec)
