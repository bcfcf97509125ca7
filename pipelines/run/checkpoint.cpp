#include "pipelines/run/checkpoint.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>
#include <vector>

#include "pipelines/output/atomic_file.hpp"
#include "solver/core/errors.hpp"

namespace granfem::run {

namespace {

constexpr char magic_v1[8] = {'G', 'F', 'E', 'M', 'C', 'K', 'P', '1'};
constexpr char magic_v2[8] = {'G', 'F', 'E', 'M', 'C', 'K', 'P', '2'};

// The model's public arrays the continuation reads, in a fixed order (write
// and restore walk the same list). fx, fy: the forces of the current state,
// valid when a ledger pass computed them at this step (the solver's blob says
// whether; the next step then reuses them instead of recomputing).
// M: Model or const Model (write reads, restore writes through the same list).
template <class M, class V = std::conditional_t<std::is_const_v<M>, const std::vector<Real>, std::vector<Real>>>
std::vector<std::pair<std::string, V*>> model_arrays(M& m, V& walls) {
  return {{"x", &m.nodes.x},   {"y", &m.nodes.y},   {"vx", &m.nodes.vx},          {"vy", &m.nodes.vy},
          {"fx", &m.nodes.fx}, {"fy", &m.nodes.fy}, {"wall displacement", &walls}};
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_bytes(std::string& out, const std::vector<char>& b) {
  put(out, static_cast<std::uint64_t>(b.size()));
  out.append(b.data(), b.size());
}
template <class T>
T get(std::istream& in, const std::filesystem::path& p) {
  T v;
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) throw DamagedCheckpoint(p.string() + ": truncated checkpoint");
  return v;
}

std::string read_string(std::istream& in, const std::filesystem::path& p) {
  const auto n = get<std::uint32_t>(in, p);
  if (n > (1u << 20)) throw DamagedCheckpoint(p.string() + ": corrupt checkpoint (string length)");
  std::string s(n, '\0');
  if (!in.read(s.data(), n)) throw DamagedCheckpoint(p.string() + ": truncated checkpoint");
  return s;
}

std::vector<char> read_bytes(std::istream& in, const std::filesystem::path& p) {
  const auto n = get<std::uint64_t>(in, p);
  // A length beyond the file's end is a truncated file (never allocated).
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  if (here < 0 || end < here || n > static_cast<std::uint64_t>(end - here))
    throw DamagedCheckpoint(p.string() + ": truncated checkpoint (a section runs past the end of the file)");
  std::vector<char> b(n);
  if (!in.read(b.data(), static_cast<std::streamsize>(n)))
    throw DamagedCheckpoint(p.string() + ": truncated checkpoint");
  return b;
}

CheckpointHeader read_header(std::istream& in, const std::filesystem::path& p) {
  char m[8];
  CheckpointHeader h;
  if (!in.read(m, 8)) throw DamagedCheckpoint(p.string() + ": truncated checkpoint (no header)");
  if (std::memcmp(m, magic_v2, 8) == 0)
    h.version = 2;
  else if (std::memcmp(m, magic_v1, 8) == 0)
    h.version = 1;
  else
    throw Error(p.string() + ": not a granfem checkpoint");
  h.key = read_string(in, p);
  h.step = get<Step>(in, p);
  h.time = get<Real>(in, p);
  return h;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const std::string& key, const ExplicitSolver& s,
                      const std::vector<char>& pipeline_state) {
  std::string out(magic_v2, 8);
  put(out, static_cast<std::uint32_t>(key.size()));
  out += key;
  put(out, s.step_count());
  put(out, s.time());
  const Model& m = s.model();
  std::vector<Real> walls;
  for (const auto& w : m.walls) {
    walls.push_back(w.ux);
    walls.push_back(w.uy);
  }
  const std::vector<Real>& wall_values = walls;
  const auto arrays = model_arrays(m, wall_values);
  put(out, static_cast<std::uint32_t>(arrays.size()));
  for (const auto& [name, v] : arrays) {
    put(out, static_cast<std::uint32_t>(name.size()));
    out += name;
    put(out, static_cast<std::uint64_t>(v->size()));
    out.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(Real));
  }
  std::vector<char> blob;
  s.save_state(blob);
  put_bytes(out, blob);
  put_bytes(out, pipeline_state);
  output::write_file_atomic(path, out);
}

CheckpointHeader read_checkpoint_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open checkpoint");
  return read_header(in, path);
}

