// solver.bulk_viscosity (see bulk_viscosity_config.hpp).
#include "pipelines/config/bulk_viscosity_config.hpp"

#include <string>

namespace granfem::config {

void read_bulk_viscosity(const JsonReader& s, BulkViscosity& b) {
  const JsonReader r = s.object("bulk_viscosity",
                                "a pressure from each element's volumetric strain rate that damps its ringing, "
                                "q = rho l (Q1^2 l min(eps_v_dot, 0)^2 - Q2 c eps_v_dot) (LS-DYNA "
                                "*CONTROL_BULK_VISCOSITY; Abaqus/Explicit linear bulk viscosity); in the forces, "
                                "not in the reported von Mises; the stable step is lowered to its damped limit");
  std::string preset = "off";
  const bool given =
      r.keyword("preset", preset, {"off", "lsdyna"},
                "starting values: off (Q1 = Q2 = 0), lsdyna (LS-DYNA's defaults Q1 = 1.5, Q2 = 0.06); quadratic and "
                "linear replace them when given");
  if (given) b = preset == "lsdyna" ? bulk_viscosity_lsdyna : BulkViscosity{};
  r.number("quadratic", b.quadratic, Quantity::none, non_negative(),
           "Q1, the quadratic (von Neumann-Richtmyer) coefficient, compression only; default: the preset's");
  r.number("linear", b.linear, Quantity::none, non_negative(),
           "Q2, the linear coefficient: its fraction of critical damping of an element's highest (dilatational) "
           "mode, in compression and expansion; default: the preset's");
  r.reject_unknown_keys();
}

}  // namespace granfem::config
