#include "pipelines/run/render_stage.hpp"

#include <cmath>
#include <memory>

#include "pipelines/output/csv_table.hpp"
#include "render/fringe_renderer.hpp"
#include "render/movie_encoder.hpp"
#include "render/offscreen_context.hpp"
#include "render/plot.hpp"
#include "solver/core/errors.hpp"

namespace granfem::run {

namespace fs = std::filesystem;
using nlohmann::json;

json to_json(const std::vector<FrameEntry>& frames) {
  json a = json::array();
  for (const auto& f : frames)
    a.push_back({{"step", f.step},
                 {"time", f.time},
                 {"file", f.file},
                 {"fringe", f.fringe},
                 {"chains", f.chains},
                 {"movie", f.movie},
                 {"vtu", f.vtu}});
  return a;
}

std::vector<FrameEntry> frames_from_json(const json& j) {
  std::vector<FrameEntry> out;
  for (const auto& e : j)
    out.push_back({e.at("step").get<Step>(), e.at("time").get<Real>(), e.at("file").get<std::string>(),
                   e.at("fringe").get<bool>(), e.at("chains").get<bool>(), e.at("movie").get<bool>(),
                   e.at("vtu").get<bool>()});
  return out;
}

namespace {

render::ColorMap colormap_of(const std::string& name) {
  using render::ColorMap;
  if (name == "viridis") return ColorMap::viridis;
  if (name == "plasma") return ColorMap::plasma;
  if (name == "inferno") return ColorMap::inferno;
  if (name == "cividis") return ColorMap::cividis;
  if (name == "gray") return ColorMap::gray;
  return ColorMap::lsdyna;
}

// The config's render section as render/'s settings.
render::FringeSettings fringe_settings(const config::RunConfig& c) {
  render::FringeSettings s;
  const config::RenderSpec& r = c.render;
  s.width = r.width + (r.width % 2);  // yuv420p movies need even sizes; stills share the size
  s.height = r.height + (r.height % 2);
  s.colormap = colormap_of(r.colormap);
  s.bands = r.bands;
  s.range = r.range == "fixed"   ? render::RangeMode::fixed
            : r.range == "frame" ? render::RangeMode::per_frame
                                 : render::RangeMode::global;
  s.range_min = r.range_min;
  s.range_max = r.range_max;
  s.unit = c.display_units == config::DisplayUnits::inch ? render::StressUnit::psi : render::StressUnit::pa;
  s.show_edges = r.edges;
  s.location = r.nodal ? render::FieldLocation::nodal : render::FieldLocation::cell;
  s.title = r.title;
  s.view.displacement_scale = r.displacement_scale;
  s.force_chains.threshold_factor = r.chain_threshold;
  s.force_chains.max_width_px = r.chain_max_width;
  return s;
}

std::string step_name(const std::string& prefix, Step step, const std::string& ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%09lld%s", prefix.c_str(), static_cast<long long>(step), ext.c_str());
  return buf;
}

// Lazily created: a context only when the first image or plot is drawn.
struct LazyContext {
  render::Backend backend;
  int w, h;
  std::unique_ptr<render::OffscreenContext> ctx;
  render::OffscreenContext& get() {
    if (!ctx) ctx = std::make_unique<render::OffscreenContext>(backend, w, h);
    return *ctx;
  }
};

std::vector<Real> column(const output::CsvTable& t, std::size_t c) {
  std::vector<Real> v(t.n_rows());
  for (std::size_t r = 0; r < t.n_rows(); ++r) v[r] = t.at(r, c);
  return v;
}

std::string label_of(const output::CsvColumn& c) { return c.quantity + " [" + c.unit + "]"; }

// One plot per history/profile CSV present, beside it.
// A profile series against y/H (up), leaving out the bins without a value
// (NaN: no grain centre, or no node, ever entered them).
render::PlotSeries profile_series(const std::string& label, const std::vector<Real>& q, const std::vector<Real>& y) {
  render::PlotSeries s{label, {}, {}, true};
  for (std::size_t i = 0; i < q.size(); ++i)
    if (std::isfinite(q[i])) {
      s.x.push_back(q[i]);
      s.y.push_back(y[i]);
    }
  return s;
}

// Profiles with by_grain_centre: u/U by grain centre beside u/U by material
// (node mass), each labelled; T/U^2 by grain centre.
void plot_grain_profiles(LazyContext& lc, const output::CsvTable& material, const output::CsvTable& grains,
                         const fs::path& folder, const config::ProfilesSpec& p, std::vector<fs::path>& out) {
  const auto draw = [&](const std::vector<render::PlotSeries>& series, const std::string& title,
                        const std::string& xlabel, const std::string& name) {
    render::PlotSettings ps;
    ps.title = title;
    ps.x_label = xlabel;
    ps.y_label = "y/H";
    ps.legend = series.size() > 1;
    const fs::path png = folder / name;
    render::write_plot_png(lc.get(), series, ps, png.string());
    out.push_back(png);
  };
  if (p.velocity)
    draw({profile_series("by grain centre", column(grains, 2), column(grains, 0)),
          profile_series("by material (node mass)", column(material, 2), column(material, 0))},
         "velocity profile across the gap", "u/U", "velocity_profile.png");
  draw({profile_series("by grain centre", column(grains, 4), column(grains, 0))}, "granular temperature across the gap",
       "T/U^2", "temperature_profile.png");
}

void plot_csvs(LazyContext& lc, const fs::path& run_dir, const config::RunConfig& c, std::vector<fs::path>& out) {
  const auto& o = c.outputs;
  auto plot = [&](const fs::path& csv, std::size_t xcol, std::vector<std::size_t> ycols, const std::string& title,
                  const std::string& ylabel, bool swap_axes) {
    if (!fs::exists(csv)) return;
    const output::CsvTable t = output::read_csv(csv);
    if (t.n_rows() == 0) return;
    std::vector<render::PlotSeries> series;
    for (std::size_t yc : ycols) {
      render::PlotSeries s;
      s.label = t.columns()[yc].quantity;
      s.x = column(t, xcol);
      s.y = column(t, yc);
      if (swap_axes) std::swap(s.x, s.y);
      s.markers = t.n_rows() < 40;
      series.push_back(std::move(s));
    }
    render::PlotSettings ps;
    ps.title = title;
    ps.x_label = swap_axes ? ylabel : label_of(t.columns()[xcol]);
    ps.y_label = swap_axes ? label_of(t.columns()[xcol]) : ylabel;
    const fs::path png = fs::path(csv).replace_extension(".png");
    render::write_plot_png(lc.get(), series, ps, png.string());
    out.push_back(png);
  };
  const fs::path h = run_dir / o.histories.folder;
  if (o.histories.enabled) {
    plot(h / "energy.csv", 0, {2, 3, 4, 5, 6, 7, 9}, "energy ledger", "energy [J/m]", false);
    plot(h / "cell_kinetic_energy.csv", 0, {1}, "kinetic energy of the cell", "kinetic energy [J/m]", false);
    if (fs::exists(h / "grain_kinetic_energy.csv")) {
      const auto t = output::read_csv(h / "grain_kinetic_energy.csv");
      std::vector<std::size_t> cols;
      for (std::size_t i = 1; i < t.columns().size(); ++i) cols.push_back(i);
      plot(h / "grain_kinetic_energy.csv", 0, cols, "kinetic energy of chosen grains", "kinetic energy [J/m]", false);
    }
    if (fs::exists(h / "walls.csv")) {  // the stresses: columns sigma_*, tau_* of each wall
      const auto t = output::read_csv(h / "walls.csv");
      std::vector<std::size_t> cols;
      for (std::size_t i = 3; i < t.columns().size(); i += 4) cols.insert(cols.end(), {i, i + 1});
      plot(h / "walls.csv", 0, cols, "wall stresses (sigma = normal, tau = shear)", "stress [Pa]", false);
    }
    if (fs::exists(h / "von_mises.csv")) {
      const auto t = output::read_csv(h / "von_mises.csv");
      std::vector<std::size_t> cols;
      for (std::size_t i = 1; i < t.columns().size(); ++i) cols.push_back(i);
      plot(h / "von_mises.csv", 0, cols, "von Mises stress history", "von Mises stress [Pa]", false);
    }
  }
  if (o.profiles.enabled) {
    const fs::path p = run_dir / o.profiles.folder / "profiles.csv";
    if (fs::exists(p)) {
      const output::CsvTable t = output::read_csv(p);
      // The quantity along x, y/H up, empty bins left out; axes as the
      // papers label them (u/U, y/H), not the CSV's column names.
      auto one = [&](std::size_t yc, const std::string& title, const std::string& xlabel, const std::string& name) {
        const render::PlotSeries s = profile_series("this run", column(t, yc), column(t, 0));
        render::PlotSettings ps;
        ps.title = title;
        ps.x_label = xlabel;
        ps.y_label = "y/H [-]";
        ps.legend = false;
        const fs::path png = run_dir / o.profiles.folder / name;
        render::write_plot_png(lc.get(), {s}, ps, png.string());
        out.push_back(png);
      };
      const fs::path g = run_dir / o.profiles.folder / "profiles_grains.csv";
      if (o.profiles.by_grain_centre && fs::exists(g)) {
        plot_grain_profiles(lc, t, output::read_csv(g), run_dir / o.profiles.folder, o.profiles, out);
      } else if (o.profiles.velocity) {
        one(2, "velocity profile across the gap", "u/U [-]", "velocity_profile.png");
      }
      if (o.profiles.solid_fraction)
        one(4, "solid fraction across the gap", "solid fraction [-]", "solid_fraction_profile.png");
    }
  }
}

}  // namespace

RenderOutcome render_stage(const fs::path& run_dir, const config::RunConfig& c, const std::vector<FrameEntry>& frames,
                           const Plan& plan) {
  RenderOutcome r;
  const auto contexts0 = render::OffscreenContext::contexts_created();
  const auto encoders0 = render::MovieEncoder::encoders_opened();
  const render::FringeSettings base = fringe_settings(c);
  LazyContext lc{render::parse_backend(c.render.backend), base.width, base.height, nullptr};
  const config::OutputsSpec& o = c.outputs;

  if (plan.render_images) {
    // ONE FringeRenderer on the run's context: two renderers on one context
    // would both draw into every image. Force-chain images switch its
    // settings (geometry only + chains) and back.
    std::vector<std::string> vm_paths;
    for (const auto& f : frames)
      if (f.fringe || f.movie) vm_paths.push_back((run_dir / f.file).string());
    render::FringeRenderer fringe(lc.get(), base);
    if (!vm_paths.empty() && base.range == render::RangeMode::global)
      fringe.set_global_range(render::global_field_range(vm_paths, "von_mises"));
    std::unique_ptr<render::MovieEncoder> movie;
    if (plan.encoder) {
      render::MovieSettings ms;
      ms.fps = o.movie.fps;
      ms.crf = o.movie.crf;
      movie = std::make_unique<render::MovieEncoder>((run_dir / o.movie.file).string(), base.width, base.height, ms);
    }
    render::FringeSettings chain_settings = base;
    chain_settings.field = "";  // geometry only, chains over it
    chain_settings.force_chains.enabled = true;
    chain_settings.reject_flat_image = false;
    for (const auto& f : frames) {
      if (!(f.fringe || f.movie || f.chains)) continue;
      const frame::Frame fr = frame::read_frame((run_dir / f.file).string());
      if (f.fringe) {
        render::FringeSettings s = base;
        s.force_chains.enabled = o.fringes.force_chains;
        fringe.set_settings(s);
        const fs::path png = run_dir / o.fringes.folder / step_name("fringe", f.step, ".png");
        fs::create_directories(png.parent_path());
        fringe.render_png(fr, png.string());
        r.outputs.push_back(png);
      }
      if (f.movie && movie) {
        render::FringeSettings s = base;
        s.force_chains.enabled = o.movie.force_chains;
        fringe.set_settings(s);
        movie->add_frame(fringe.render(fr));
      }
      if (f.chains && o.force_chains.enabled) {
        fringe.set_settings(chain_settings);
        const fs::path png = run_dir / o.force_chains.folder / step_name("force_chains", f.step, ".png");
        fs::create_directories(png.parent_path());
        fringe.render_png(fr, png.string());
        r.outputs.push_back(png);
      }
    }
    if (movie) {
      movie->finish();
      r.outputs.push_back(run_dir / o.movie.file);
    }
  }
  if (plan.render_plots) plot_csvs(lc, run_dir, c, r.outputs);
  r.gl_contexts = render::OffscreenContext::contexts_created() - contexts0;
  r.encoders = render::MovieEncoder::encoders_opened() - encoders0;
  return r;
}

std::vector<fs::path> render_sweep_figures(const fs::path& out_dir, const config::RunConfig& c,
                                           const std::vector<std::pair<std::string, fs::path>>& runs) {
  std::vector<fs::path> out;
  const auto& o = c.outputs;
  std::vector<render::PlotSeries> profiles, energies;
  for (const auto& [label, dir] : runs) {
    const fs::path p = dir / o.profiles.folder / "profiles.csv";
    if (o.profiles.enabled && o.profiles.velocity && fs::exists(p)) {
      const auto t = output::read_csv(p);
      profiles.push_back({label, column(t, 2), column(t, 0), true});
    }
    const fs::path h = dir / o.histories.folder / "cell_kinetic_energy.csv";
    if (o.histories.enabled && fs::exists(h)) {
      const auto t = output::read_csv(h);
      energies.push_back({label, column(t, 0), column(t, 1), false});
    }
  }
  if (profiles.empty() && energies.empty()) return out;
  const render::FringeSettings base = fringe_settings(c);
  LazyContext lc{render::parse_backend(c.render.backend), base.width, base.height, nullptr};
  const auto overlay = [&](const std::vector<render::PlotSeries>& series, const char* title, const char* x_label,
                           const char* y_label, const char* file) {
    if (series.empty()) return;
    render::PlotSettings ps;
    ps.title = title;
    ps.x_label = x_label;
    ps.y_label = y_label;
    const fs::path png = out_dir / file;
    render::write_plot_png(lc.get(), series, ps, png.string());
    out.push_back(png);
  };
  overlay(profiles, "velocity profiles", "u/U [-]", "y/H [-]", "sweep_velocity_profile.png");
  overlay(energies, "kinetic energy of the cell", "time [s]", "kinetic energy [J/m]", "sweep_kinetic_energy.png");
  return out;
}

}  // namespace granfem::run
