#include "pipelines/run/run_scene.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "frame/frame.hpp"
#include "pipelines/config/config_error.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/output/vtu_writer.hpp"
#include "pipelines/run/cache_key.hpp"
#include "pipelines/run/checkpoint.hpp"
#include "pipelines/run/frame_builder.hpp"
#include "pipelines/run/history_sampler.hpp"
#include "pipelines/run/interrupt.hpp"
#include "pipelines/run/pipeline_state.hpp"
#include "pipelines/run/plan.hpp"
#include "pipelines/run/profile_sampler.hpp"
#include "pipelines/run/progress.hpp"
#include "pipelines/run/render_stage.hpp"
#include "pipelines/run/restitution_stage.hpp"
#include "pipelines/run/run_recorder.hpp"
#include "pipelines/run/solve_report.hpp"
#include "pipelines/run/window_report.hpp"
#include "solver/activity/activity_manager.hpp"
#include "solver/core/errors.hpp"
#include "solver/core/state_blob.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A cache stamp (solve.json, render.json): nullopt when absent, or when
// damaged (not a JSON object), then with why in `damaged`: a damaged stamp is
// a cache miss that says so, never an error.
std::optional<json> read_stamp(const fs::path& p, std::string& damaged) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    json j = json::parse(in);
    if (j.is_object()) return j;
    damaged = p.filename().string() + " is damaged (not a JSON object)";
  } catch (const json::exception& e) {
    damaged = p.filename().string() + " is damaged (" + e.what() + ")";
  }
  return std::nullopt;
}

// The first recorded frame that does not read whole ("" when all do): a
// truncated frame is never rendered as if whole.
std::string damaged_frame(const fs::path& dir, const std::vector<FrameEntry>& frames) {
  for (const auto& f : frames) try {
      frame::read_frame((dir / f.file).string());
    } catch (const frame::FrameError& e) {
      return e.what();
    }
  return "";
}

void write_json(const fs::path& p, const json& j) { output::write_file_atomic(p, j.dump(2) + "\n"); }

std::string rel(const fs::path& p, const fs::path& base) { return fs::relative(p, base).generic_string(); }

// A failure's text for report.json and the console: granfem's own errors say
// what and where; anything else (a standard-library or third-party exception,
// whose bare text such as "vector::_M_fill_insert" says neither) is named
// with what the run was doing.
std::string failure_text(const std::exception& e, const std::string& doing) {
  if (dynamic_cast<const Error*>(&e) || dynamic_cast<const frame::FrameError*>(&e)) return e.what();
  return "unexpected error while " + doing + ": " + e.what() + " (a granfem defect: please report it with config.json)";
}

json skipped_json(const std::vector<Skipped>& s) {
  json a = json::array();
  for (const auto& k : s) a.push_back({{"what", k.what}, {"reason", k.reason}});
  return a;
}

// Everything the solve stage produces and the report needs; stored as
// solve.json (the cache stamp) so that a cache hit reports the same.
struct SolveResult {
  json scene, solver, energy, contact, counters;
  json statistics = json::object();  // window statistics (window_report.hpp): report.json's "walls", "steadiness"
  std::vector<FrameEntry> frames;
  std::vector<std::string> outputs;  // relative paths
  std::vector<Skipped> skipped;
  json stages = json::object();
  std::string status = "ok";
};

json to_json(const SolveResult& r, const std::string& key) {
  json j = {{"key", key},
            {"status", r.status},
            {"scene", r.scene},
            {"solver", r.solver},
            {"energy", r.energy},
            {"contact", r.contact},
            {"counters", r.counters},
            {"frames", to_json(r.frames)},
            {"outputs", r.outputs},
            {"skipped", skipped_json(r.skipped)},
            {"stages", r.stages}};
  if (!r.statistics.empty()) j["statistics"] = r.statistics;
  return j;
}

