// Wall-load histories and window statistics (see read_wall_outputs.hpp).
#include "pipelines/config/read_wall_outputs.hpp"

namespace granfem::config {

void read_wall_histories(const JsonReader& hr, HistoriesSpec& h) {
  hr.boolean("walls", h.walls,
             "per wall the normal and tangential force the grains exert on it and the stresses over its length "
             "(walls.csv: a rigid wall's mean over each sampling interval, a deformable strip's face reaction at the "
             "sample; window means with standard errors and tau/sigma in report.json)");
  hr.number("average_from", h.average_from, Quantity::time, non_negative(),
            "start of the averaging window of the wall stresses and the kinetic energy; 0 = half of the time the run "
            "reaches");
  hr.integer("blocks", h.blocks, in_range(2, 1000),
             "blocks of the window (standard errors from the spread of the block means)");
}

void read_grain_profiles(const JsonReader& pr, ProfilesSpec& p) {
  pr.boolean("by_grain_centre", p.by_grain_centre,
             "also bin by grain centre: u/U, granular temperature T/U^2, spin omega R/U, counts and block-average "
             "standard errors (profiles_grains.csv); empty bins are NaN");
  pr.integer("blocks", p.blocks, in_range(2, 1000), "blocks of the window's samples for the standard errors");
}

void read_touching_asperities(const JsonReader& w, WallSpec& s) {
  w.boolean("touching_asperities", s.touching_asperities,
            "true: half-disk asperities edge to edge (pitch = asperity diameter, the bumpy wall of molecular-dynamics "
            "Couette studies; roughness must be 0, which alone means smooth); the achieved pitch is reported");
  if (!w.documenting() && s.touching_asperities && s.roughness != 0)
    w.fail("touching_asperities",
           "touching asperities have no clear gap between them: roughness must be 0 (absent) with it");
}

}  // namespace granfem::config
