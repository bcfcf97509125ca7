// Frame files (frame/frame.cpp): a written frame reads back equal in
// every field, bit for bit; a file cut short at ANY byte fails with an error
// naming the file (never a partly filled Frame); a bad magic, an unknown
// format version and inconsistent cell arrays are refused; writing is atomic
// (no .tmp left behind; a failed write leaves the old file intact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

#include "frame/frame.hpp"

using granfem::frame::Frame;
using granfem::frame::read_frame;
using granfem::frame::write_frame;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  fs::path d = fs::path(GRANFEM_BINARY_DIR) / "test_frame_io";
  fs::create_directories(d);
  return d;
}

// Every field set, with values that catch byte-order and width slips
// (negative, subnormal, large step, non-ASCII-free names of unusual length).
Frame sample() {
  Frame f;
  f.time = 1.2345678901234567e-3;
  f.step = (std::int64_t{1} << 40) + 7;
  f.x = {0.0, 1e-3, 2e-3, 0.5e-3, -0.0};
  f.y = {0.0, 0.0, 1e-3, 2e-3, std::numeric_limits<double>::denorm_min()};
  f.ux = {1e-9, -2e-9, 3e-9, 0, 0};
  f.uy = {0, 0, 0, -1e-12, 5e-300};
  f.offset = {0, 4, 7};
  f.conn = {0, 1, 2, 3, 1, 4, 2};
  f.cell_body = {0, 1};
  f.cell_fields["von_mises"] = {1.5e8, 2.5e7};
  f.cell_fields["pressure"] = {-3.0, 4.0};
  f.bodies = {{1e-3, 2e-3, 0}, {3e-3, 4e-3, 2}};
  f.contacts = {{0, 1, 12.5, -0.25, 1.5e-3, 2.5e-3}, {1, -2, 3.0, 0.0, 3e-3, 0.0}};
  f.walls = {{{0.0, 0.3048}, {0.0, 0.0}}, {{0.0, 0.1, 0.2}, {0.04318, 0.044, 0.04318}}};
  f.scalars["kinetic_energy"] = 7.25e-6;
  f.scalars["t_wall"] = 0.0;
  f.x_min = 0, f.x_max = 0.3048, f.y_min = -1e-3, f.y_max = 0.04318;
  return f;
}

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<char>& b, std::size_t n) {
  std::ofstream os(p, std::ios::binary | std::ios::trunc);
  os.write(b.data(), static_cast<std::streamsize>(n));
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << what;
}

}  // namespace

TEST(FrameIo, RoundTripPreservesEveryFieldBitForBit) {
  const Frame f = sample();
  const std::string path = (dir() / "roundtrip.gfrm").string();
  write_frame(path, f);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Frame g = read_frame(path);
  EXPECT_EQ(std::memcmp(&f.time, &g.time, sizeof f.time), 0);
  EXPECT_EQ(g.step, f.step);
  expect_same_bits(g.x, f.x, "x");
  expect_same_bits(g.y, f.y, "y");
  expect_same_bits(g.ux, f.ux, "ux");
  expect_same_bits(g.uy, f.uy, "uy");
  EXPECT_TRUE(std::signbit(g.x[4])) << "-0.0 keeps its sign";
  EXPECT_EQ(g.offset, f.offset);
  EXPECT_EQ(g.conn, f.conn);
  EXPECT_EQ(g.cell_body, f.cell_body);
  ASSERT_EQ(g.cell_fields.size(), 2u);
  expect_same_bits(g.cell_fields.at("von_mises"), f.cell_fields.at("von_mises"), "von_mises");
  expect_same_bits(g.cell_fields.at("pressure"), f.cell_fields.at("pressure"), "pressure");
  ASSERT_EQ(g.bodies.size(), 2u);
  EXPECT_EQ(g.bodies[1].cx, 3e-3);
  EXPECT_EQ(g.bodies[1].group, 2);
  ASSERT_EQ(g.contacts.size(), 2u);
  EXPECT_EQ(g.contacts[1].body_b, -2);
  EXPECT_EQ(g.contacts[0].ft, -0.25);
  EXPECT_EQ(g.contacts[0].py, 2.5e-3);
  ASSERT_EQ(g.walls.size(), 2u);
  expect_same_bits(g.walls[1].y, f.walls[1].y, "wall 1 y");
  EXPECT_EQ(g.scalars, f.scalars);
  EXPECT_EQ(g.x_max, 0.3048);
  EXPECT_EQ(g.y_min, -1e-3);
  EXPECT_EQ(g.n_cells(), 2);
  EXPECT_EQ(g.n_nodes(), 5);
}

