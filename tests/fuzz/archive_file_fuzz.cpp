// Fuzz target: the archive loader (core/archive/archive_file.*), the bytes of archive.lcmbin and
// of an EVOLOCO_ARCHIVE message. Anything but ArchiveError is a finding; an archive that loads
// must encode back to the same bytes and carry a matching id.
#include <cstdint>
#include <cstring>

#include "core/archive/archive_file.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  evoloco::archive_t a;
  try {
    a = evoloco::decode_archive(data, size, "fuzz");
  } catch (const evoloco::ArchiveError&) {
    return 0;
  }
  const std::vector<uint8_t> again = evoloco::encode_archive(a);
  EVOLOCO_FUZZ_CHECK(again.size() == size && std::memcmp(again.data(), data, size) == 0,
                     "a loaded archive re-encodes to %zu bytes, not the %zu it came from",
                     again.size(), size);
  EVOLOCO_FUZZ_CHECK(a.archive_id == evoloco::compute_archive_id(a), "archive id");
  EVOLOCO_FUZZ_CHECK(static_cast<int>(a.cells.size()) == a.num_cells, "cell count");
  return 0;
}
