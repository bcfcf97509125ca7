// The pipeline's checkpoint section (see pipeline_state.hpp).
#include "pipelines/run/pipeline_state.hpp"

#include <array>
#include <cstdint>

#include "solver/core/errors.hpp"
#include "solver/core/state_blob.hpp"

namespace granfem::run {

namespace {
constexpr char kPipelineMagic[9] = "GFPIPEL1";
constexpr std::uint32_t kPipelineVersion = 1;
}  // namespace

std::vector<char> save_pipeline_state(const PipelineRecords& r) {
  std::vector<char> out;
  out.reserve(4096);  // also keeps GCC 12's -Wstringop-overflow from a false alarm on the empty vector
  StateWriter w(out, kPipelineMagic, kPipelineVersion);
  w.put(static_cast<std::uint64_t>(r.frames.size()));
  for (const FrameEntry& e : r.frames) {
    w.put(e.step);
    w.put(e.time);
    w.put_string(e.file);
    w.put(std::array<std::uint8_t, 4>{e.fringe, e.chains, e.movie, e.vtu});
  }
  w.put(static_cast<std::uint64_t>(r.pvd.size()));
  for (const output::PvdEntry& e : r.pvd) {
    w.put(e.time);
    w.put_string(e.file);
  }
  w.put(static_cast<std::uint64_t>(r.outputs.size()));
  for (const std::string& o : r.outputs) w.put_string(o);
  std::vector<char> part;
  if (r.hist) r.hist->save_state(part);
  w.put_bytes(part);
  part.clear();
  if (r.prof) r.prof->save_state(part);
  w.put_bytes(part);
  w.finish();
  return out;
}

void restore_pipeline_state(PipelineRecords& r, const std::vector<char>& in, const std::filesystem::path& from) {
  StateReader rd(in, kPipelineMagic, kPipelineVersion, from.string() + ": pipeline state");
  const auto nf = rd.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < nf; ++i) {
    FrameEntry e;
    rd.get(e.step);
    rd.get(e.time);
    e.file = rd.get_string("frame file");
    const auto f = rd.get<std::array<std::uint8_t, 4>>();
    e.fringe = f[0];
    e.chains = f[1];
    e.movie = f[2];
    e.vtu = f[3];
    r.frames.push_back(e);
  }
  const auto np = rd.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < np; ++i) {
    output::PvdEntry e;
    rd.get(e.time);
    e.file = rd.get_string("VTU file");
    r.pvd.push_back(e);
  }
  const auto no = rd.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < no; ++i) r.outputs.push_back(rd.get_string("output"));
  std::vector<char> part;
  rd.get_bytes(part, "history sampler section");
  if (r.hist)
    r.hist->restore_state(part);
  else if (!part.empty())
    throw Error(from.string() + ": has histories, this config records none");
  rd.get_bytes(part, "profile sampler section");
  if (r.prof)
    r.prof->restore_state(part);
  else if (!part.empty())
    throw Error(from.string() + ": has profiles, this config records none");
  rd.finish();
}

}  // namespace granfem::run