SolveResult solve_from_json(const json& j) {
  SolveResult r;
  r.status = j.at("status");
  r.scene = j.at("scene");
  r.solver = j.at("solver");
  r.energy = j.at("energy");
  r.contact = j.at("contact");
  r.counters = j.at("counters");
  r.frames = frames_from_json(j.at("frames"));
  r.outputs = j.at("outputs").get<std::vector<std::string>>();
  for (const auto& s : j.at("skipped")) r.skipped.push_back({s.at("what"), s.at("reason")});
  r.stages = j.at("stages");
  if (j.contains("statistics")) r.statistics = j.at("statistics");
  return r;
}

// --resume: restores the newest checkpoint that reads whole; a damaged one
// (truncated, DamagedCheckpoint) is named, listed in the report and skipped
// for the next older. Returns the restored step, -1 if none.
Step resume_from_newest_intact(const fs::path& folder, const std::string& key, Model& model, ExplicitSolver& solver,
                               RunRecorder& recorder, std::vector<std::string>& damaged) {
  for (const fs::path& from : checkpoints_newest_first(folder, damaged)) {
    try {
      const std::vector<char> ps = restore_checkpoint(from, key, model, solver);
      PipelineRecords records = recorder.records();
      restore_pipeline_state(records, ps, from);
    } catch (const DamagedCheckpoint& e) {
      damaged.push_back(e.what());
      continue;
    }
    for (const auto& d : damaged)
      std::fprintf(stderr, "granfem: --resume: skipped a damaged checkpoint (%s); resuming from %s\n", d.c_str(),
                   from.string().c_str());
    return solver.step_count();
  }
  for (const auto& d : damaged)
    std::fprintf(stderr, "granfem: --resume: skipped a damaged checkpoint (%s); no intact one: solving from step 0\n",
                 d.c_str());
  return -1;
}

// The event loop: one solver call per event, from the step of one event to
// the next step that records something (a jump between contacts lands there
// at the latest), with the contact pair resultants recorded by the step that
// lands on a frame drawing force chains. SIGTERM / SIGINT (interrupt.hpp):
// the advance ends after the step it is in, a checkpoint of it is written and
// Interrupted thrown. Returns the steps solved here that lie at or before the
// restored checkpoint's step: 0 by construction (the report proves it).
Step run_events(ExplicitSolver& solver, RunRecorder& recorder, const Plan& plan, const config::RunConfig& c,
                Step resume_step, Progress& progress, std::string& doing) {
  Step steps_replayed = 0;
  bool restored_step = resume_step >= 0;  // its samples, frames, checkpoint are in the checkpoint
  const auto stop = [] { return interrupt_signal() != 0; };
  // A checkpoint between two events continues that event's advance.
  if (resume_step > 0 && plan.next_event(resume_step - 1) != resume_step) solver.continue_interrupted_advance();
  bool interrupted = false;
  for (;;) {
    const Step k = solver.step_count();
    if (!restored_step) recorder.record(k);  // nothing is due at a step between events
    restored_step = false;
    if (k >= plan.last_step) break;
    if ((interrupted = stop())) break;
    const Step next = plan.next_event(k);
    if (k < resume_step) steps_replayed += std::min(next, resume_step) - k;
    solver.advance_to(
        next, plan.chains_due(next, c.outputs), [&](Step n) { progress.update(n); }, stop);
  }
  if (interrupted) {
    doing = "writing the checkpoint of an interrupted run";
    const std::string checkpoint = recorder.checkpoint_now(solver.step_count());
    throw Interrupted(interrupt_signal(), solver.step_count(), solver.time(), checkpoint);
  }
  return steps_replayed;
}

