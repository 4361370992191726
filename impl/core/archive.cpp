#include "core/archive.hpp"

#include <bit>
#include <cstring>
#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro {

// Elements are copied with memcpy, which is the little-endian layout of the format only here.
static_assert(std::endian::native == std::endian::little, "the archive format assumes a little-endian host");

namespace {

constexpr size_t kMagicSize = 8;
constexpr size_t kHeaderSize = kMagicSize + 4 + 8;  // magic, version, payload size
constexpr size_t kChecksumSize = 8;
constexpr uint32_t kMaxRank = 16;

uint64_t fnv1a64(const char* data, size_t n) {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<uint8_t>(data[i]);
    h *= 0x100000001B3ULL;
  }
  return h;
}

template <typename U>
void append_le(std::string& out, U v) {
  char buf[sizeof(U)];
  std::memcpy(buf, &v, sizeof(U));
  out.append(buf, sizeof(U));
}

size_t dtype_size(ArchiveDtype d) {
  switch (d) {
    case ArchiveDtype::F32: return 4;
    case ArchiveDtype::F64: return 8;
    case ArchiveDtype::I32: return 4;
    case ArchiveDtype::I64: return 8;
    case ArchiveDtype::U8: return 1;
    case ArchiveDtype::U64: return 8;
  }
  return 0;
}

bool valid_kind(uint8_t k) { return k >= 1 && k <= 6; }
bool valid_dtype(uint8_t d) { return d >= 1 && d <= 6; }

// Reads fields of the payload, failing with the source and the entry being parsed on overrun.
class Cursor {
 public:
  Cursor(const std::string& bytes, size_t begin, size_t end, const std::string& source)
      : bytes_(bytes), pos_(begin), end_(end), source_(source) {}
  bool done() const { return pos_ == end_; }
  size_t pos() const { return pos_; }
  template <typename U>
  U read(const char* what) {
    need(sizeof(U), what);
    U v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(U));
    pos_ += sizeof(U);
    return v;
  }
  std::string read_string(size_t n, const char* what) {
    need(n, what);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void skip(size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  void set_context(std::string key) { key_ = std::move(key); }

 private:
  void need(size_t n, const char* what) const {
    if (n > end_ - pos_) {
      fail(source_, ": corrupted archive: ", what, key_.empty() ? "" : cat(" of entry '", key_, "'"),
           " runs past the end of the payload (offset ", pos_, ")");
    }
  }
  const std::string& bytes_;
  size_t pos_;
  size_t end_;
  const std::string& source_;
  std::string key_;
};

}  // namespace

const char* archive_kind_name(ArchiveKind k) {
  switch (k) {
    case ArchiveKind::Array: return "array";
    case ArchiveKind::U64: return "u64";
    case ArchiveKind::I64: return "i64";
    case ArchiveKind::F64: return "f64";
    case ArchiveKind::String: return "string";
    case ArchiveKind::Bytes: return "bytes";
  }
  return "unknown";
}

const char* archive_dtype_name(ArchiveDtype d) {
  switch (d) {
    case ArchiveDtype::F32: return "float32";
    case ArchiveDtype::F64: return "float64";
    case ArchiveDtype::I32: return "int32";
    case ArchiveDtype::I64: return "int64";
    case ArchiveDtype::U8: return "uint8";
    case ArchiveDtype::U64: return "uint64";
  }
  return "unknown";
}

