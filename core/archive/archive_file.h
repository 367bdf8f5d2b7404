#pragma once
// The archive on disk: exactly the LCM encoding of archive_t (fingerprint + fields), so the
// bytes of archive.lcmbin and of an EVOLOCO_ARCHIVE message are the same.
//
//   save_archive("out/archive.lcmbin", archive);      // sets nothing; call set_archive_id first
//   evoloco::archive_t a = load_archive("out/archive.lcmbin");  // throws ArchiveError
#include <evoloco/archive_t.hpp>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Content hash (FNV-1a 64, hex) over every field except utime, seq and wall_s (transport and
/// timing) and the id itself: robot, gait, network shape, seed, counts, config text, cells.
std::string compute_archive_id(const archive_t& archive);
void set_archive_id(archive_t& archive);

std::vector<uint8_t> encode_archive(const archive_t& archive);
/// Decodes and checks: a foreign type (wrong fingerprint), truncated or trailing bytes, cell
/// count or parameter count inconsistent with the network shape, and an archive_id that does
/// not match the contents all throw ArchiveError naming `source`.
archive_t decode_archive(const void* data, size_t size, const std::string& source = "<bytes>");

/// Writes atomically (temporary file + rename).
void save_archive(const std::filesystem::path& path, const archive_t& archive);
archive_t load_archive(const std::filesystem::path& path);

}  // namespace evoloco