// The solve stage. Fills r; throws on failure (the caller reports it), after
// writing whatever was recorded so far (histories, frames index).
void solve(const PreparedRun& run, const fs::path& dir, const RunOptions& opt, const std::string& key,
           const std::string& label, SolveResult& r, Plan& plan_out, std::string& doing) {
  const config::RunConfig& c = run.config;
  auto t0 = Clock::now();
  doing = "building the scene";
  SceneReport srep;
  Model model = build_scene(c.scene, &srep);
  r.stages["scene_seconds"] = seconds_since(t0);
  r.scene = scene_report(srep);

  t0 = Clock::now();
  doing = "setting up the solver";
  SolverSettings ss = c.solver;
  if (opt.threads > 0) ss.threads = opt.threads;
  std::optional<ContactSettings> cs;
  if (c.contact.enabled) cs = c.contact;
  std::optional<RestitutionOutcome> restitution;
  if (cs && !c.restitution.empty()) {
    doing = "calibrating the restitution";
    const auto t_cal = Clock::now();
    restitution = calibrate_restitution(c, run.document.doc, dir, *cs);
    r.stages["restitution_seconds"] = seconds_since(t_cal);
    for (const auto& p : restitution->pairs)
      if (p.contains("warning"))
        std::fprintf(stderr, "granfem: warning: %s\n", p["warning"].get<std::string>().c_str());
    r.outputs.push_back("restitution.json");
  }
  ExplicitSolver solver(model, ss, cs);
  if (ss.threads > 0) solver.set_threads(ss.threads);
  doing = "making the plan";
  const Plan plan = make_plan(c, solver.dt(), opt.max_steps, true);
  plan_out = plan;
  r.skipped = plan.skipped;
  r.stages["setup_seconds"] = seconds_since(t0);

  RunRecorder recorder(c, plan, dir, key, solver, r.frames, r.outputs);

  // --resume: restart from the latest checkpoint (see checkpoint.hpp): the
  // state of its step, samples and frames of that step included, so the loop
  // continues with the next step; no step before it is solved again.
  Step resume_step = -1;
  std::vector<std::string> damaged;  // checkpoints --resume skipped
  if (opt.resume) {
    doing = "restoring the latest checkpoint";
    resume_step = resume_from_newest_intact(dir / c.outputs.checkpoints.folder, key, model, solver, recorder, damaged);
  }

  // The rate counts the steps this process solves (a resumed run's from its checkpoint).
  Progress progress(label, solver.step_count(), plan.last_step, solver.dt(), opt.quiet);
  t0 = Clock::now();
  SolveTotals totals;
  totals.updates0 = solver.counters().element_updates;
  totals.steps0 = solver.step_count();
  totals.resume_step = resume_step;
  doing = "solving";
  try {
    totals.steps_replayed = run_events(solver, recorder, plan, c, resume_step, progress, doing);
  } catch (...) {
    try {
      recorder.flush(true);
    } catch (const Error&) {
      // (a full disk): the failure that stopped the run is the one reported
    }
    r.solver["steps"] = solver.step_count();
    r.solver["time_reached"] = solver.time();
    r.solver["wall_seconds"] = seconds_since(t0);
    // How far the balance held: the ledger of the last energy pass (every
    // solver.energy_check_interval steps) before the stop.
    r.energy = ledger_json(solver.energy(), c.solver.bulk_viscosity.on());
    throw;
  }
  doing = "writing the solver report";
  progress.finish(solver.step_count());
  totals.wall_s = seconds_since(t0);
  r.stages["solve_seconds"] = totals.wall_s;
  recorder.flush(true);

  solver.update_energy();
  totals.frames_recorded = recorder.frames_recorded();
  totals.history_von_mises_cost = recorder.history_von_mises_cost();
  solver_report(solver, c, totals, r.solver, r.energy, r.contact, r.counters);
  if (restitution) {
    r.contact["restitution"] = restitution->pairs;
    r.counters["restitution_impacts"] = restitution->impacts;
  }
  if (const HistorySampler* h = recorder.histories())
    r.statistics = window_report(*h, c.outputs.histories, solver.model(), solver.time());
  if (!damaged.empty()) r.solver["resume"]["skipped_damaged"] = damaged;
}

