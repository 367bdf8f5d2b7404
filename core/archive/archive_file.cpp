#include "core/archive/archive_file.h"

#include "core/transport/message_codec.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

namespace evoloco {

namespace {
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) {
    value(static_cast<uint64_t>(s.size()));
    bytes(s.data(), s.size());
  }
};
}  // namespace

std::string compute_archive_id(const archive_t& a) {
  Fnv f;
  f.text(a.robot);
  f.text(a.gait);
  f.value(a.num_inputs);
  f.value(a.num_hidden);
  f.value(a.num_outputs);
  f.text(a.activation);
  f.value(a.seed);
  f.value(a.evaluations);
  f.value(a.steps);
  f.text(a.config_text);
  f.value(a.num_cells);
  for (const auto& c : a.cells) {
    f.value(static_cast<int8_t>(c.filled));
    f.value(c.fitness);
    f.value(c.heading_rad);
    f.value(c.final_x);
    f.value(c.final_y);
    f.value(c.final_yaw);
    f.value(c.num_params);
    f.bytes(c.params.data(), c.params.size() * sizeof(float));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

void set_archive_id(archive_t& a) {
  a.archive_id = compute_archive_id(a);
}

std::vector<uint8_t> encode_archive(const archive_t& a) {
  std::vector<uint8_t> buf(static_cast<size_t>(a.getEncodedSize()));
  if (a.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) {
    throw ArchiveError("archive: LCM encoding failed (inconsistent counts?)");
  }
  return buf;
}

archive_t decode_archive(const void* data, size_t size, const std::string& source) {
  const std::string where = "archive '" + source + "': ";
  if (size < 8) {
    throw ArchiveError(where + "truncated (" + std::to_string(size) +
                       " bytes, not even an LCM fingerprint)");
  }
  archive_t a;
  std::string detail;
  switch (decode_message(data, size, a, &detail)) {
    case DecodeStatus::kOk:
      break;
    case DecodeStatus::kForeignFingerprint:
      throw ArchiveError(where + "not an evoloco archive_t (foreign LCM fingerprint)");
    case DecodeStatus::kTrailingBytes:
      throw ArchiveError(where + "corrupt (" + detail + ")");
    case DecodeStatus::kTruncated:
    case DecodeStatus::kBadLength:
      throw ArchiveError(where + "truncated or corrupt (" + detail + ")");
  }
  constexpr int kMaxLayer = 4096;  // neurons per layer: far above any evoloco policy
  if (a.num_inputs <= 0 || a.num_hidden <= 0 || a.num_outputs <= 0 || a.num_inputs > kMaxLayer ||
      a.num_hidden > kMaxLayer || a.num_outputs > kMaxLayer) {
    throw ArchiveError(where + "corrupt (network shape " + std::to_string(a.num_inputs) + "-" +
                       std::to_string(a.num_hidden) + "-" + std::to_string(a.num_outputs) + ")");
  }
  const int64_t P = int64_t{a.num_hidden} * (a.num_inputs + 1) +
                    int64_t{a.num_outputs} * (a.num_hidden + 1);
  for (int i = 0; i < a.num_cells; ++i) {
    const auto& c = a.cells[i];
    if (c.filled && c.num_params != P) {
      throw ArchiveError(where + "corrupt (cell " + std::to_string(i) + " has " +
                         std::to_string(c.num_params) + " parameters, the network needs " +
                         std::to_string(P) + ")");
    }
  }
  if (a.archive_id != compute_archive_id(a)) {
    throw ArchiveError(where + "corrupt (archive_id " + a.archive_id +
                       " does not match its contents " + compute_archive_id(a) + ")");
  }
  return a;
}

void save_archive(const std::filesystem::path& path, const archive_t& a) {
  const auto bytes = encode_archive(a);
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ArchiveError("archive: cannot write '" + tmp + "'");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw ArchiveError("archive: writing '" + tmp + "' failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw ArchiveError("archive: cannot rename '" + tmp + "' to '" + path.string() +
                       "': " + ec.message());
}

archive_t load_archive(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ArchiveError("archive '" + path.string() + "': cannot open");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  return decode_archive(bytes.data(), bytes.size(), path.string());
}

}  // namespace evoloco
