// A small versioned binary writer/reader for checkpoint state:
// opaque blobs that a solver component writes with save_state() and reads back
// with restore_state(). Layout of one section:
//   magic (8 bytes, names the component), version (uint32), payload size
//   (uint64), payload (trivially copyable values and length-prefixed arrays).
// The reader checks the magic, the version and every size, so a truncated,
// foreign or mismatched blob is refused with an Error that says what was
// expected, never read past its end. Values are stored in the machine's own
// representation (a checkpoint is restarted on the machine and build that
// wrote it: bitwise continuation is only promised there).
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/core/errors.hpp"

namespace granfem {

class StateWriter {
 public:
  // [out] out: the section is appended to it. [in] magic: exactly 8 characters
  // naming the component (e.g. "GFSOLVER"); version: its layout version.
  StateWriter(std::vector<char>& out, const char (&magic)[9], std::uint32_t version) : out_(out) {
    out_.insert(out_.end(), magic, magic + 8);
    put(version);
    size_at_ = out_.size();
    put(std::uint64_t{0});  // payload size, patched by finish()
    begin_ = out_.size();
  }
  StateWriter(const StateWriter&) = delete;
  StateWriter& operator=(const StateWriter&) = delete;
  ~StateWriter() { finish(); }

  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    out_.insert(out_.end(), p, p + v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  // A nested blob (another component's section) as a sized byte array.
  void put_bytes(const std::vector<char>& b) { put_vector(b); }

  // Patches the payload size (also done by the destructor).
  void finish() {
    if (done_) return;
    const std::uint64_t n = out_.size() - begin_;
    std::memcpy(out_.data() + size_at_, &n, sizeof n);
    done_ = true;
  }

 private:
  std::vector<char>& out_;
  std::size_t size_at_ = 0, begin_ = 0;
  bool done_ = false;
};

class StateReader {
 public:
  // [in] in: the blob (must outlive the reader); magic, version: what the
  // caller expects; what: the component's name for messages ("solver state").
  // Throws Error when the blob is not that component's or not this version.
  StateReader(const std::vector<char>& in, const char (&magic)[9], std::uint32_t version, std::string what)
      : StateReader(in, magic, version, version, std::move(what)) {}
  // As above, accepting the layout versions [oldest, version] (version() says which).
  StateReader(const std::vector<char>& in, const char (&magic)[9], std::uint32_t oldest, std::uint32_t version,
              std::string what)
      : in_(in), what_(std::move(what)) {
    if (in_.size() < 8 || std::memcmp(in_.data(), magic, 8) != 0)
      throw Error(what_ + ": not a " + std::string(magic, 8) + " blob (" + std::to_string(in_.size()) +
                  " bytes; another component's state or a corrupt checkpoint)");
    pos_ = 8;
    const auto v = get<std::uint32_t>();
    if (v < oldest || v > version)
      throw Error(
          what_ + ": layout version " + std::to_string(v) + ", this build reads version " +
          (oldest == version ? std::to_string(version) : std::to_string(oldest) + " to " + std::to_string(version)));
    version_ = v;
    const auto n = get<std::uint64_t>();
    if (n != in_.size() - pos_)
      throw Error(what_ + ": payload of " + std::to_string(in_.size() - pos_) + " bytes, the header says " +
                  std::to_string(n) + " (truncated or corrupt)");
  }

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get(T& v) {
    v = get<T>();
  }

  // Reads an array. [in] expected_size: the length the caller's object has
  // (-1 = any); a different length throws Error naming `field`.
  template <class T>
  void get_vector(std::vector<T>& v, const char* field, std::int64_t expected_size = -1) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (expected_size >= 0 && n != static_cast<std::uint64_t>(expected_size))
      throw Error(what_ + ": " + field + " has " + std::to_string(n) + " entries, this model has " +
                  std::to_string(expected_size) + " (a checkpoint of another scene?)");
    if (n > (in_.size() - pos_) / sizeof(T)) throw Error(what_ + ": " + field + " runs past the end (corrupt)");
    v.resize(n);
    // An empty array has no storage (data() may be null, and memcpy from or
    // to null is undefined even for 0 bytes): nothing to copy.
    if (n > 0) std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_string(const char* field) {
    std::vector<char> c;
    get_vector(c, field);
    return std::string(c.begin(), c.end());
  }
  void get_bytes(std::vector<char>& b, const char* field) { get_vector(b, field); }

  // A value the restoring object already has (from its model and settings):
  // throws Error naming `field` when the blob's differs (bit for bit).
  template <class T>
  void expect(const T& mine, const char* field) {
    const T theirs = get<T>();
    if (std::memcmp(&theirs, &mine, sizeof(T)) != 0)
      throw Error(what_ + ": " + field + " differs from this model's (" + to_text(theirs) + " in the blob, " +
                  to_text(mine) + " here): a checkpoint of another scene or other settings");
  }

  // Throws Error unless every byte was read (a layout mismatch).
  void finish() const {
    if (pos_ != in_.size())
      throw Error(what_ + ": " + std::to_string(in_.size() - pos_) + " bytes left unread (layout mismatch)");
  }

  std::uint32_t version() const { return version_; }

 private:
  void need(std::size_t n) const {
    if (n > in_.size() - pos_) throw Error(what_ + ": truncated (needs " + std::to_string(n) + " more bytes)");
  }
  template <class T>
  static std::string to_text(const T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
      return buf;
    } else if constexpr (std::is_arithmetic_v<T>) {
      return std::to_string(v);
    } else {
      return "?";
    }
  }
  const std::vector<char>& in_;
  std::size_t pos_ = 0;
  std::uint32_t version_ = 0;
  std::string what_;
};

}  // namespace granfem