TEST(FrameIo, FileBytesAreThoseOfTheValues) {
  // Two frames of the same values, one built in memory scribbled with 0xAB
  // beforehand (as a reused heap block would be), must give the same file
  // bytes: no struct written raw may carry undefined padding. With BodyState's
  // 4 padding bytes unnamed, the file held the scribble (and stale heap
  // contents in real runs: frames of identical runs differed in 198 bytes).
  const auto body_in = [](unsigned char fill) {
    alignas(granfem::frame::BodyState) unsigned char buf[sizeof(granfem::frame::BodyState)];
    std::memset(buf, fill, sizeof buf);
    granfem::frame::BodyState* b = new (buf) granfem::frame::BodyState;  // default-initialised: padding keeps the fill
    b->cx = 1e-3;
    b->cy = 2e-3;
    b->group = 1;
    return *b;
  };
  Frame a = sample(), b = sample();
  a.bodies = {body_in(0x00)};
  b.bodies = {body_in(0xAB)};
  const std::string pa = (dir() / "bytes_a.gfrm").string(), pb = (dir() / "bytes_b.gfrm").string();
  write_frame(pa, a);
  write_frame(pb, b);
  EXPECT_EQ(bytes_of(pa), bytes_of(pb));
}

TEST(FrameIo, EmptyFrameRoundTrips) {
  const std::string path = (dir() / "empty.gfrm").string();
  write_frame(path, Frame{});
  const Frame g = read_frame(path);
  EXPECT_EQ(g.n_cells(), 0);
  EXPECT_EQ(g.n_nodes(), 0);
  EXPECT_TRUE(g.cell_fields.empty());
}

TEST(FrameIo, TruncationAtAnyByteFailsNamingTheFile) {
  const fs::path full = dir() / "full.gfrm";
  write_frame(full.string(), sample());
  const auto b = bytes_of(full);
  ASSERT_GT(b.size(), 100u);
  const fs::path cut = dir() / "cut.gfrm";
  // Every prefix, 0 .. size-1 bytes: each must throw, none may return a frame.
  for (std::size_t n = 0; n < b.size(); ++n) {
    write_bytes(cut, b, n);
    try {
      (void)read_frame(cut.string());
      ADD_FAILURE() << "a frame cut to " << n << " of " << b.size() << " bytes was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << "at " << n << ": " << e.what();
    }
  }
}

TEST(FrameIo, BadMagicAndVersionAreRefused) {
  const fs::path p = dir() / "magic.gfrm";
  write_frame(p.string(), sample());
  auto b = bytes_of(p);
  auto bad = b;
  bad[0] = 'X';
  write_bytes(p, bad, bad.size());
  try {
    read_frame(p.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "frame file " + p.string() + ": not a granfem frame (bad magic)");
  }
  bad = b;
  bad[4] = 99;  // version field follows the 4-byte magic
  write_bytes(p, bad, bad.size());
  try {
    read_frame(p.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "frame file " + p.string() + ": unsupported frame format version");
  }
  EXPECT_THROW(read_frame((dir() / "does_not_exist.gfrm").string()), std::runtime_error);
}

TEST(FrameIo, InconsistentCellArraysAreRefused) {
  Frame f = sample();
  f.cell_body.push_back(3);  // 3 bodies entries for 2 cells
  const fs::path p = dir() / "inconsistent.gfrm";
  write_frame(p.string(), f);
  try {
    read_frame(p.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "frame file " + p.string() + ": inconsistent cell arrays");
  }
}

TEST(FrameIo, FailedWriteLeavesTheOldFileIntact) {
  const fs::path p = dir() / "keep.gfrm";
  write_frame(p.string(), sample());
  const auto before = bytes_of(p);
  // A directory named like the temporary file makes opening it fail.
  fs::create_directories(p.string() + ".tmp");
  EXPECT_THROW(write_frame(p.string(), Frame{}), std::runtime_error);
  EXPECT_EQ(bytes_of(p), before);
  fs::remove_all(p.string() + ".tmp");
}