// The cached solver results when they are current and whole (solve.json's key
// and every file it lists), else nullopt with why in `damaged`.
std::optional<SolveResult> cached_solve(const fs::path& dir, const RunOptions& opt, const std::string& skey,
                                        std::string& damaged) {
  const auto stamp = read_stamp(dir / "solve.json", damaged);
  if (!stamp || opt.force || opt.resume || stamp->value("key", "") != skey || stamp->value("status", "") != "ok")
    return std::nullopt;
  SolveResult old;
  try {
    old = solve_from_json(*stamp);
  } catch (const json::exception& e) {
    damaged = std::string("solve.json is damaged (") + e.what() + ")";
    return std::nullopt;
  }
  for (const auto& o : old.outputs)
    if (!fs::exists(dir / o)) return std::nullopt;
  for (const auto& f : old.frames)
    if (!fs::exists(dir / f.file)) return std::nullopt;
  damaged = damaged_frame(dir, old.frames);
  if (!damaged.empty()) return std::nullopt;
  return old;
}

// The solve stage: the cached results, or a solve (solve.json written either
// way a solve ends; a failed one's status keeps it from ever being a hit).
void solve_or_reuse(const PreparedRun& run, const fs::path& dir, const RunOptions& opt, const std::string& skey,
                    const std::string& label, SolveResult& r, Plan& plan, std::string& doing, RunOutcome& out) {
  std::string damaged;  // a damaged stamp or frame: why the cache is not used
  const bool had_stamp = fs::exists(dir / "solve.json");
  if (auto old = cached_solve(dir, opt, skey, damaged)) {
    r = std::move(*old);
    out.solve_note = "re-solve skipped: solver key " + skey + " unchanged (solve.json)";
    // The plan again, from the stored dt (same config, same dt).
    plan = make_plan(run.config, r.solver.at("dt").get<Real>(), opt.max_steps, true);
    return;
  }
  out.solve_note = opt.force          ? "solved (--force)"
                   : opt.resume       ? "solved (--resume)"
                   : !damaged.empty() ? "solved again: " + damaged + "; its results are regenerated"
                   : had_stamp        ? "solved: solver-relevant settings or granfem version changed"
                                      : "solved: no cached results";
  std::error_code ec;
  fs::remove(dir / "solve.json", ec);
  fs::remove(dir / "render.json", ec);
  r = SolveResult{};
  try {
    solve(run, dir, opt, skey, label, r, plan, doing);
  } catch (const std::exception& e) {
    r.status = failure_text(e, doing);
    try {
      write_json(dir / "solve.json", to_json(r, skey));  // status != ok: never a cache hit
    } catch (const Error&) {
      // (a full disk): the failure's own message is the one to report
    }
    throw;
  }
  write_json(dir / "solve.json", to_json(r, skey));
  out.solved = true;
}

void no_gl_counters(SolveResult& r) {
  r.counters["gl_contexts_created"] = 0;
  r.counters["encoders_opened"] = 0;
}

// The render stage: nothing to render, the cached render (render.json's key,
// after a cached solve), or a render. Appends the rendered files to outputs.
void render_or_reuse(const fs::path& dir, const config::RunConfig& c, const std::string& rkey, const Plan& plan,
                     SolveResult& r, std::vector<std::string>& outputs, std::string& doing, RunOutcome& out) {
  std::string render_damaged;
  auto rstamp = read_stamp(dir / "render.json", render_damaged);
  if (rstamp && !(rstamp->contains("outputs") && (*rstamp)["outputs"].is_array())) {
    render_damaged = "render.json is damaged (no outputs list)";
    rstamp.reset();
  }
  if (!plan.needs_gl()) {
    out.render_note = "render skipped: nothing to render";
    r.stages["render_seconds"] = 0.0;
    no_gl_counters(r);
    return;
  }
  if (rstamp && !out.solved && rstamp->value("key", "") == rkey) {
    out.render_note = "re-render skipped: render key " + rkey + " unchanged (render.json)";
    for (const auto& o : rstamp->at("outputs")) outputs.push_back(o.get<std::string>());
    no_gl_counters(r);
    return;
  }
  out.render_note = out.solved                ? "rendered"
                    : !render_damaged.empty() ? "re-rendered: " + render_damaged + ", solver results reused"
                                              : "re-rendered (render settings changed), solver results reused";
  doing = "rendering";
  const auto t0 = Clock::now();
  const RenderOutcome ro = render_stage(dir, c, r.frames, plan);
  r.stages["render_seconds"] = seconds_since(t0);
  std::vector<std::string> rendered;
  for (const auto& p : ro.outputs) rendered.push_back(rel(p, dir));
  outputs.insert(outputs.end(), rendered.begin(), rendered.end());
  r.counters["gl_contexts_created"] = ro.gl_contexts;
  r.counters["encoders_opened"] = ro.encoders;
  for (const auto& s : ro.skipped) r.skipped.push_back(s);
  write_json(dir / "render.json", json{{"key", rkey}, {"outputs", rendered}});
  out.rendered = true;
}

