// Binary frame files: magic "GFRM", format version, then each field as a
// length-prefixed array of little-endian values (x86-64 native order).
#include "frame/frame.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

namespace granfem::frame {
namespace {

constexpr char kMagic[4] = {'G', 'F', 'R', 'M'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  explicit Writer(std::ofstream& os) : os_(os) {}
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    os_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) os_.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    os_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }

 private:
  std::ofstream& os_;
};

class Reader {
 public:
  Reader(std::ifstream& is, const std::string& path) : is_(is), path_(path) {}
  template <class T>
  T pod() {
    T v{};
    is_.read(reinterpret_cast<char*>(&v), sizeof v);
    check();
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (std::uint64_t{1} << 34) / sizeof(T)) fail("implausible array length");
    if (n * sizeof(T) > remaining()) fail("truncated (an array runs past the end of the file)");
    std::vector<T> v(n);
    if (n) is_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(sizeof(T) * n));
    check();
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    if (n > 4096) fail("implausible name length");
    std::string s(n, '\0');
    is_.read(s.data(), static_cast<std::streamsize>(n));
    check();
    return s;
  }
  // Bytes left after the read position: no array larger is ever allocated.
  std::uint64_t remaining() {
    const auto here = is_.tellg();
    is_.seekg(0, std::ios::end);
    const auto end = is_.tellg();
    is_.seekg(here);
    return here >= 0 && end >= here ? static_cast<std::uint64_t>(end - here) : 0;
  }
  [[noreturn]] void fail(const std::string& why) const { throw FrameError("frame file " + path_ + ": " + why); }

 private:
  void check() const {
    if (!is_) fail("truncated or unreadable");
  }
  std::ifstream& is_;
  const std::string& path_;
};

}  // namespace

void write_frame(const std::string& path, const Frame& f) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    if (!os) throw FrameError("frame file " + path + ": cannot open for writing: " + std::strerror(errno));
    Writer w(os);
    os.write(kMagic, 4);
    w.pod(kVersion);
    w.pod(f.time);
    w.pod(f.step);
    w.vec(f.x);
    w.vec(f.y);
    w.vec(f.ux);
    w.vec(f.uy);
    w.vec(f.offset);
    w.vec(f.conn);
    w.vec(f.cell_body);
    w.pod(static_cast<std::uint64_t>(f.cell_fields.size()));
    for (const auto& [name, values] : f.cell_fields) {
      w.str(name);
      w.vec(values);
    }
    w.vec(f.bodies);
    w.vec(f.contacts);
    w.pod(static_cast<std::uint64_t>(f.walls.size()));
    for (const auto& wall : f.walls) {
      w.vec(wall.x);
      w.vec(wall.y);
    }
    w.pod(static_cast<std::uint64_t>(f.scalars.size()));
    for (const auto& [name, value] : f.scalars) {
      w.str(name);
      w.pod(value);
    }
    w.pod(f.x_min);
    w.pod(f.x_max);
    w.pod(f.y_min);
    w.pod(f.y_max);
    os.flush();
    if (!os) {
      const int err = errno;  // e.g. ENOSPC: the partial file is removed, an older frame of that name kept
      os.close();
      std::remove(tmp.c_str());
      throw FrameError("frame file " + path + ": write failed: " + std::strerror(err));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw FrameError("frame file " + path + ": cannot rename from " + tmp);
}

Frame read_frame(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw FrameError("frame file " + path + ": cannot open");
  Reader r(is, path);
  char magic[4];
  is.read(magic, 4);
  if (!is || std::memcmp(magic, kMagic, 4) != 0) r.fail("not a granfem frame (bad magic)");
  if (r.pod<std::uint32_t>() != kVersion) r.fail("unsupported frame format version");
  Frame f;
  f.time = r.pod<double>();
  f.step = r.pod<std::int64_t>();
  f.x = r.vec<double>();
  f.y = r.vec<double>();
  f.ux = r.vec<double>();
  f.uy = r.vec<double>();
  f.offset = r.vec<std::int32_t>();
  f.conn = r.vec<std::int32_t>();
  f.cell_body = r.vec<std::int32_t>();
  for (auto n = r.pod<std::uint64_t>(); n > 0; --n) {
    std::string name = r.str();
    f.cell_fields[name] = r.vec<double>();
  }
  f.bodies = r.vec<BodyState>();
  f.contacts = r.vec<Contact>();
  for (auto n = r.pod<std::uint64_t>(); n > 0; --n) {
    WallPolyline w;
    w.x = r.vec<double>();
    w.y = r.vec<double>();
    f.walls.push_back(std::move(w));
  }
  for (auto n = r.pod<std::uint64_t>(); n > 0; --n) {
    std::string name = r.str();
    f.scalars[name] = r.pod<double>();
  }
  f.x_min = r.pod<double>();
  f.x_max = r.pod<double>();
  f.y_min = r.pod<double>();
  f.y_max = r.pod<double>();
  if (f.offset.size() != static_cast<std::size_t>(f.cell_body.size()) + (f.offset.empty() ? 0 : 1))
    r.fail("inconsistent cell arrays");
  return f;
}

}  // namespace granfem::frame
