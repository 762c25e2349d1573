// LeakSanitizer's suppressions for the sanitizer build (OBSCTL_SANITIZE): leaks inside the
// libraries, which our code can neither free nor fix. Compiled into every program through
// obsctl_program (CMakeLists.txt), because LeakSanitizer reads this function from the
// executable and it may be defined only once: a module's copy reaches only the programs that
// happen to pull that object file in, and two copies do not link.
//
// - libcln.so: CLN allocates a string while loading (cl_prin_globals_init_helper) and never
//   frees it. Every program linked with GiNaC loads CLN, whether or not it calls it. CLN has
//   neither frame pointers nor exported names for that helper, so a report names only the
//   library; our code never calls CLN directly.
// - libginac.so: GiNaC loses the object under construction when evaluation throws (1/0
//   raises pole_error from power::eval); the same missing frames.
// - libsimavr.so: simavr 1.6's avr_terminate leaves each core's IRQ pool (names, notify
//   hooks) and the EEPROM and flash peripherals' buffers allocated, and simavr has no call
//   to free them. Its external interrupts leak too: in low-level mode (INT0/INT1's reset
//   state, EICRA = 0) every low level on PD2 or PD3 mallocs a poll context that only a
//   later cycle timer frees, so a run that ends with the pin low leaks 16 bytes (obsctl
//   board's run of the Uno with optiboot does). That function is static and Debian's library
//   has neither its name nor frame pointers, so a report shows malloc and one address in
//   libsimavr.so, and only the library's name can match it; by name, too, a run on a
//   machine without llvm-symbolizer matches. A core we forget to terminate or free still
//   shows up: its data and flash blocks are ours (Simulator's guardDataSpace and
//   guardFlashSpace allocate them), with our frames.
// Leaks of our own allocations show our frames and stay reported.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libcln.so\n"
         "leak:libginac.so\n"
         "leak:libsimavr.so\n";
}

// LeakSanitizer prints a table of the suppressions it used when a program exits, on stderr,
// which would break every test of a command's exact one-line error. Leaks it reports are
// printed regardless; LSAN_OPTIONS=print_suppressions=1 brings the table back.
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
