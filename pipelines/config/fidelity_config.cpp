// solver.fidelity (see fidelity_config.hpp).
#include "pipelines/config/fidelity_config.hpp"

#include <string>

#include "solver/fidelity/reduced_grains.hpp"

namespace granfem::config {
namespace {

constexpr Keyword<GrainModelKind> model_keywords[] = {
    {"fem", GrainModelKind::fem}, {"modal", GrainModelKind::modal}, {"rigid", GrainModelKind::rigid}};

constexpr Keyword<StressRecovery> recovery_keywords[] = {{"static_correction", StressRecovery::static_correction},
                                                         {"kept_modes", StressRecovery::kept_modes}};

void read_choice(const JsonReader& r, GrainModelChoice& c) {
  r.enum_of("model", c.model, model_keywords,
            "fem: every element updated (the reference); modal: rigid translation and rotation plus the K lowest "
            "free-free elastic modes in the rotating frame, stresses from the reconstructed nodes; rigid: K = 0, "
            "the discrete-element limit (stresses: solver.fidelity.stress_recovery)");
  int k = static_cast<int>(c.modes);
  r.integer("modes", k, in_range(1, static_cast<Real>(kMaxReducedModes - 1)),
            "modal: K, the elastic modes kept (one more when K would split a pair of equal frequency)");
  c.modes = k;
}

}  // namespace

void read_fidelity(const JsonReader& s, FidelitySettings& f) {
  const JsonReader r = s.object("fidelity",
                                "the model that advances each grain (bench/results/fidelity.md measures each "
                                "against fem); a step sized by what is integrated: with no fem grain, the "
                                "retained modes and the contact bound set it, not the element size");
  read_choice(r, f.grains);
  r.number("engaged_nodes", f.engaged_nodes, Quantity::none, in_range(1, 1e6),
           "the contact bound on a reduced grain's step assumes this many of its boundary nodes loaded at once "
           "(the run reports the most seen: fidelity.max_engaged_nodes)");
  r.boolean("contact_compliance", f.contact_compliance,
            "a modal or rigid grain's contact springs carry in series the static compliance of the modes it does "
            "not keep at each boundary node (residual flexibility: its contacts last and load as an element "
            "grain's do); false: the penalty spring alone");
  r.enum_of("stress_recovery", f.stress_recovery, recovery_keywords,
            "the stresses an output reads from a modal or rigid grain (the motion is the same either way): "
            "static_correction: the kept modes plus the truncated modes' static response to the contact loads "
            "(mode acceleration: the local contact stress; a rigid grain carries its loads' quasi-static stress); "
            "kept_modes: the kept modes alone (a rigid grain is stress-free)");
  const auto shapes = r.named_objects("shapes", "<shape>",
                                      "per grain shape (round, diamond, triangle, rectangle, polygon, outline): "
                                      "model and modes, replacing the ones above for grains of that shape");
  if (r.documenting() || r.has("shapes")) f.shapes.clear();
  for (const auto& [name, sr] : shapes) {
    static const char* known[] = {"round", "diamond", "triangle", "rectangle", "polygon", "outline"};
    bool ok = r.documenting();
    for (const char* k : known) ok = ok || name == k;
    if (!ok) sr.fail_here("is not a grain shape (round, diamond, triangle, rectangle, polygon, outline)");
    ShapeModelChoice c{name, f.grains};
    read_choice(sr, c.choice);
    sr.reject_unknown_keys();
    f.shapes.push_back(c);
  }
  r.reject_unknown_keys();
}

}  // namespace granfem::config