// report.json's sections after the status: the solve stage's, the stages'
// notes, the window statistics, and every file the run wrote.
void finish_report(json& report, const SolveResult& r, const RunOutcome& out, const std::string& skey,
                   std::vector<std::string> outputs) {
  report["scene"] = r.scene;
  report["solver"] = r.solver;
  report["solver"]["cache"] = out.solve_note;
  report["solver"]["key"] = skey;
  report["energy"] = r.energy;
  report["contact"] = r.contact;
  report["stages"] = r.stages;
  report["stages"]["skipped"] = skipped_json(r.skipped);
  report["stages"]["render"] = out.render_note;
  report["counters"] = r.counters;
  for (const auto& [name, section] : r.statistics.items()) report[name] = section;
  outputs.push_back("config.json");
  outputs.push_back("report.json");
  report["outputs"] = std::move(outputs);
}

// What a run that stopped early wrote (its solve stage's files and frames).
void append_solve_outputs(const SolveResult& r, std::vector<std::string>& outputs) {
  outputs.insert(outputs.end(), r.outputs.begin(), r.outputs.end());
}

}  // namespace

RunOutcome run_scene(const PreparedRun& run, const fs::path& dir, const RunOptions& opt, const std::string& label) {
  RunOutcome out;
  const config::RunConfig& c = run.config;
  const std::string skey = solver_key(run.document.doc, opt.max_steps);
  const std::string rkey = render_key(run.document.doc, skey);
  json report = {{"granfem_version", GRANFEM_VERSION}, {"description", c.description}, {"status", "running"}};
  std::vector<std::string> outputs;
  SolveResult r;
  Plan plan;
  std::string doing = "writing config.json";
  try {
    fs::create_directories(dir);
    write_json(dir / "config.json", run.document.doc);  // the run's own document: --set applied, sweep expanded
    solve_or_reuse(run, dir, opt, skey, label, r, plan, doing, out);
    outputs = r.outputs;
    for (const auto& f : r.frames) outputs.push_back(f.file);
    render_or_reuse(dir, c, rkey, plan, r, outputs, doing, out);
    report["status"] = "ok";
  } catch (const Interrupted& e) {
    report["status"] = "interrupted";
    report["interrupted"] = {{"signal", signal_name(e.signal())},
                             {"step", e.step()},
                             {"time", e.time()},
                             {"checkpoint", e.checkpoint()},
                             {"message", e.what()}};
    out.exit_code = exit_interrupted;
    append_solve_outputs(r, outputs);
    for (const auto& f : r.frames) outputs.push_back(f.file);
    if (std::find(outputs.begin(), outputs.end(), e.checkpoint()) == outputs.end()) outputs.push_back(e.checkpoint());
  } catch (const config::ConfigError& e) {
    // Bad input found late (a restitution target out of reach, known only
    // once its impacts ran): exit 2, as for any config error.
    report["status"] = e.what();
    out.exit_code = 2;
    append_solve_outputs(r, outputs);
  } catch (const std::exception& e) {
    report["status"] = failure_text(e, doing);
    out.exit_code = 1;
    append_solve_outputs(r, outputs);
  }
  finish_report(report, r, out, skey, std::move(outputs));
  out.report = report;
  try {
    write_json(dir / "report.json", report);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granfem: cannot write report.json: %s\n", e.what());
    out.exit_code = 1;
  }
  return out;
}

}  // namespace granfem::run
