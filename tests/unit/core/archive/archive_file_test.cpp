// The archive file: round trip, and clear errors for corrupt, truncated and foreign files.
#include "core/archive/archive_file.h"

#include <gtest/gtest.h>
#include <evoloco/evolver_progress_t.hpp>

#include <fstream>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

archive_t sample() {
  archive_t a;
  a.utime = 1;
  a.seq = 2;
  a.robot = "anymal";
  a.gait = "trot";
  a.num_inputs = 2;
  a.num_hidden = 1;
  a.num_outputs = 1;  // P = 1 * 3 + 1 * 2 = 5
  a.activation = "tanh";
  a.config_text = "[gait]\nname = trot\n";
  a.num_cells = 3;
  a.cells.resize(3);
  a.cells[1].filled = true;
  a.cells[1].fitness = 1.5;
  a.cells[1].heading_rad = 0.3;
  a.cells[1].final_x = 2;
  a.cells[1].num_params = 5;
  a.cells[1].params = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f};
  set_archive_id(a);
  return a;
}

void write(const std::filesystem::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::string load_error(const std::filesystem::path& p) {
  try {
    load_archive(p);
  } catch (const ArchiveError& e) {
    return e.what();
  }
  return "";
}

TEST(ArchiveFile, RoundTripIsTheLcmEncoding) {
  testing::ScratchDir dir("archive_file");
  const archive_t a = sample();
  save_archive(dir.path() / "a.lcmbin", a);
  const archive_t b = load_archive(dir.path() / "a.lcmbin");
  EXPECT_EQ(b.archive_id, a.archive_id);
  EXPECT_EQ(b.cells[1].params, a.cells[1].params);
  EXPECT_EQ(encode_archive(b), encode_archive(a));
  EXPECT_EQ(std::filesystem::file_size(dir.path() / "a.lcmbin"),
            static_cast<uintmax_t>(a.getEncodedSize()));
  // The id changes with the contents.
  archive_t c = a;
  c.cells[1].params[2] = 0.31f;
  EXPECT_NE(compute_archive_id(c), a.archive_id);
}

TEST(ArchiveFile, TruncatedFile) {
  testing::ScratchDir dir("archive_file");
  auto bytes = encode_archive(sample());
  bytes.resize(bytes.size() - 7);
  write(dir.path() / "t.lcmbin", bytes);
  EXPECT_NE(load_error(dir.path() / "t.lcmbin").find("truncated"), std::string::npos);
  write(dir.path() / "tiny.lcmbin", {1, 2, 3});
  EXPECT_NE(load_error(dir.path() / "tiny.lcmbin").find("truncated"), std::string::npos);
}

TEST(ArchiveFile, ForeignFile) {
  testing::ScratchDir dir("archive_file");
  evolver_progress_t p{};
  p.gait = "trot";
  std::vector<uint8_t> bytes(p.getEncodedSize());
  p.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  write(dir.path() / "f.lcmbin", bytes);
  const auto err = load_error(dir.path() / "f.lcmbin");
  EXPECT_NE(err.find("foreign"), std::string::npos) << err;
  EXPECT_NE(err.find("f.lcmbin"), std::string::npos) << err;
  write(dir.path() / "text.lcmbin", {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
  EXPECT_NE(load_error(dir.path() / "text.lcmbin").find("foreign"), std::string::npos);
}

TEST(ArchiveFile, CorruptFile) {
  testing::ScratchDir dir("archive_file");
  // A changed parameter: decodes, but the content hash no longer matches.
  archive_t changed = sample();
  changed.cells[1].params[2] = 0.31f;
  write(dir.path() / "c.lcmbin", encode_archive(changed));
  EXPECT_NE(load_error(dir.path() / "c.lcmbin").find("does not match"), std::string::npos);
  // Any flipped byte gives an error naming the file (corrupt, truncated or foreign).
  const auto good = encode_archive(sample());
  // Not covered by the id: fingerprint-checked header, utime and seq (bytes 8..23) and
  // wall_s, at byte 110 for this sample (after id, robot, gait, shape, activation, seed,
  // evaluations and steps).
  const size_t wall_s_at = 24 + (4 + 17) + (4 + 7) + (4 + 5) + 12 + (4 + 5) + 24;
  {
    auto w = good;
    w[wall_s_at] ^= 0x01;
    archive_t t;
    ASSERT_GT(t.decode(w.data(), 0, static_cast<int>(w.size())), 0);
    ASSERT_NE(t.wall_s, sample().wall_s) << "wall_s is not where the test expects it";
  }
  for (size_t i = 0; i < good.size(); ++i) {
    if ((i >= 8 && i < 24) || (i >= wall_s_at && i < wall_s_at + 8)) continue;
    auto bad = good;
    bad[i] ^= 0x5a;
    write(dir.path() / "b.lcmbin", bad);
    const auto err = load_error(dir.path() / "b.lcmbin");
    if (err.empty()) {  // only a byte without meaning (a string's terminating NUL) may pass
      EXPECT_EQ(encode_archive(load_archive(dir.path() / "b.lcmbin")), good) << "byte " << i;
    } else {
      EXPECT_NE(err.find("b.lcmbin"), std::string::npos) << err;
    }
  }
  auto bytes = good;
  // Trailing garbage.
  bytes = encode_archive(sample());
  bytes.push_back(0);
  write(dir.path() / "g.lcmbin", bytes);
  EXPECT_NE(load_error(dir.path() / "g.lcmbin").find("trailing"), std::string::npos);
  // Parameter count that does not fit the network shape.
  archive_t a = sample();
  a.num_hidden = 2;
  set_archive_id(a);
  write(dir.path() / "s.lcmbin", encode_archive(a));
  EXPECT_NE(load_error(dir.path() / "s.lcmbin").find("parameters"), std::string::npos);
  EXPECT_NE(load_error(dir.path() / "missing.lcmbin").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace evoloco
