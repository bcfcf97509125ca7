#include "pipelines/run/history_sampler.hpp"

#include <algorithm>
#include <limits>

#include "solver/core/errors.hpp"

namespace granfem::run {

namespace {

// Global element id (blocks in order) -> (block, local element).
bool locate(const Model& m, int global, Index& block, Index& local) {
  int base = 0;
  for (Index b = 0; b < static_cast<Index>(m.blocks.size()); ++b) {
    const int n = m.blocks[b].n_elements();
    if (global < base + n) {
      block = b;
      local = global - base;
      return true;
    }
    base += n;
  }
  return false;
}

}  // namespace

HistorySampler::HistorySampler(const config::HistoriesSpec& spec, const Model& m, const bool bulk)
    : spec_(spec), bulk_(bulk) {
  tables_.reserve(5);  // pointers into it stay valid
  using output::CsvColumn;
  using output::CsvTable;
  if (spec.energy) {
    std::vector<CsvColumn> cols = {{"time", "s"},
                                   {"step", "-"},
                                   {"kinetic", "J/m"},
                                   {"internal", "J/m"},
                                   {"hourglass", "J/m"},
                                   {"contact", "J/m"},
                                   {"friction_dissipated", "J/m"},
                                   {"damping_dissipated", "J/m"}};
    if (bulk) cols.push_back({"bulk_viscosity_dissipated", "J/m"});
    for (const char* c : {"deactivation", "external_work"}) cols.push_back({c, "J/m"});
    cols.push_back({"balance_error", "-"});
    tables_.emplace_back("energy", CsvTable(cols));
    energy_ = &tables_.back().second;
  }
  if (spec.cell_kinetic_energy) {
    tables_.emplace_back("cell_kinetic_energy", CsvTable({{"time", "s"}, {"kinetic_energy", "J/m"}}));
    cell_ke_ = &tables_.back().second;
  }
  if (!spec.grains.empty()) {
    std::vector<CsvColumn> cols = {{"time", "s"}};
    for (std::size_t i = 0; i < spec.grains.size(); ++i) {
      if (spec.grains[i] >= m.n_bodies())
        throw Error("/outputs/histories/grains/" + std::to_string(i) + " = " + std::to_string(spec.grains[i]) +
                    ": must be a body id < " + std::to_string(m.n_bodies()) + " (the scene's body count)");
      cols.push_back({"kinetic_energy_grain_" + std::to_string(spec.grains[i]), "J/m"});
    }
    tables_.emplace_back("grain_kinetic_energy", CsvTable(cols));
    grain_ke_ = &tables_.back().second;
  }
  if (!spec.von_mises.empty()) {
    std::vector<CsvColumn> cols = {{"time", "s"}};
    for (std::size_t i = 0; i < spec.von_mises.size(); ++i) {
      const auto& v = spec.von_mises[i];
      const std::string where = "/outputs/histories/von_mises/" + std::to_string(i);
      VmTarget t;
      if (v.kind == config::VonMisesSample::Kind::element) {
        Index b, e;
        if (!locate(m, v.element, b, e))
          throw Error(where + "/element = " + std::to_string(v.element) + ": must be an element id < " +
                      std::to_string(m.n_elements()) + " (the scene's element count)");
        t = {b, e, e + 1};
        cols.push_back({"von_mises_element_" + std::to_string(v.element), "Pa"});
      } else if (v.kind == config::VonMisesSample::Kind::point) {
        // Nearest element centroid in the reference configuration (t = 0).
        Real best = std::numeric_limits<Real>::infinity();
        int global = 0, best_global = -1;
        for (Index b = 0; b < static_cast<Index>(m.blocks.size()); ++b) {
          const auto& blk = m.blocks[b];
          const int npe = nodes_per_element(blk.kind);
          for (Index e = 0; e < blk.n_elements(); ++e, ++global) {
            Real cx = 0, cy = 0;
            for (int a = 0; a < npe; ++a) {
              cx += m.nodes.x0[blk.conn[npe * e + a]];
              cy += m.nodes.y0[blk.conn[npe * e + a]];
            }
            const Real d = (cx / npe - v.x) * (cx / npe - v.x) + (cy / npe - v.y) * (cy / npe - v.y);
            if (d < best) {
              best = d;
              t = {b, e, e + 1};
              best_global = global;
            }
          }
        }
        if (best_global < 0) throw Error(where + "/point: the scene has no elements");
        cols.push_back({"von_mises_element_" + std::to_string(best_global) + "_nearest_point", "Pa"});
      } else {
        if (v.grain >= m.n_bodies())
          throw Error(where + "/grain_max = " + std::to_string(v.grain) + ": must be a body id < " +
                      std::to_string(m.n_bodies()) + " (the scene's body count)");
        const Body& body = m.bodies[v.grain];
        t = {body.block, body.elem_begin, body.elem_end};
        cols.push_back({"von_mises_max_grain_" + std::to_string(v.grain), "Pa"});
      }
      vm_.push_back(t);
    }
    tables_.emplace_back("von_mises", CsvTable(cols));
    vm_table_ = &tables_.back().second;
  }
  if (spec.walls) {
    std::vector<CsvColumn> cols = {{"time", "s"}};
    const auto add = [&](const std::string& name) {
      cols.push_back({"fn_" + name, "N/m"});
      cols.push_back({"ft_" + name, "N/m"});
      cols.push_back({"sigma_" + name, "Pa"});
      cols.push_back({"tau_" + name, "Pa"});
    };
    for (const RigidWall& w : m.walls) add(w.name);
    for (const WallStrip& w : m.wall_strips) add(w.name);
    tables_.emplace_back("walls", CsvTable(cols));
    walls_ = &tables_.back().second;
  }
}

Step HistorySampler::von_mises_cost() const {
  Step n = 0;
  for (const auto& t : vm_) n += t.elem_end - t.elem_begin;
  return n;
}

void HistorySampler::sample(ExplicitSolver& s) {
  const Real t = s.time();
  // The ledger pass also evaluates the forces of this state if they are not
  // yet (the wall loads are those of the last force evaluation).
  if (energy_ || cell_ke_ || walls_) s.update_energy();
  if (energy_) {
    const EnergyLedger& l = s.energy();
    std::vector<Real> row = {t,
                             static_cast<Real>(s.step_count()),
                             l.kinetic,
                             l.internal,
                             l.hourglass,
                             l.contact,
                             l.friction_dissipated,
                             l.damping_dissipated};
    if (bulk_) row.push_back(l.bulk_viscosity_dissipated);
    for (const Real v : {l.deactivation, l.external_work, l.balance_error()}) row.push_back(v);
    energy_->add_row(row);
  }
  if (cell_ke_) {
    // Every deformable body of the model is a grain (walls are rigid), so the
    // ledger's kinetic energy is the cell's.
    cell_ke_->add_row({t, s.energy().kinetic});
  }
  if (grain_ke_) {
    std::vector<Real> row = {t};
    for (int g : spec_.grains) row.push_back(s.body_kinetic_energy(g));
    grain_ke_->add_row(row);
  }
  if (vm_table_) {
    std::vector<Real> row = {t};
    for (const auto& v : vm_) {
      Real mx = 0;
      for (Index e = v.elem_begin; e < v.elem_end; ++e) mx = std::max(mx, s.von_mises_of(v.block, e));
      row.push_back(mx);
    }
    vm_table_->add_row(row);
  }
  if (walls_) walls_->add_row(wall_row(s));
}

// A rigid wall's row is its mean load over the interval since the previous
// sample, (I(t) - I(t_prev)) / (t - t_prev) from the solver's time-integrated
// impulse I = sum G^n dt: the load that changed the grains' momentum over the
// interval, so that contacts shorter than the sampling interval (every impact
// of stiff grains) are in it and a window's mean is the exact time average.
// The first sample (no interval yet) is the instantaneous load, the limit of
// that mean. A deformable strip's row is its face reaction of the last step.
std::vector<Real> HistorySampler::wall_row(ExplicitSolver& s) {
  const Real t = s.time();
  s.wall_loads(loads_);
  s.wall_impulses(impulses_);
  const bool interval = have_previous_ && t > previous_time_ && previous_impulses_.size() == impulses_.size();
  std::vector<Real> row = {t};
  for (std::size_t k = 0; k < loads_.size(); ++k) {
    WallLoad w = loads_[k];
    if (interval && k < impulses_.size()) {
      const Real span = t - previous_time_;
      w.fn = (impulses_[k].fn - previous_impulses_[k].fn) / span;
      w.ft = (impulses_[k].ft - previous_impulses_[k].ft) / span;
      // The stresses are those forces over the length, as resolve_wall_load gives them.
      if (w.length > 0) {
        w.sigma = w.fn / w.length;
        w.tau = w.ft / w.length;
      }
    }
    row.insert(row.end(), {w.fn, w.ft, w.sigma, w.tau});
  }
  previous_impulses_ = impulses_;
  previous_time_ = t;
  have_previous_ = true;
  return row;
}

void HistorySampler::write(const std::filesystem::path& folder, std::vector<std::filesystem::path>& written) const {
  for (const auto& [name, table] : tables_) {
    const auto p = folder / (name + ".csv");
    table.write(p);
    written.push_back(p);
  }
}

const output::CsvTable* HistorySampler::table(const std::string& name) const {
  for (const auto& [n, t] : tables_)
    if (n == name) return &t;
  return nullptr;
}

}  // namespace granfem::run

