# Benchmarks are built with the rest but never run by the tests: speed is measured here
# and reported in docs/benchmarks.md, never asserted.
add_executable(synth_bench synth_bench.cpp)
target_link_libraries(synth_bench PRIVATE obsctl_synth obsctl_sampled obsctl_util benchmark::benchmark obsctl_warnings obsctl_program)
target_compile_definitions(synth_bench PRIVATE OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(chain_spec chain_spec_main.cpp)
target_link_libraries(chain_spec PRIVATE obsctl_warnings obsctl_program)

# The AVR step benchmark's host side (make -f Makefile.avr step-bench runs it).
add_executable(step_bench step_bench.cpp)
target_link_libraries(step_bench PRIVATE obsctl_simavr obsctl_firmware_build obsctl_reference obsctl_io obsctl_budget obsctl_spec obsctl_warnings obsctl_program)

# Synthesis time against q and n for each relaxation (docs/benchmarks.md, "Relaxations").
add_executable(relax_bench relax_bench.cpp)
target_link_libraries(relax_bench PRIVATE obsctl_pipeline obsctl_relax obsctl_util obsctl_warnings obsctl_program)

# The live scope under an hour of rows, compressed (docs/scope.md, "Measured"; bench/scope_soak.py).
add_executable(scope_soak scope_soak.cpp)
target_link_libraries(scope_soak PRIVATE obsctl_scope obsctl_warnings obsctl_program)

# obsctl synth phase by phase (docs/benchmarks.md, "Synthesis by phase").
add_executable(synth_phases synth_phases.cpp)
target_link_libraries(synth_phases PRIVATE obsctl_synth_run obsctl_warnings obsctl_program)
target_compile_definitions(synth_phases PRIVATE OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(thin_cells thin_cells.cpp)
target_link_libraries(thin_cells PRIVATE obsctl_synth obsctl_verify obsctl_spec obsctl_warnings obsctl_program)
target_compile_definitions(thin_cells PRIVATE OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
