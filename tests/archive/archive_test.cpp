#include "core/archive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro {
namespace {

// Runs `f`, which must throw rlrepro::Error, and returns the message (empty if nothing was thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// An independent FNV-1a 64 (offset basis and prime from the FNV reference, isthe.com/chongo/tech/comp/fnv),
// so tests can forge archives whose checksum is right but whose content is not.
uint64_t reference_fnv1a64(const std::string& s, size_t n) {
  uint64_t h = 14695981039346656037ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(s[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

void reseal(std::string& bytes) {
  const uint64_t h = reference_fnv1a64(bytes, bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

// A small archive with one entry of every kind; used by the corruption sweeps.
std::string small_archive() {
  ArchiveWriter w;
  const float f[3] = {1.5f, -2.0f, 0.25f};
  w.put_array<float>("w", f, {3});
  w.put_u64("step", 7);
  w.put_i64("neg", -3);
  w.put_f64("lr", 1e-3);
  w.put_string("name", "adam");
  w.put_bytes("raw", "\x01\x02", 2);
  return w.serialize();
}

template <typename T>
void expect_array_round_trip(std::vector<T> values, std::vector<int64_t> shape) {
  ArchiveWriter w;
  w.put_array<T>("a", values.data(), shape);
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "mem");
  EXPECT_EQ(r.shape("a"), shape);
  EXPECT_EQ(r.dtype("a"), ArchiveDtypeOf<T>::value);
  std::vector<T> out(values.size());
  r.get_array<T>("a", out.data(), shape);
  EXPECT_EQ(std::memcmp(out.data(), values.data(), values.size() * sizeof(T)), 0);
  EXPECT_EQ(r.get_vector<T>("a"), values);
}

TEST(Archive, ArrayRoundTripEveryDtype) {
  expect_array_round_trip<float>({1.0f, -0.0f, std::numeric_limits<float>::denorm_min(), 3.4e38f, -7.25f, 1e-30f}, {2, 3});
  expect_array_round_trip<double>({M_PI, -1e300, std::numeric_limits<double>::infinity(), 0.1}, {4});
  expect_array_round_trip<int32_t>({std::numeric_limits<int32_t>::min(), -1, 0, std::numeric_limits<int32_t>::max()}, {2, 1, 2});
  expect_array_round_trip<int64_t>({std::numeric_limits<int64_t>::min(), 42}, {1, 2});
  expect_array_round_trip<uint8_t>({0, 1, 127, 128, 255}, {5});
  expect_array_round_trip<uint64_t>({std::numeric_limits<uint64_t>::max(), 0x0123456789ABCDEFULL}, {2});
}

TEST(Archive, ScalarShapeAndEmptyArray) {
  ArchiveWriter w;
  const double one = 2.5;
  w.put_array<double>("scalar", &one, {});
  w.put_array<float>("empty", static_cast<const float*>(nullptr), {0, 4});
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "mem");
  double out = 0;
  r.get_array<double>("scalar", &out, {});
  EXPECT_EQ(out, 2.5);
  EXPECT_EQ(r.shape("empty"), (std::vector<int64_t>{0, 4}));
  EXPECT_TRUE(r.get_vector<float>("empty").empty());
}

TEST(Archive, NanBitPatternSurvives) {
  // A payload NaN with a chosen mantissa: the round trip must be bitwise, not merely "is NaN".
  const uint64_t bits = 0x7FF8000000000123ULL;
  double nan;
  std::memcpy(&nan, &bits, 8);
  ArchiveWriter w;
  w.put_f64("x", nan);
  const double back = ArchiveReader::from_bytes(w.serialize(), "mem").get_f64("x");
  uint64_t back_bits;
  std::memcpy(&back_bits, &back, 8);
  EXPECT_EQ(back_bits, bits);
}

TEST(Archive, ScalarsStringsBytesRoundTrip) {
  ArchiveWriter w;
  w.put_u64("u", std::numeric_limits<uint64_t>::max());
  w.put_i64("i", std::numeric_limits<int64_t>::min());
  w.put_f64("f", -0.0);
  w.put_string("s", std::string("with\0nul and ünïcode", 21));
  w.put_string("empty", "");
  const std::string raw("\x00\xFF\x10\x80", 4);
  w.put_bytes("b", raw.data(), raw.size());
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "mem");
  EXPECT_EQ(r.get_u64("u"), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(r.get_i64("i"), std::numeric_limits<int64_t>::min());
  EXPECT_TRUE(std::signbit(r.get_f64("f")));
  EXPECT_EQ(r.get_string("s"), std::string("with\0nul and ünïcode", 21));
  EXPECT_EQ(r.get_string("empty"), "");
  EXPECT_EQ(r.get_bytes("b"), raw);
  EXPECT_EQ(r.keys(), (std::vector<std::string>{"b", "empty", "f", "i", "s", "u"}));
  EXPECT_TRUE(r.has("u"));
  EXPECT_FALSE(r.has("v"));
}

TEST(Archive, FileRoundTripIsAtomicWrite) {
  const auto dir = std::filesystem::temp_directory_path() / ("rlrepro_archive_test_" + std::to_string(::getpid()));
  const auto path = dir / "sub" / "a.rla";
  ArchiveWriter w;
  w.put_u64("n", 5);
  w.write(path);
  EXPECT_EQ(ArchiveReader::open(path).get_u64("n"), 5u);
  EXPECT_EQ(read_file(path), w.serialize());
  // No temporary left behind beside the file.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(Archive, LayoutMatchesTheDocumentedFormat) {
  // Empty archive: 8 magic + 4 version + 8 payload size + 8 checksum.
  const std::string b = ArchiveWriter().serialize();
  ASSERT_EQ(b.size(), 28u);
  EXPECT_EQ(b.substr(0, 8), "RLRPARC1");
  uint32_t version;
  std::memcpy(&version, b.data() + 8, 4);
  EXPECT_EQ(version, 1u);
  uint64_t payload, sum;
  std::memcpy(&payload, b.data() + 12, 8);
  std::memcpy(&sum, b.data() + 20, 8);
  EXPECT_EQ(payload, 0u);
  EXPECT_EQ(sum, reference_fnv1a64(b, 20));
}

TEST(Archive, DuplicateAndInvalidPutsAreRejected) {
  ArchiveWriter w;
  w.put_u64("k", 1);
  EXPECT_TRUE(contains(error_of([&] { w.put_f64("k", 2.0); }), "duplicate key 'k'"));
  EXPECT_TRUE(contains(error_of([&] { w.put_u64("", 2); }), "key must not be empty"));
  const float x = 0;
  EXPECT_TRUE(contains(error_of([&] { w.put_array<float>("neg", &x, {-1}); }), "negative dimension"));
  // The failed puts left nothing behind: the archive still holds exactly one entry.
  EXPECT_EQ(ArchiveReader::from_bytes(w.serialize(), "mem").keys(), std::vector<std::string>{"k"});
}

TEST(Archive, MissingKeyKindDtypeAndShapeMessages) {
  ArchiveWriter w;
  const float f[6] = {};
  w.put_array<float>("layer0.weight", f, {2, 3});
  w.put_u64("step", 1);
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "net.rla");
  float out[6];
  EXPECT_EQ(error_of([&] { r.get_array<float>("layer0.weight", out, {3, 2}); }),
            "net.rla: entry 'layer0.weight' has shape [2,3], expected [3,2]");
  double dout[6];
  EXPECT_EQ(error_of([&] { r.get_array<double>("layer0.weight", dout, {2, 3}); }),
            "net.rla: entry 'layer0.weight' has dtype float32, expected float64");
  EXPECT_EQ(error_of([&] { r.get_vector<int32_t>("layer0.weight"); }),
            "net.rla: entry 'layer0.weight' has dtype float32, expected int32");
  EXPECT_EQ(error_of([&] { r.get_array<float>("layer1.weight", out, {2, 3}); }), "net.rla: missing key 'layer1.weight'");
  EXPECT_EQ(error_of([&] { r.get_f64("step"); }), "net.rla: entry 'step' is u64, expected f64");
  EXPECT_EQ(error_of([&] { r.shape("step"); }), "net.rla: entry 'step' is u64, expected array");
  EXPECT_EQ(error_of([&] { r.get_u64("layer0.weight"); }), "net.rla: entry 'layer0.weight' is array, expected u64");
  EXPECT_EQ(error_of([&] { r.get_string("nope"); }), "net.rla: missing key 'nope'");
}

TEST(Archive, WrongMagicIsNotAnArchive) {
  EXPECT_EQ(error_of([] { ArchiveReader::from_bytes("{\"json\": true, \"padding\": 1234567890}", "x.json"); }),
            "x.json: not an rlrepro archive (bad magic)");
  EXPECT_EQ(error_of([] { ArchiveReader::from_bytes("abc", "short.bin"); }), "short.bin: not an rlrepro archive (bad magic)");
}

TEST(Archive, NewerVersionIsUnsupported) {
  std::string b = small_archive();
  const uint32_t v2 = 2;
  std::memcpy(b.data() + 8, &v2, 4);
  reseal(b);  // a genuine newer file: its checksum is right
  EXPECT_EQ(error_of([&] { ArchiveReader::from_bytes(b, "new.rla"); }),
            "new.rla: unsupported version 2 (this build reads version 1)");
}

TEST(Archive, EveryTruncationIsReportedAsTruncated) {
  const std::string b = small_archive();
  for (size_t len = 0; len < b.size(); ++len) {
    const std::string msg = error_of([&] { ArchiveReader::from_bytes(b.substr(0, len), "cut.rla"); });
    EXPECT_TRUE(contains(msg, "cut.rla: truncated archive")) << "length " << len << ": '" << msg << "'";
  }
}

TEST(Archive, TrailingBytesAreCorruption) {
  const std::string b = small_archive() + "x";
  EXPECT_TRUE(contains(error_of([&] { ArchiveReader::from_bytes(b, "long.rla"); }), "long.rla: corrupted archive (1 unexpected bytes"));
}

TEST(Archive, EveryFlippedByteAndBitIsDetected) {
  const std::string b = small_archive();
  ASSERT_NO_THROW(ArchiveReader::from_bytes(b, "ok"));
  for (size_t i = 0; i < b.size(); ++i) {
    for (int mask : {0xFF, 0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x80}) {
      std::string bad = b;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      const std::string msg = error_of([&] { ArchiveReader::from_bytes(bad, "flip.rla"); });
      // Which message is right depends on where the byte sits: magic, version, payload size, or the rest.
      std::string expected;
      if (i < 8) expected = "flip.rla: not an rlrepro archive";
      else if (i < 12) expected = "flip.rla: unsupported version";
      else if (i < 20) expected = "";  // a wrong size reads as truncated or as trailing bytes
      else expected = "flip.rla: corrupted (checksum mismatch)";
      if (expected.empty()) {
        EXPECT_TRUE(contains(msg, "flip.rla: truncated archive") || contains(msg, "flip.rla: corrupted archive"))
            << "byte " << i << " mask " << mask << ": '" << msg << "'";
      } else {
        EXPECT_TRUE(contains(msg, expected)) << "byte " << i << " mask " << mask << ": '" << msg << "'";
      }
    }
  }
}

TEST(Archive, StructurallyBrokenPayloadWithValidChecksumIsRejected) {
  // A writer bug (not storage damage) can produce a checksummed but malformed payload; the reader
  // must still refuse it rather than read past the entry. Entry "w" starts right after the 20-byte
  // header: u32 key length (1), 'w', kind, dtype, u32 rank, i64 dim 3, u64 byte count 12.
  std::string b = small_archive();
  const size_t byte_count_at = 20 + 4 + 1 + 1 + 1 + 4 + 8;
  uint64_t n;
  std::memcpy(&n, b.data() + byte_count_at, 8);
  ASSERT_EQ(n, 12u);
  n = 16;
  std::memcpy(b.data() + byte_count_at, &n, 8);
  reseal(b);
  EXPECT_EQ(error_of([&] { ArchiveReader::from_bytes(b, "bad.rla"); }),
            "bad.rla: corrupted archive: entry 'w' holds 16 bytes, but shape [3] of float32 needs 12");

  std::string k = small_archive();
  k[20 + 4 + 1] = 9;  // kind byte of entry "w"
  reseal(k);
  EXPECT_EQ(error_of([&] { ArchiveReader::from_bytes(k, "bad.rla"); }), "bad.rla: corrupted archive: entry 'w' has unknown kind 9");

  std::string len = small_archive();
  const uint32_t huge = 1000000;
  std::memcpy(len.data() + 20, &huge, 4);  // key length of entry "w"
  reseal(len);
  EXPECT_TRUE(contains(error_of([&] { ArchiveReader::from_bytes(len, "bad.rla"); }), "bad.rla: corrupted archive: key runs past the end"));
}

TEST(Archive, MissingFileNamesThePath) {
  EXPECT_TRUE(contains(error_of([] { ArchiveReader::open("/nonexistent/dir/x.rla"); }), "/nonexistent/dir/x.rla"));
}

TEST(Archive, RngStateRoundTripResumesTheStreamExactly) {
  Rng rng(123, 4);
  rng.normal();  // leaves a Box-Muller spare in the state, which must survive too
  ASSERT_TRUE(rng.state().has_spare);
  ArchiveWriter w;
  put_rng_state(w, "rng.explore", rng.state());
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "ckpt");
  Rng resumed(999);
  resumed.set_state(get_rng_state(r, "rng.explore"));
  EXPECT_EQ(resumed.state(), rng.state());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(resumed.normal(), rng.normal());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(resumed.next_u64(), rng.next_u64());
  EXPECT_TRUE(contains(error_of([&] { get_rng_state(r, "rng.env"); }), "ckpt: missing key 'rng.env.s'"));
}

}  // namespace
}  // namespace rlrepro