std::string format_shape(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

// ---------------------------------------------------------------------------------------------
// Writer

void ArchiveWriter::begin_entry(const std::string& key, ArchiveKind kind) {
  if (key.empty()) fail("archive: entry key must not be empty");
  if (key.size() > std::numeric_limits<uint32_t>::max()) fail("archive: entry key is too long");
  if (!index_.emplace(key, payload_.size()).second) fail("archive: duplicate key '", key, "'");
  append_le<uint32_t>(payload_, static_cast<uint32_t>(key.size()));
  payload_ += key;
  append_le<uint8_t>(payload_, static_cast<uint8_t>(kind));
}

template <typename T>
void ArchiveWriter::put_array(const std::string& key, const T* data, std::vector<int64_t> shape) {
  if (shape.size() > kMaxRank) fail("archive: entry '", key, "' has rank ", shape.size(), " (at most ", kMaxRank, ")");
  uint64_t count = 1;
  for (int64_t d : shape) {
    if (d < 0) fail("archive: entry '", key, "' has a negative dimension in shape ", format_shape(shape));
    count *= static_cast<uint64_t>(d);
  }
  if (count > 0 && data == nullptr) fail("archive: entry '", key, "' has no data for shape ", format_shape(shape));
  begin_entry(key, ArchiveKind::Array);
  append_le<uint8_t>(payload_, static_cast<uint8_t>(ArchiveDtypeOf<T>::value));
  append_le<uint32_t>(payload_, static_cast<uint32_t>(shape.size()));
  for (int64_t d : shape) append_le<int64_t>(payload_, d);
  const uint64_t nbytes = count * sizeof(T);
  append_le<uint64_t>(payload_, nbytes);
  if (nbytes) payload_.append(reinterpret_cast<const char*>(data), nbytes);
}

void ArchiveWriter::put_u64(const std::string& key, uint64_t v) {
  begin_entry(key, ArchiveKind::U64);
  append_le<uint64_t>(payload_, v);
}

void ArchiveWriter::put_i64(const std::string& key, int64_t v) {
  begin_entry(key, ArchiveKind::I64);
  append_le<int64_t>(payload_, v);
}

void ArchiveWriter::put_f64(const std::string& key, double v) {
  begin_entry(key, ArchiveKind::F64);
  append_le<double>(payload_, v);
}

void ArchiveWriter::put_string(const std::string& key, const std::string& v) {
  begin_entry(key, ArchiveKind::String);
  append_le<uint64_t>(payload_, v.size());
  payload_ += v;
}

void ArchiveWriter::put_bytes(const std::string& key, const void* data, size_t n) {
  if (n > 0 && data == nullptr) fail("archive: entry '", key, "' has no data");
  begin_entry(key, ArchiveKind::Bytes);
  append_le<uint64_t>(payload_, n);
  if (n) payload_.append(static_cast<const char*>(data), n);
}

std::string ArchiveWriter::serialize() const {
  std::string out;
  out.reserve(kHeaderSize + payload_.size() + kChecksumSize);
  out.append(kArchiveMagic, kMagicSize);
  append_le<uint32_t>(out, kArchiveVersion);
  append_le<uint64_t>(out, payload_.size());
  out += payload_;
  append_le<uint64_t>(out, fnv1a64(out.data(), out.size()));
  return out;
}

void ArchiveWriter::write(const std::filesystem::path& path) const { write_file_atomic(path, serialize()); }

template void ArchiveWriter::put_array<float>(const std::string&, const float*, std::vector<int64_t>);
template void ArchiveWriter::put_array<double>(const std::string&, const double*, std::vector<int64_t>);
template void ArchiveWriter::put_array<int32_t>(const std::string&, const int32_t*, std::vector<int64_t>);
template void ArchiveWriter::put_array<int64_t>(const std::string&, const int64_t*, std::vector<int64_t>);
template void ArchiveWriter::put_array<uint8_t>(const std::string&, const uint8_t*, std::vector<int64_t>);
template void ArchiveWriter::put_array<uint64_t>(const std::string&, const uint64_t*, std::vector<int64_t>);

// ---------------------------------------------------------------------------------------------
// Reader

ArchiveReader ArchiveReader::open(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path.string(), ": no such archive file");
  return from_bytes(read_file(path), path.string());
}

