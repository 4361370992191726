#pragma once
// A versioned, checksummed container of named entries (arrays with a dtype and shape, scalars,
// strings, raw bytes): the one on-disk format for network weights, optimiser state and checkpoints.
//
// File layout (all integers little-endian):
//   magic "RLRPARC1" (8 bytes), u32 format version, u64 payload size,
//   payload = entries...,
//   u64 checksum: FNV-1a 64 of every byte before it.
// Entry: u32 key length, key bytes, u8 kind, then
//   array:  u8 dtype, u32 rank, rank x i64 dims, u64 byte count, raw little-endian elements;
//   u64 / i64 / f64: 8 bytes;
//   string / bytes: u64 byte count, bytes.
// FNV-1a detects every single-byte change (each step is a bijection of the running hash), so a
// flipped byte anywhere is reported as corruption rather than read as garbage weights.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/rng.hpp"

namespace rlrepro {

inline constexpr char kArchiveMagic[9] = "RLRPARC1";
inline constexpr uint32_t kArchiveVersion = 1;

enum class ArchiveKind : uint8_t { Array = 1, U64 = 2, I64 = 3, F64 = 4, String = 5, Bytes = 6 };
enum class ArchiveDtype : uint8_t { F32 = 1, F64 = 2, I32 = 3, I64 = 4, U8 = 5, U64 = 6 };

const char* archive_kind_name(ArchiveKind k);
const char* archive_dtype_name(ArchiveDtype d);

// The dtype tag of an element type; only the six supported types have one.
template <typename T> struct ArchiveDtypeOf;
template <> struct ArchiveDtypeOf<float> { static constexpr ArchiveDtype value = ArchiveDtype::F32; };
template <> struct ArchiveDtypeOf<double> { static constexpr ArchiveDtype value = ArchiveDtype::F64; };
template <> struct ArchiveDtypeOf<int32_t> { static constexpr ArchiveDtype value = ArchiveDtype::I32; };
template <> struct ArchiveDtypeOf<int64_t> { static constexpr ArchiveDtype value = ArchiveDtype::I64; };
template <> struct ArchiveDtypeOf<uint8_t> { static constexpr ArchiveDtype value = ArchiveDtype::U8; };
template <> struct ArchiveDtypeOf<uint64_t> { static constexpr ArchiveDtype value = ArchiveDtype::U64; };

// "[a,b,c]", as the error messages print shapes.
std::string format_shape(const std::vector<int64_t>& shape);

class ArchiveWriter {
 public:
  // T in {float, double, int32_t, int64_t, uint8_t, uint64_t}; shape [] is a single element.
  template <typename T> void put_array(const std::string& key, const T* data, std::vector<int64_t> shape);
  void put_u64(const std::string& key, uint64_t v);
  void put_i64(const std::string& key, int64_t v);
  void put_f64(const std::string& key, double v);
  void put_string(const std::string& key, const std::string& v);
  void put_bytes(const std::string& key, const void* data, size_t n);

  bool has(const std::string& key) const { return index_.count(key) != 0; }
  std::string serialize() const;
  void write(const std::filesystem::path& path) const;  // atomic (write_file_atomic)

 private:
  // Starts an entry (key, kind) in the payload after checking the key is new and non-empty.
  void begin_entry(const std::string& key, ArchiveKind kind);
  std::string payload_;
  std::map<std::string, size_t> index_;  // key -> offset of its entry in payload_, for uniqueness
};

class ArchiveReader {
 public:
  // Errors mention "truncated" / "corrupted (checksum mismatch)" / "not an rlrepro archive" /
  // "unsupported version N", and name the file.
  static ArchiveReader open(const std::filesystem::path& path);
  static ArchiveReader from_bytes(std::string bytes, std::string source_name);

  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;  // sorted
  const std::string& source_name() const { return source_; }
  ArchiveKind kind(const std::string& key) const;
  ArchiveDtype dtype(const std::string& key) const;  // arrays only
  std::vector<int64_t> shape(const std::string& key) const;  // arrays only

  // Error: "<source>: entry '<key>' has shape [a,b], expected [c,d]" / wrong dtype / missing key.
  template <typename T> void get_array(const std::string& key, T* out, const std::vector<int64_t>& expected_shape) const;
  template <typename T> std::vector<T> get_vector(const std::string& key) const;  // any shape, flattened
  uint64_t get_u64(const std::string& key) const;
  int64_t get_i64(const std::string& key) const;
  double get_f64(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  std::string get_bytes(const std::string& key) const;

 private:
  struct Entry {
    ArchiveKind kind{};
    ArchiveDtype dtype{};
    std::vector<int64_t> shape;
    size_t data_offset = 0;  // into bytes_
    size_t data_size = 0;
  };
  ArchiveReader() = default;
  const Entry& entry(const std::string& key, ArchiveKind expected) const;
  const Entry& array_entry(const std::string& key, ArchiveDtype expected) const;
  std::string bytes_;
  std::string source_;
  std::map<std::string, Entry> entries_;
};

// Every field of an Rng::State under "<prefix>.s", "<prefix>.has_spare", "<prefix>.spare", so a
// checkpoint restores each generator exactly (the Box-Muller spare included).
void put_rng_state(ArchiveWriter& w, const std::string& prefix, const Rng::State& state);
Rng::State get_rng_state(const ArchiveReader& r, const std::string& prefix);

}  // namespace rlrepro
