#include "core/archive/archive_file.h"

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
// Walks the LCM layout of archive_t and checks every count against the bytes left, so a
// corrupt count is an error and never a huge allocation inside the generated decoder.
// Returns "" when the layout fits, else what is wrong.
std::string check_layout(const uint8_t* b, size_t size) {
  size_t at = 8;  // fingerprint
  auto need = [&](size_t n) { return at + n <= size; };
  auto i32 = [&](int32_t& v) {
    if (!need(4)) return false;
    v = static_cast<int32_t>((uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) |
                             (uint32_t{b[at + 2]} << 8) | uint32_t{b[at + 3]});
    at += 4;
    return true;
  };
  auto skip = [&](size_t n) {
    if (!need(n)) return false;
    at += n;
    return true;
  };
  auto str = [&] {
    int32_t len = 0;
    return i32(len) && len >= 1 && skip(static_cast<size_t>(len));
  };
  int32_t n = 0;
  if (!skip(16) || !str() || !str() || !str() || !skip(12) || !str() || !skip(32) || !str()) {
    return "truncated or corrupt header";
  }
  if (!i32(n) || n < 0) return "corrupt cell count";
  if (static_cast<size_t>(n) > (size - at) / 45) return "cell count beyond the file size";
  for (int32_t i = 0; i < n; ++i) {
    int32_t p = 0;
    if (!skip(41) || !i32(p) || p < 0) return "truncated or corrupt cell " + std::to_string(i);
    if (static_cast<size_t>(p) > (size - at) / 4) {
      return "cell " + std::to_string(i) + " parameter count beyond the file size";
    }
    at += static_cast<size_t>(p) * 4;
  }
  return "";
}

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
  // The LCM fingerprint is the first 8 bytes, big-endian.
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t fp = 0;
  for (int i = 0; i < 8; ++i) fp = (fp << 8) | b[i];
  if (fp != static_cast<uint64_t>(archive_t::getHash())) {
    throw ArchiveError(where + "not an evoloco archive_t (foreign LCM fingerprint)");
  }
  if (const std::string bad = check_layout(b, size); !bad.empty()) {
    throw ArchiveError(where + "truncated or corrupt (" + bad + ")");
  }
  archive_t a;
  int used = -1;
  try {
    used = a.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {  // e.g. a corrupt string length
    used = -1;
  }
  if (used < 0) throw ArchiveError(where + "truncated or corrupt (LCM decoding failed)");
  if (static_cast<size_t>(used) != size) {
    throw ArchiveError(where + "corrupt (" + std::to_string(size - used) +
                       " trailing bytes after the archive)");
  }
  const int P = a.num_hidden * (a.num_inputs + 1) + a.num_outputs * (a.num_hidden + 1);
  if (a.num_inputs <= 0 || a.num_hidden <= 0 || a.num_outputs <= 0) {
    throw ArchiveError(where + "corrupt (network shape " + std::to_string(a.num_inputs) + "-" +
                       std::to_string(a.num_hidden) + "-" + std::to_string(a.num_outputs) + ")");
  }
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
