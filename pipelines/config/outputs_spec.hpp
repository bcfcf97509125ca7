// What a config asks the run to produce (the "outputs" section). The plan
// (pipelines/run/plan.hpp) derives from it what the solver computes and keeps.
// Every path is relative to the run's output folder (checked at validation:
// no absolute paths, no "..").
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::config {

// A series of still images (fringes or force chains): at given times and/or
// every `every` seconds, and at the final state.
struct ImageSeriesSpec {
  bool enabled = false;
  Real every = 0;             // [s]; 0 = only at `times` (and the end)
  std::vector<Real> times;    // [s]
  bool at_end = true;         // also the state at the end of the run
  std::string folder;         // relative folder for the PNGs
  bool force_chains = false;  // fringe images: draw force chains over them
};

struct MovieSpec {
  bool enabled = false;
  std::string file = "movie.mp4";  // relative path of the MP4
  int frames = 120;                // movie frames over the run (evenly spaced in time) [-]
  int fps = 30;                    // [1/s]
  int crf = 23;                    // H.264 constant rate factor (0 best .. 51 worst) [-]
  bool force_chains = false;       // draw force chains over the fringes
};

// One von Mises history: an element by global id, the element nearest a
// point at t = 0, or the maximum over a grain's elements.
struct VonMisesSample {
  enum class Kind { element, point, grain_max } kind = Kind::element;
  int element = -1;   // global element id (blocks in order)
  Real x = 0, y = 0;  // [m] point (kind point)
  int grain = -1;     // body id (kind grain_max)
};

struct HistoriesSpec {
  bool enabled = false;
  Real every = 0;                   // sampling interval [s]; 0 = t_end / 500
  bool energy = true;               // the whole energy ledger per sample
  bool cell_kinetic_energy = true;  // kinetic energy of all grains
  std::vector<int> grains;          // per-grain kinetic energy of these body ids
  std::vector<VonMisesSample> von_mises;
  std::string folder = "histories";
  // Wall loads (walls.csv, report.json "walls"): per wall the normal and
  // tangential force the grains exert on it and the stresses over its length
  // (solver/time/wall_loads.hpp); a rigid wall's as the mean over each
  // sampling interval (HistorySampler).
  bool walls = false;
  // Window statistics of the wall loads and of the cell's kinetic energy
  // (report.json "walls", "steadiness"): samples at t >= average_from, in
  // `blocks` consecutive blocks (pipelines/run/block_statistics.hpp).
  Real average_from = 0;  // [s]; 0 = half of the time the run reaches
  int blocks = 10;        // [-]
};

// Profiles across the gap: bins over y, averaged over the samples taken in
// [from, to] (the paper's Fig. 4 velocity profile, Fig. 11b solid fraction).
struct ProfilesSpec {
  bool enabled = false;
  int bins = 20;               // [-]
  Real from = 0;               // window start [s]
  Real to = 0;                 // window end [s]; 0 = t_end
  Real every = 0;              // sampling interval in the window [s]; 0 = window / 100
  bool velocity = true;        // u/U against y/H
  bool solid_fraction = true;  // area fraction per bin
  std::string folder = "profiles";
  // Binned by grain centre besides by material (profiles_grains.csv:
  // u/U, T/U^2, omega R/U, counts, block-average standard errors;
  // pipelines/run/grain_profile_sampler.hpp); an empty bin is NaN then in
  // profiles.csv too.
  bool by_grain_centre = false;
  int blocks = 10;  // blocks of the window's samples for the standard errors [-]
};

struct VtuSpec {
  bool enabled = false;
  Real every = 0;              // [s]; 0 = t_end / 50
  std::string folder = "vtu";  // VTU files + series.pvd
};

struct CheckpointSpec {
  bool enabled = false;
  Real every = 0;  // [s]; 0 = t_end / 10
  std::string folder = "checkpoints";
};

struct OutputsSpec {
  ImageSeriesSpec fringes{false, 0, {}, true, "fringes", false};
  ImageSeriesSpec force_chains{false, 0, {}, true, "force_chains", false};
  MovieSpec movie;
  HistoriesSpec histories;
  ProfilesSpec profiles;
  VtuSpec vtu;
  CheckpointSpec checkpoints;
  bool plots = true;  // PNG plots beside the history/profile CSVs
};

}  // namespace granfem::config
