// libFuzzer harness for the checkpoint reader: any bytes must either decode
// or be refused with std::runtime_error; a crash, a sanitizer report or
// another exception is a bug. Run: build-fuzz/bin/fuzz_checkpoint_reader
// -max_total_time=60 (configure build-fuzz as scripts/fuzz.sh does).
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "latdem_io/run/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const latdem::io::Checkpoint c = latdem::io::decode_checkpoint(data, size);
    // What decodes must encode back to the same bytes.
    const auto again = latdem::io::encode_checkpoint(c);
    if (again.size() != size) __builtin_trap();
    for (std::size_t k = 0; k < size; ++k)
      if (again[k] != data[k]) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
