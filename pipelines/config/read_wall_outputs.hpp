// The keys of the wall-load histories and of their window statistics
// (outputs.histories.walls, average_from, blocks), and of the profiles binned
// by grain centre (outputs.profiles.by_grain_centre, blocks): declared next
// to the code that reads them (docs/CONVENTIONS.md, Configs), in their own
// file; and the walls' touching_asperities.
#pragma once
#include "pipelines/config/json_reader.hpp"
#include "pipelines/config/outputs_spec.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem::config {

// [in] hr: the outputs.histories object (read or document mode). [out] h.
void read_wall_histories(const JsonReader& hr, HistoriesSpec& h);
// [in] pr: the outputs.profiles object. [out] p.
void read_grain_profiles(const JsonReader& pr, ProfilesSpec& p);
// [in] w: a scene.cell wall object. [out] s.touching_asperities (with
// roughness > 0 refused: touching asperities have no clear gap).
void read_touching_asperities(const JsonReader& w, WallSpec& s);

}  // namespace granfem::config