std::vector<char> restore_checkpoint(const std::filesystem::path& path, const std::string& key, Model& model,
                                     ExplicitSolver& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open checkpoint");
  const CheckpointHeader h = read_header(in, path);
  if (h.version != 2)
    throw Error(path.string() + ": a version-" + std::to_string(h.version) +
                " checkpoint (written by a granfem that could only replay, without solver state); run "
                "without --resume, or delete the checkpoints folder");
  if (h.key != key)
    throw Error(path.string() + ": checkpoint of another config (key " + h.key + ", this run " + key + ")");
  // The whole file is read into copies of the arrays before anything of the
  // model changes: a damaged file leaves the model and the solver as they
  // were (the caller then tries an older checkpoint).
  std::vector<Real> walls(2 * model.walls.size());
  const auto arrays = model_arrays(model, walls);
  std::vector<std::vector<Real>> values(arrays.size());
  const auto n = get<std::uint32_t>(in, path);
  if (n != arrays.size())
    throw Error(path.string() + ": " + std::to_string(n) + " arrays, expected " + std::to_string(arrays.size()));
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    const auto& [name, v] = arrays[a];
    const std::string file_name = read_string(in, path);
    if (file_name != name) throw Error(path.string() + ": array " + file_name + " where " + name + " was expected");
    const auto len = get<std::uint64_t>(in, path);
    if (len != v->size())
      throw Error(path.string() + ": array " + name + " has " + std::to_string(len) + " values, this model " +
                  std::to_string(v->size()) + " (another scene?)");
    values[a].resize(len);
    if (!in.read(reinterpret_cast<char*>(values[a].data()), static_cast<std::streamsize>(len * sizeof(Real))))
      throw DamagedCheckpoint(path.string() + ": truncated checkpoint");
  }
  const std::vector<char> solver_blob = read_bytes(in, path);
  std::vector<char> pipeline_blob = read_bytes(in, path);
  if (in.peek() != std::char_traits<char>::eof())
    throw DamagedCheckpoint(path.string() + ": trailing bytes (corrupt checkpoint)");
  for (std::size_t a = 0; a < arrays.size(); ++a) *arrays[a].second = std::move(values[a]);
  for (std::size_t w = 0; w < model.walls.size(); ++w) {
    model.walls[w].ux = walls[2 * w];
    model.walls[w].uy = walls[2 * w + 1];
  }
  try {
    s.restore_state(solver_blob);
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
  return pipeline_blob;
}

std::vector<std::filesystem::path> checkpoints_newest_first(const std::filesystem::path& folder,
                                                            std::vector<std::string>& unreadable) {
  std::vector<std::pair<Step, std::filesystem::path>> found;
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return {};
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.path().extension() != ".ckpt") continue;
    try {
      found.emplace_back(read_checkpoint_header(e.path()).step, e.path());
    } catch (const Error& err) {
      unreadable.push_back(err.what());
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::filesystem::path> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

std::optional<std::filesystem::path> latest_checkpoint(const std::filesystem::path& folder) {
  std::optional<std::filesystem::path> best;
  Step best_step = -1;
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return best;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.path().extension() != ".ckpt") continue;
    try {
      const auto h = read_checkpoint_header(e.path());
      if (h.step > best_step) {
        best_step = h.step;
        best = e.path();
      }
    } catch (const Error&) {
      // an unreadable checkpoint is ignored; an older one is used instead
    }
  }
  return best;
}

}  // namespace granfem::run
