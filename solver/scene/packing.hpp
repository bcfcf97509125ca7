// Random non-overlapping placement of grains in a shear cell (deterministic
// for a seed), with random orientation of non-round grains.
//
// Methods (PackingSpec::method):
//  - random_sequential: random sequential addition (RSA; Widom 1966, Feder
//    1980): grains are tried at uniform random positions and orientations and
//    kept when they overlap nothing. Fast and unbiased at low density, but it
//    jams: for disks in the plane it cannot exceed ~0.547 (Hinrichsen, Feder &
//    Jossang, J. Stat. Phys. 44, 1986), less next to walls.
//  - lattice_shaken: the grains' bounding circles (clearance min_gap) on the
//    hexagonal lattice that fits the cell with the most room, random
//    vacancies when there are more sites than grains, random orientations,
//    then Monte Carlo shaking (random moves and rotations accepted when
//    overlap-free, step adapted to ~40 % acceptance) to break the lattice's
//    order. Reaches densities up to the hexagonal packing of the bounding
//    circles (disks: 0.9069 at zero clearance).
//  - grow_and_relax: RSA of the grains shrunk to half size, then rounds of
//    shaking and growth (the largest common scale at which all still fit,
//    by bisection) until full size: a Monte Carlo analogue of the
//    Lubachevsky-Stillinger compression (J. Stat. Phys. 60, 1990). For
//    non-round grains, which pack closer than their bounding circles (the
//    paper's four mixed shapes reach 0.65 with 189 grains in its cell). The
//    common scale is held back by the tightest pair, so large counts stall
//    earlier (1,000 mixed grains at 0.55 stall at 93 % size): a stall is a
//    clear SceneError, never a loop.
//  - automatic: RSA; when it jams, lattice_shaken if the lattice has the
//    sites, else grow_and_relax for non-round grains; disks the lattice
//    cannot hold are refused at once (hexagonal rows are their densest
//    arrangement).
// Overlap test: exact for disks (circles of the polygon's circumradius) and
// for polygons (segment distances and containment of their straight-edged
// outlines), after a bounding-circle test; clearance >= min_gap between
// grains and between grains and walls or asperities.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {

// A grain kind as the packer sees it: its outline in local coordinates.
struct PackingShape {
  std::vector<std::array<Real, 2>> outline;  // corners, counter-clockwise, centroid at origin [m]
  Real bound_radius = 0;                     // largest corner distance from the centroid [m]
  bool round = false;                        // treat as the disk of radius bound_radius
};

// A disk obstacle (a rough wall's asperity) [m].
struct PackingDisk {
  Real x = 0, y = 0, r = 0;
};

// The cell as the packer sees it: grains stay in x in [0, length) (periodic)
// or [0, length] (closed) and y in [0, gap], clear of the obstacles.
struct PackingRegion {
  Real length = 0, gap = 0;  // [m]
  bool periodic_x = true;
  std::vector<PackingDisk> obstacles;
};

struct PlacedGrain {
  Real x = 0, y = 0;  // centroid [m]
  Real angle = 0;     // rotation [rad]
  Index kind = 0;     // index into the shapes
};

struct PackingResult {
  std::vector<PlacedGrain> grains;
  std::string method;         // "random_sequential", "lattice_shaken" or "grow_and_relax"
  long long attempts = 0;     // RSA tries, or shaking moves proposed
  Real shake_acceptance = 0;  // accepted / proposed shaking moves [-]
  Index lattice_sites = 0;    // lattice_shaken: sites of the chosen lattice
};

// [in] shapes (one per kind); kinds: the kind of each grain to place, in
// order; region; spec (seed, method, max_attempts, shake_sweeps, grow_rounds,
// random_orientation); min_gap > 0 [m]. Throws SceneError with the reason
// when the grains cannot be placed (the message names the count, the solid
// fraction and the limit hit). Deterministic for a seed.
PackingResult pack_grains(const std::vector<PackingShape>& shapes, const std::vector<Index>& kinds,
                          const PackingRegion& region, const PackingSpec& spec, Real min_gap);

// True when placed grains a and b (shapes sa, sb) keep a clearance of at
// least `gap` [m]; period > 0 applies the minimum-image convention in x.
bool grains_clear(const PackingShape& sa, const PlacedGrain& a, const PackingShape& sb, const PlacedGrain& b, Real gap,
                  Real period);

// Smallest clearance [m] between any two of the placed grains (negative when
// two overlap; exact for polygons, circumcircles for round). O(n^2): tests.
Real min_clearance(const std::vector<PackingShape>& shapes, const std::vector<PlacedGrain>& grains, Real period);

}  // namespace granfem
