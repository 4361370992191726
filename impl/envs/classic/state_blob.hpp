#pragma once
// A tiny binary writer/reader for Env::save_state/load_state blobs. Each blob starts with a tag
// naming the env, so loading one env's state into another is an error naming both, not garbage.
// Values are copied bytewise: the blob is meant for this binary on this machine (checkpoints),
// not as an exchange format.
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro {

class StateWriter {
 public:
  explicit StateWriter(const std::string& tag) { put_string(tag); }
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_string(const std::string& s) {
    put<uint64_t>(s.size());
    bytes_ += s;
  }
  template <typename T>
  void put_vector(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    for (const T& x : v) put(x);
  }
  void put_rng(const Rng& rng) { put(rng.state()); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class StateReader {
 public:
  StateReader(const std::string& bytes, const std::string& tag) : bytes_(bytes) {
    const std::string found = get_string();
    if (found != tag) fail("load_state: the state belongs to '", found, "', not to '", tag, "'");
  }
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (pos_ + sizeof(T) > bytes_.size()) fail("load_state: state blob is truncated");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<uint64_t>();
    if (pos_ + n > bytes_.size()) fail("load_state: state blob is truncated");
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> get_vector() {
    const auto n = get<uint64_t>();
    if (n > bytes_.size()) fail("load_state: state blob is corrupt");
    std::vector<T> v(n);
    for (auto& x : v) x = get<T>();
    return v;
  }
  void get_rng(Rng& rng) { rng.set_state(get<Rng::State>()); }
  void expect_end() const {
    if (pos_ != bytes_.size()) fail("load_state: state blob has ", bytes_.size() - pos_, " unread bytes");
  }

 private:
  const std::string& bytes_;
  size_t pos_ = 0;
};

}  // namespace rlrepro
