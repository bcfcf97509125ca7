// Typed settings of grain activity tracking: quiescent grains are
// advanced as rigid bodies with no element kernel, and the step may jump
// between contacts when no grain is active.
#pragma once
#include "solver/core/types.hpp"

namespace granfem {

struct ActivitySettings {
  bool enabled = false;  // off: every element is updated every step (the reference run)
  // A grain may become quiescent when its elastic energy (strain + hourglass
  // energy + kinetic energy of its motion relative to its rigid-body motion) is
  // at most energy_ratio x its rigid-body kinetic energy [-].
  Real energy_ratio = 1e-2;
  // Clearance [m] below which two bodies (bounding circles) must both be active;
  // 0 = automatic: 0.2 % of the largest grain's bounding radius. Wakes happen
  // at the exact time the bound allows (checked every step), so the reach only
  // has to cover a step's travel, not a check interval's.
  Real reach = 0;
  Step check_interval = 50;  // steps between deactivation checks of active grains
  Real max_jump = 0;         // largest step while no grain is active [s]; 0 = no limit
  bool jumps = true;         // false: keep the stable step even when no grain is active
  // What happens to a grain's vibration when it falls asleep:
  //  modal: it is kept, carried exactly by the grain's normal modes in closed
  //         form (solver/activity/grain_modes.hpp), and given back on waking;
  //         a ringing grain can sleep, and its stress is still output. The
  //         energy test (energy_ratio) is then not needed and not applied.
  //         (With drop, a grain that a collision left slow but ringing never
  //         sleeps: undamped steel rings for ever, and its own kinetic energy
  //         is the only yardstick. In the paper cell 4 of 6 awake grains were
  //         such: measured at 0.3 s.)
  //  drop:  the grain is projected onto its rigid motion; the elastic energy
  //         removed is the ledger's deactivation term; it sleeps only when that
  //         energy is small (energy_ratio).
  enum class Vibration { modal, drop };
  Vibration vibration = Vibration::modal;
};

}  // namespace granfem