ArchiveReader ArchiveReader::from_bytes(std::string bytes, std::string source_name) {
  ArchiveReader r;
  r.bytes_ = std::move(bytes);
  r.source_ = std::move(source_name);
  const std::string& b = r.bytes_;
  const std::string& src = r.source_;

  // Order of checks: identity first (so a foreign file is named as such), then length, then the
  // checksum, and only then the structure, which after a passing checksum can fail only for a
  // file written by a broken writer.
  if (b.size() < kMagicSize) {
    if (std::memcmp(b.data(), kArchiveMagic, b.size()) == 0)
      fail(src, ": truncated archive (", b.size(), " bytes, shorter than the ", kHeaderSize + kChecksumSize, "-byte minimum)");
    fail(src, ": not an rlrepro archive (bad magic)");
  }
  if (std::memcmp(b.data(), kArchiveMagic, kMagicSize) != 0) fail(src, ": not an rlrepro archive (bad magic)");
  if (b.size() < kHeaderSize)
    fail(src, ": truncated archive (", b.size(), " bytes, shorter than the ", kHeaderSize + kChecksumSize, "-byte minimum)");
  uint32_t version;
  std::memcpy(&version, b.data() + kMagicSize, 4);
  if (version == 0 || version > kArchiveVersion)
    fail(src, ": unsupported version ", version, " (this build reads version ", kArchiveVersion, ")");
  uint64_t payload_size;
  std::memcpy(&payload_size, b.data() + kMagicSize + 4, 8);
  const uint64_t available = b.size() - kHeaderSize;
  if (payload_size > available || available - payload_size < kChecksumSize)
    fail(src, ": truncated archive (header announces ", payload_size, " payload bytes plus an 8-byte checksum, file has ",
         available, " bytes after the header)");
  if (available - payload_size > kChecksumSize)
    fail(src, ": corrupted archive (", available - payload_size - kChecksumSize, " unexpected bytes after the checksum)");
  const size_t payload_end = kHeaderSize + static_cast<size_t>(payload_size);
  uint64_t stored_sum;
  std::memcpy(&stored_sum, b.data() + payload_end, 8);
  if (fnv1a64(b.data(), payload_end) != stored_sum) fail(src, ": corrupted (checksum mismatch)");

  Cursor c(b, kHeaderSize, payload_end, src);
  while (!c.done()) {
    c.set_context("");
    const uint32_t key_len = c.read<uint32_t>("key length");
    std::string key = c.read_string(key_len, "key");
    if (key.empty()) fail(src, ": corrupted archive: empty key at offset ", c.pos());
    c.set_context(key);
    const uint8_t kind_byte = c.read<uint8_t>("kind");
    if (!valid_kind(kind_byte)) fail(src, ": corrupted archive: entry '", key, "' has unknown kind ", int(kind_byte));
    Entry e;
    e.kind = static_cast<ArchiveKind>(kind_byte);
    switch (e.kind) {
      case ArchiveKind::Array: {
        const uint8_t dt = c.read<uint8_t>("dtype");
        if (!valid_dtype(dt)) fail(src, ": corrupted archive: entry '", key, "' has unknown dtype ", int(dt));
        e.dtype = static_cast<ArchiveDtype>(dt);
        const uint32_t rank = c.read<uint32_t>("rank");
        if (rank > kMaxRank) fail(src, ": corrupted archive: entry '", key, "' has rank ", rank);
        uint64_t count = 1;
        for (uint32_t i = 0; i < rank; ++i) {
          const int64_t d = c.read<int64_t>("dimension");
          if (d < 0) fail(src, ": corrupted archive: entry '", key, "' has a negative dimension");
          e.shape.push_back(d);
          if (d != 0 && count > std::numeric_limits<uint64_t>::max() / static_cast<uint64_t>(d))
            fail(src, ": corrupted archive: entry '", key, "' has an impossible shape ", format_shape(e.shape));
          count *= static_cast<uint64_t>(d);
        }
        const uint64_t nbytes = c.read<uint64_t>("byte count");
        if (count > std::numeric_limits<uint64_t>::max() / dtype_size(e.dtype) || nbytes != count * dtype_size(e.dtype))
          fail(src, ": corrupted archive: entry '", key, "' holds ", nbytes, " bytes, but shape ", format_shape(e.shape),
               " of ", archive_dtype_name(e.dtype), " needs ", count * dtype_size(e.dtype));
        e.data_offset = c.pos();
        e.data_size = static_cast<size_t>(nbytes);
        c.skip(e.data_size, "array data");
        break;
      }
      case ArchiveKind::U64:
      case ArchiveKind::I64:
      case ArchiveKind::F64:
        e.data_offset = c.pos();
        e.data_size = 8;
        c.skip(8, "scalar");
        break;
      case ArchiveKind::String:
      case ArchiveKind::Bytes: {
        const uint64_t n = c.read<uint64_t>("length");
        e.data_offset = c.pos();
        c.skip(static_cast<size_t>(std::min<uint64_t>(n, std::numeric_limits<size_t>::max())), "data");
        e.data_size = static_cast<size_t>(n);
        break;
      }
    }
    if (!r.entries_.emplace(key, std::move(e)).second) fail(src, ": corrupted archive: duplicate key '", key, "'");
  }
  return r;
}

bool ArchiveReader::has(const std::string& key) const { return entries_.count(key) != 0; }

std::vector<std::string> ArchiveReader::keys() const {
  std::vector<std::string> k;
  k.reserve(entries_.size());
  for (const auto& [name, e] : entries_) k.push_back(name);
  return k;
}

ArchiveKind ArchiveReader::kind(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) fail(source_, ": missing key '", key, "'");
  return it->second.kind;
}

const ArchiveReader::Entry& ArchiveReader::entry(const std::string& key, ArchiveKind expected) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) fail(source_, ": missing key '", key, "'");
  if (it->second.kind != expected)
    fail(source_, ": entry '", key, "' is ", archive_kind_name(it->second.kind), ", expected ", archive_kind_name(expected));
  return it->second;
}

