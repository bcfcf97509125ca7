// build/granfem: the command line (CLI11). See `granfem --help` and
// configs/README.md. Exit codes: 0 ok, 1 run failed (report.json says why),
// 2 bad input (message names the JSON pointer; nothing written), 3
// interrupted by SIGTERM or SIGINT (the step in progress finished, a
// checkpoint and report.json "interrupted" written; --resume continues).
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "pipelines/config/config_schema.hpp"
#include "pipelines/config/run_config.hpp"
#include "pipelines/nightly/nightly_command.hpp"
#include "pipelines/nightly/nightly_task.hpp"
#include "pipelines/run/init_command.hpp"
#include "pipelines/run/interrupt.hpp"
#include "pipelines/run/run_command.hpp"
#include "solver/core/errors.hpp"

int main(int argc, char** argv) {
  using granfem::run::RunOptions;
  // Named here, so that the help (and the man page made from it) never shows argv[0]'s path.
  CLI::App app{"granfem: explicit finite elements for granular flows of deformable grains", "granfem"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("granfem ") + GRANFEM_VERSION);
  app.footer(
      "Examples:\n"
      "  granfem run configs/default.json --out out/default\n"
      "  granfem run configs/paper/fig3a_round.json --out out/fig3a --threads 2\n"
      "  granfem run configs/default.json --set solver.t_end=\"2 ms\" --steps 100\n"
      "  granfem validate configs/paper/fig11_couette.json\n"
      "  granfem nightly configs/paper --out out/nightly\n"
      "  granfem init my-figures\n"
      "  granfem keys > configs/README.md\n"
      "Installed, the shipped configs are in PREFIX/share/granfem/configs;\n"
      "a config names one of them as \"extends\": \"granfem:paper/fig6_round.json\".");

  RunOptions opt;
  std::string config;
  std::string out = "out";

  CLI::App* run = app.add_subcommand("run", "run one config (every run of its sweep)");
  run->add_option("CONFIG", config, "config file (JSON)")->required();
  run->add_option("--out", out, "output folder (default: out)");
  run->add_option("--threads", opt.threads,
                  "most threads a step uses (default: solver.threads, else every core; a loop takes a team only "
                  "when its work pays for one, so more threads never slow a run)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--set", opt.sets, "override a key: key.path=value (repeatable)");
  run->add_option("--steps", opt.max_steps, "stop after N steps, writing every requested output of that state")
      ->check(CLI::Range(static_cast<long long>(1), static_cast<long long>(1) << 62));
  run->add_flag("--force", opt.force, "re-solve even when cached solver results are current");
  run->add_flag("--resume", opt.resume, "continue from the last checkpoint");
  run->add_flag("--quiet", opt.quiet, "no progress output");
  run->footer(
      "Examples:\n"
      "  granfem run configs/default.json --out out/default\n"
      "  granfem run configs/paper/fig3a_round.json --out out/fig3a --set contact.friction.grain-grain=0.5\n"
      "  granfem run configs/default.json --out out/smoke --steps 50 --quiet\n"
      "  granfem run configs/default.json --out out/default --resume");

  std::vector<std::string> validate_sets;
  CLI::App* validate =
      app.add_subcommand("validate", "check a config without running it (exit 0, or 2 with the message)");
  validate->add_option("CONFIG", config, "config file (JSON)")->required();
  validate->add_option("--set", validate_sets, "override a key: key.path=value (repeatable)");
  validate->footer("Example:\n  granfem validate configs/paper/fig3a_round.json");

  std::string dir;
  granfem::nightly::NightlyOptions nopt;
  std::string collect;
  CLI::App* nightly = app.add_subcommand(
      "nightly", "run every config under DIR, re-solving only what changed, re-rendering only what changed");
  nightly->add_option("DIR", dir, "folder of configs (*.json, recursively)");
  CLI::Option* nightly_out =
      nightly->add_option("--out", out, "output folder: one sub-folder per config (shared by the nodes with slurm)");
  nightly->add_option("--threads", opt.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  nightly->add_option("--steps", opt.max_steps, "stop each run after N steps");
  nightly->add_flag("--force", opt.force, "re-solve everything");
  nightly->add_flag("--quiet", opt.quiet, "no progress output");
  nightly->add_option("--scheduler", nopt.scheduler, "local: in this process (default); slurm: one Slurm job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  nightly->add_option("--cpus-per-task", nopt.slurm.cpus_per_task, "slurm: cores per task (default: the runs' threads)")
      ->check(CLI::Range(1, 4096));
  nightly->add_option("--mem", nopt.slurm.mem_mb, "slurm: memory per task [MB] (default: from the scene)")
      ->check(CLI::Range(1, 1 << 30));
  nightly
      ->add_option("--time-limit", nopt.slurm.time_minutes,
                   "slurm: time limit per task [min] (default: from last night's timings)")
      ->check(CLI::Range(1, 1 << 30));
  nightly->add_option("--sbatch-arg", nopt.slurm.sbatch_args, "slurm: extra sbatch option, e.g. --partition=long")
      ->allow_extra_args(false);
  nightly
      ->add_option("--jobs", nopt.jobs,
                   "local: runs side by side, each a process of its own (default: cores / threads per run)")
      ->check(CLI::Range(1, 4096));
  bool no_wait = false;
  nightly->add_flag("--no-wait", no_wait, "slurm: return once submitted; gather with --collect OUT");
  nightly->add_option("--collect", collect, "gather a submitted night's results into OUT (no DIR)");
  nightly->footer(
      "Examples:\n  granfem nightly configs/paper --out out/nightly\n"
      "  granfem nightly configs/paper --out /shared/nightly --scheduler slurm --sbatch-arg=--partition=long\n"
      "  granfem nightly configs/paper --out /shared/nightly --scheduler slurm --no-wait\n"
      "  granfem nightly --collect /shared/nightly");

  std::string task_plan;
  long long task_index = -1;
  CLI::App* task = app.add_subcommand("nightly-task", "one planned run of a night (what a Slurm array task runs)");
  task->group("");  // internal: not in the help
  task->add_option("PLAN", task_plan, "OUT/.nightly/plan.json")->required();
  task->add_option("INDEX", task_index, "the run's index in the plan")->required();
  bool task_resume = false;
  task->add_flag("--resume", task_resume, "continue from the run's last checkpoint (a retried task)");

  std::string init_dir;
  CLI::App* init = app.add_subcommand(
      "init", "write a starter folder: a config extending a shipped paper config, a README, a .gitignore");
  init->add_option("DIR", init_dir, "new or empty folder")->required();
  init->footer("Example:\n  granfem init my-figures && cd my-figures && granfem nightly configs --out out");

  bool schema = false;
  CLI::App* keys = app.add_subcommand("keys", "print the config key table (Markdown; configs/README.md is its output)");
  keys->add_flag("--schema", schema,
                 "print a JSON Schema (draft 2020-12) of the config instead (configs/schema.json is its output)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad command line = bad input
  }
  opt.out = out;
  try {
    // nightly-task too: Slurm stops a task (time limit, scancel, node
    // failure) with SIGTERM, and the run then leaves its checkpoint.
    if (*run || *nightly || *task) granfem::run::install_interrupt_handlers();
    if (*run) return granfem::run::run_command(config, opt);
    if (*validate) return granfem::run::validate_command(config, validate_sets);
    if (*nightly) {
      if (!collect.empty()) {
        if (!dir.empty()) {
          std::fprintf(stderr, "granfem nightly: --collect OUT takes no DIR\n");
          return 2;
        }
        return granfem::nightly::nightly_collect_command(collect);
      }
      if (dir.empty() || nightly_out->count() == 0) {
        std::fprintf(stderr, "granfem nightly: DIR and --out OUT are required (or --collect OUT alone)\n");
        return 2;
      }
      nopt.run = opt;
      nopt.slurm.wait = !no_wait;
      return granfem::nightly::nightly_command(dir, nopt);
    }
    if (*task) return granfem::nightly::nightly_task_command(task_plan, task_index, task_resume);
    if (*init) return granfem::run::init_command(init_dir);
    std::cout << (schema ? granfem::config::config_schema_json() : granfem::config::keys_markdown());
    return 0;
  } catch (const granfem::Error& e) {
    std::fprintf(stderr, "granfem: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    // A library's bare text ("vector::_M_fill_insert") names neither what
    // nor where: say which command met it.
    const char* what = *run ? "run" : *validate ? "validate" : *nightly ? "nightly" : *init ? "init" : "keys";
    std::fprintf(stderr, "granfem: unexpected error in `granfem %s`: %s (a granfem defect: please report it)\n", what,
                 e.what());
    return 1;
  }
}
