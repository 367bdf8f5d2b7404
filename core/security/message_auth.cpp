#include "core/security/message_auth.h"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

namespace evoloco {

namespace {

void init_sodium() {
  static const int ok = sodium_init();  // thread-safe once; idempotent inside libsodium too
  if (ok < 0) throw SecurityError("libsodium failed to initialise");
}

void put_be64(uint8_t* out, int64_t v) {
  const auto u = static_cast<uint64_t>(v);
  for (int i = 0; i < 8; ++i) out[i] = static_cast<uint8_t>(u >> (56 - 8 * i));
}

int64_t get_be64(const uint8_t* in) {
  uint64_t u = 0;
  for (int i = 0; i < 8; ++i) u = (u << 8) | in[i];
  return static_cast<int64_t>(u);
}

}  // namespace

const char* to_string(AuthVerdict v) {
  switch (v) {
    case AuthVerdict::kAuthentic:
      return "authentic";
    case AuthVerdict::kUnauthenticated:
      return "unauthenticated";
    case AuthVerdict::kBadMac:
      return "bad_mac";
    case AuthVerdict::kReplayed:
      return "replayed";
  }
  return "?";
}

std::array<uint8_t, kKeyBytes> load_key_file(const std::filesystem::path& path) {
  const std::string where = "security.key_file '" + path.string() + "': ";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw SecurityError(where + std::strerror(errno) + " (make one with: evoloco-keygen --out " +
                        path.string() + ")");
  }
  if (!S_ISREG(st.st_mode)) throw SecurityError(where + "not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw SecurityError(where + "mode " + mode +
                        " lets others read or write the key; it must be 0600 (chmod 600 " +
                        path.string() + ")");
  }
  if (st.st_size != static_cast<off_t>(kKeyBytes)) {
    throw SecurityError(where + std::to_string(st.st_size) + " bytes; a key is exactly " +
                        std::to_string(kKeyBytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  std::array<uint8_t, kKeyBytes> key{};
  if (!in.read(reinterpret_cast<char*>(key.data()), key.size())) {
    throw SecurityError(where + "could not be read");
  }
  return key;
}

void write_new_key_file(const std::filesystem::path& path) {
  init_sodium();
  std::array<uint8_t, kKeyBytes> key{};
  randombytes_buf(key.data(), key.size());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    throw SecurityError("key file '" + path.string() + "': " + std::strerror(errno) +
                        (errno == EEXIST ? " (an existing key is never overwritten)" : ""));
  }
  const ssize_t n = ::write(fd, key.data(), key.size());
  const bool ok = n == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  sodium_memzero(key.data(), key.size());
  if (!ok) {
    ::unlink(path.c_str());
    throw SecurityError("key file '" + path.string() + "': write failed");
  }
}

MessageAuthenticator::MessageAuthenticator(const std::array<uint8_t, kKeyBytes>& key) : key_(key) {
  init_sodium();
  do {
    randombytes_buf(&session_, sizeof session_);
  } while (session_ == 0);
}

void MessageAuthenticator::mac(const std::string& channel, const uint8_t* message, size_t size,
                               uint8_t* out) const {
  crypto_auth_hmacsha512256_state st;
  crypto_auth_hmacsha512256_init(&st, key_.data(), key_.size());
  crypto_auth_hmacsha512256_update(&st, reinterpret_cast<const uint8_t*>(channel.c_str()),
                                   channel.size() + 1);  // with its NUL
  crypto_auth_hmacsha512256_update(&st, message, size - kMacBytes);
  crypto_auth_hmacsha512256_final(&st, out);
}

void MessageAuthenticator::sign(const std::string& channel, uint8_t* message, size_t size,
                                int64_t utime_us) {
  uint8_t* trailer = message + size - kAuthTrailerBytes;
  put_be64(trailer, session_);
  put_be64(trailer + 8, ++counter_);
  put_be64(trailer + 16, utime_us);
  mac(channel, message, size, trailer + 24);
}

AuthVerdict MessageAuthenticator::check(const std::string& channel, const uint8_t* message,
                                        size_t size, AuthTrailer& out) const {
  if (size < 8 + kAuthTrailerBytes) return AuthVerdict::kUnauthenticated;
  const uint8_t* trailer = message + size - kAuthTrailerBytes;
  bool all_zero = true;
  for (size_t i = 0; i < kAuthTrailerBytes; ++i) all_zero = all_zero && trailer[i] == 0;
  if (all_zero) return AuthVerdict::kUnauthenticated;
  uint8_t expected[kMacBytes];
  mac(channel, message, size, expected);
  if (sodium_memcmp(expected, trailer + 24, kMacBytes) != 0) return AuthVerdict::kBadMac;
  out.session = get_be64(trailer);
  out.counter = get_be64(trailer + 8);
  out.utime_us = get_be64(trailer + 16);
  return AuthVerdict::kAuthentic;
}

AuthVerdict ReplayGuard::accept(const AuthTrailer& t, int64_t now_us) {
  ++uses_;
  const int64_t age_us = now_us - t.utime_us;
  if (age_us > window_us_ || age_us < -window_us_) {
    last_refusal_ = "utime " + std::to_string(t.utime_us) + " is " + std::to_string(age_us / 1000) +
                    " ms from this host's clock (window " + std::to_string(window_us_ / 1000) +
                    " ms)";
    return AuthVerdict::kReplayed;
  }
  Seen* slot = nullptr;
  Seen* oldest = &seen_[0];
  for (Seen& s : seen_) {
    if (s.session == t.session && s.last_use > 0) slot = &s;
    if (s.last_use < oldest->last_use) oldest = &s;
  }
  if (slot) {
    if (t.counter <= slot->counter) {
      last_refusal_ = "counter " + std::to_string(t.counter) + " not above " +
                      std::to_string(slot->counter) + " of its session";
      return AuthVerdict::kReplayed;
    }
  } else {
    slot = oldest;  // a new sender (e.g. a restarted controller): authentic and in the window
    slot->session = t.session;
  }
  slot->counter = t.counter;
  slot->last_use = uses_;
  return AuthVerdict::kAuthentic;
}

}  // namespace evoloco