const ArchiveReader::Entry& ArchiveReader::array_entry(const std::string& key, ArchiveDtype expected) const {
  const Entry& e = entry(key, ArchiveKind::Array);
  if (e.dtype != expected)
    fail(source_, ": entry '", key, "' has dtype ", archive_dtype_name(e.dtype), ", expected ", archive_dtype_name(expected));
  return e;
}

ArchiveDtype ArchiveReader::dtype(const std::string& key) const { return entry(key, ArchiveKind::Array).dtype; }

std::vector<int64_t> ArchiveReader::shape(const std::string& key) const { return entry(key, ArchiveKind::Array).shape; }

template <typename T>
void ArchiveReader::get_array(const std::string& key, T* out, const std::vector<int64_t>& expected_shape) const {
  const Entry& e = array_entry(key, ArchiveDtypeOf<T>::value);
  if (e.shape != expected_shape)
    fail(source_, ": entry '", key, "' has shape ", format_shape(e.shape), ", expected ", format_shape(expected_shape));
  if (e.data_size) std::memcpy(out, bytes_.data() + e.data_offset, e.data_size);
}

template <typename T>
std::vector<T> ArchiveReader::get_vector(const std::string& key) const {
  const Entry& e = array_entry(key, ArchiveDtypeOf<T>::value);
  std::vector<T> v(e.data_size / sizeof(T));
  if (e.data_size) std::memcpy(v.data(), bytes_.data() + e.data_offset, e.data_size);
  return v;
}

#define RLREPRO_ARCHIVE_INSTANTIATE(T)                                                                  \
  template void ArchiveReader::get_array<T>(const std::string&, T*, const std::vector<int64_t>&) const; \
  template std::vector<T> ArchiveReader::get_vector<T>(const std::string&) const;
RLREPRO_ARCHIVE_INSTANTIATE(float)
RLREPRO_ARCHIVE_INSTANTIATE(double)
RLREPRO_ARCHIVE_INSTANTIATE(int32_t)
RLREPRO_ARCHIVE_INSTANTIATE(int64_t)
RLREPRO_ARCHIVE_INSTANTIATE(uint8_t)
RLREPRO_ARCHIVE_INSTANTIATE(uint64_t)
#undef RLREPRO_ARCHIVE_INSTANTIATE

uint64_t ArchiveReader::get_u64(const std::string& key) const {
  const Entry& e = entry(key, ArchiveKind::U64);
  uint64_t v;
  std::memcpy(&v, bytes_.data() + e.data_offset, 8);
  return v;
}

int64_t ArchiveReader::get_i64(const std::string& key) const {
  const Entry& e = entry(key, ArchiveKind::I64);
  int64_t v;
  std::memcpy(&v, bytes_.data() + e.data_offset, 8);
  return v;
}

double ArchiveReader::get_f64(const std::string& key) const {
  const Entry& e = entry(key, ArchiveKind::F64);
  double v;
  std::memcpy(&v, bytes_.data() + e.data_offset, 8);
  return v;
}

std::string ArchiveReader::get_string(const std::string& key) const {
  const Entry& e = entry(key, ArchiveKind::String);
  return bytes_.substr(e.data_offset, e.data_size);
}

std::string ArchiveReader::get_bytes(const std::string& key) const {
  const Entry& e = entry(key, ArchiveKind::Bytes);
  return bytes_.substr(e.data_offset, e.data_size);
}

// ---------------------------------------------------------------------------------------------
// Rng state

void put_rng_state(ArchiveWriter& w, const std::string& prefix, const Rng::State& state) {
  w.put_array<uint64_t>(prefix + ".s", state.s.data(), {static_cast<int64_t>(state.s.size())});
  w.put_u64(prefix + ".has_spare", state.has_spare ? 1 : 0);
  w.put_f64(prefix + ".spare", state.spare);
}

Rng::State get_rng_state(const ArchiveReader& r, const std::string& prefix) {
  Rng::State state;
  r.get_array<uint64_t>(prefix + ".s", state.s.data(), {static_cast<int64_t>(state.s.size())});
  const uint64_t has_spare = r.get_u64(prefix + ".has_spare");
  if (has_spare > 1) fail(r.source_name(), ": entry '", prefix, ".has_spare' is ", has_spare, ", expected 0 or 1");
  state.has_spare = has_spare == 1;
  state.spare = r.get_f64(prefix + ".spare");
  return state;
}

}  // namespace rlrepro