// ---- checkpoints (--resume) --------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem::run {

void HistorySampler::save_state(std::vector<char>& out) const {
  // Layout 2 adds the walls' impulses at the last sample (wall_row()).
  StateWriter w(out, "GFHISTS1", 2);
  w.put(static_cast<std::uint64_t>(tables_.size()));
  for (const auto& [name, t] : tables_) {
    w.put_string(name);
    w.put(static_cast<std::uint64_t>(t.columns().size()));
    std::vector<Real> values;
    for (std::size_t r = 0; r < t.n_rows(); ++r)
      for (std::size_t c = 0; c < t.columns().size(); ++c) values.push_back(t.at(r, c));
    w.put_vector(values);
  }
  w.put(static_cast<std::uint8_t>(have_previous_));
  w.put(previous_time_);
  std::vector<Real> impulses;
  for (const WallLoad& l : previous_impulses_) impulses.insert(impulses.end(), {l.fn, l.ft, l.sigma, l.tau});
  w.put_vector(impulses);
}

void HistorySampler::restore_state(const std::vector<char>& in) {
  StateReader r(in, "GFHISTS1", 1, 2, "history sampler state");
  r.expect(static_cast<std::uint64_t>(tables_.size()), "table count");
  for (auto& [name, t] : tables_) {
    if (r.get_string("table name") != name) throw Error("history sampler state: tables in another order");
    const std::size_t nc = t.columns().size();
    r.expect(static_cast<std::uint64_t>(nc), "column count");
    if (t.n_rows() != 0) throw Error("history sampler state: restore into a sampler that has rows");
    std::vector<Real> values;
    r.get_vector(values, "rows");
    if (nc == 0 || values.size() % nc != 0) throw Error("history sampler state: a partial row");
    for (std::size_t k = 0; k < values.size(); k += nc)
      t.add_row(std::vector<Real>(values.begin() + static_cast<std::ptrdiff_t>(k),
                                  values.begin() + static_cast<std::ptrdiff_t>(k + nc)));
  }
  // A layout-1 checkpoint has no impulses: the first wall row after it is
  // instantaneous, as a run's first.
  have_previous_ = false;
  previous_impulses_.clear();
  if (r.version() >= 2) {
    have_previous_ = r.get<std::uint8_t>() != 0;
    previous_time_ = r.get<Real>();
    std::vector<Real> impulses;
    r.get_vector(impulses, "wall impulses");
    if (impulses.size() % 4 != 0) throw Error("history sampler state: a partial wall impulse");
    for (std::size_t k = 0; k < impulses.size(); k += 4) {
      WallLoad l;
      l.fn = impulses[k];
      l.ft = impulses[k + 1];
      l.sigma = impulses[k + 2];
      l.tau = impulses[k + 3];
      previous_impulses_.push_back(l);
    }
  }
  r.finish();
}

}  // namespace granfem::run
