// simavr 1.6's avr_terminate leaves each core's IRQ pool (names, notify hooks) and the
// EEPROM and flash peripherals' buffers allocated, and simavr has no call to free them.
// Listed by function, so that a core the harness forgets to terminate still shows up in
// sanitizer builds (OBSCTL_SANITIZE).
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:avr_init_irq\n"
         "leak:avr_alloc_irq\n"
         "leak:avr_irq_register_notify\n"
         "leak:avr_eeprom_init\n"
         "leak:avr_flash_init\n";
}
