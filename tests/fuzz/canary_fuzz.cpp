// A target with a planted heap overflow, reached from its one seed: the CTest
// fuzz_crash_fails_the_run runs it the way every fuzz_NAME test runs its target
// (run_fuzzer.sh) and checks that a crash fails the run, keeps the input and leaves
// AddressSanitizer's report in the report folder. Built only with OBSCTL_FUZZ; it has no
// replay test, since its seed crashes by design.
#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= 3 && data[0] == 'B' && data[1] == 'U' && data[2] == 'G') {
    const std::vector<std::uint8_t> copy(data, data + size);
    // One byte past the copy's end: inside ASan's redzone, so always reported.
    const volatile std::uint8_t past = copy.data()[size];
    return past;
  }
  return 0;
}
