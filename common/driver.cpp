#include "driver.hpp"

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <sstream>

#include "checkpoint.hpp"
#include "json.hpp"
#include "observables.hpp"
#include "scene.hpp"
#include "sidecar.hpp"
#include "sphview.hpp"
#include "wcsph.hpp"

namespace sph {

namespace {

// SIGINT and SIGTERM stop a one-process run at the next step boundary (StopSignals): the handler only records
// which arrived; the step loop reads it between steps, so the frames written stay whole and the run ends as a
// run that reached its last frame does.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void record_stop_signal(int signal) { stop_signal = signal; }

/// Installs the handlers for a run's lifetime and puts the previous ones back. Not under MPI (role.ranks > 1):
/// mpirun forwards a signal to every rank and ends them itself, and ranks would have to agree on the step.
class StopSignals {
 public:
  explicit StopSignals(bool install) : installed_(install) {
    stop_signal = 0;
    if (!installed_) return;
    struct sigaction action {};
    action.sa_handler = record_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopSignals() {
    if (!installed_) return;
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  [[nodiscard]] static int received() { return stop_signal; }

 private:
  bool installed_;
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// Above this c0*dt/h a failed check is most likely the time step: the README's stability table has the
// largest stable value measured per scene and rung (0.3 to 0.5 at h = 0.05; docs/physics.md's facts used for validation
// give ~0.25-0.3).
constexpr double kAcousticLimit = 0.3;

std::string program_name(const char* argv0) {
  const std::string path = argv0 ? argv0 : "sph";
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Shows "frame k/F" on stderr about twice a second.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), last_(WallClock::now()) {}
  void frame(int done, int total) {
    if (!enabled_ || (seconds_since(last_) < 0.5 && done != total)) return;
    last_ = WallClock::now();
    std::fprintf(stderr, "\rframe %d/%d", done, total);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  WallClock::time_point last_;
};

/// The command line that continues a stopped run: this one with --restart CHECKPOINT (in place of any --restart).
std::string resume_command(int argc, const char* const* argv, const std::string& checkpoint) {
  auto quoted = [](const std::string& arg) {
    if (!arg.empty() &&
        arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:@") ==
            std::string::npos)
      return arg;
    std::string out = "'";
    for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  std::string command;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--restart" && i + 1 < argc) {
      ++i;
      continue;
    }
    if (arg.rfind("--restart=", 0) == 0) continue;
    command += (i ? " " : "") + quoted(arg);
  }
  return command + " --restart " + quoted(checkpoint);
}

/// A restart goes on writing the outputs the checkpointed run wrote: refuses (std::runtime_error, one line) an output
/// that run did not write or a file that is not the one it wrote, changing neither.
void check_restart_outputs(const CheckpointInfo& saved, const Params& params, std::uint32_t n) {
  const std::string where = "--restart " + params.restart + ": ";
  if (params.write_output) {
    if (saved.output_bytes == 0)
      throw std::runtime_error(where +
                               "the checkpointed run wrote no frames (--no-output): restart it with --no-output");
    check_continuable(params.output, saved.output_bytes, sphview_header(n), "-o (output file)");
  }
  if (!params.observables.empty()) {
    if (saved.observables_bytes == 0)
      throw std::runtime_error(where + "the checkpointed run wrote no --observables: leave it out");
    check_continuable(params.observables, saved.observables_bytes, std::string(kObservablesHeader) + "\n",
                      "--observables");
  }
}

/// Where the ranks other than 0 send their messages.
std::ostream& null_stream() {
  static std::ostream discard(nullptr);
  return discard;
}

}  // namespace

std::string CheckFailure::describe() const {
  std::ostringstream out;
  out.precision(9);
  out << "state check failed at step " << step << " (t = " << time << "): particle " << particle << ", " << field
      << " = " << value << " (" << reason << ")";
  if (reason == "moved more than h in one step")
    out << ": |v| dt > h, |v| above " << allowance << " (a blow-up: the step is too large for this run)";
  if (reason == "outside the box")
    out << "; allowed [" << -allowance << ", " << 1 + allowance
        << "] (max(1e-4, h / 100) + (|vx| + |vy|) dt / 2: the walls' corner defect)";
  return out.str();
}

int threads_for(RungKind kind) { return kind == RungKind::serial ? 1 : omp_get_max_threads(); }

std::string to_json(const RunSummary& s, const Params& p) {
  std::ostringstream out;
  const double particle_steps = static_cast<double>(s.n) * static_cast<double>(s.steps - s.first_step);
  out << "{\"variant\":" << json_string(s.variant) << ",\"precision\":" << json_string(s.precision)
      << ",\"scene\":" << json_string(scene_name(p.scene)) << ",\"physics\":" << json_string(model_name(p.model))
      << ",\"n\":" << s.n << ",\"h\":" << json_number(p.h) << ",\"dt\":" << json_number(p.dt)
      << ",\"spacing_ratio\":" << json_number(p.spacing_ratio) << ",\"steps\":" << s.steps
      << ",\"frames\":" << s.frames_written << ",\"steps_per_frame\":" << p.steps_per_frame
      << ",\"threads\":" << s.threads << ",\"wall_s\":" << json_number(s.wall_s)
      << ",\"ns_per_particle_step\":" << json_number(particle_steps > 0 ? 1e9 * s.wall_s / particle_steps : 0)
      << ",\"particle_steps_per_s\":" << json_number(s.wall_s > 0 ? particle_steps / s.wall_s : 0)
      << ",\"mass\":" << json_number(s.mass) << ",\"output\":" << (p.write_output ? json_string(p.output) : "null")
      << ",\"phases_s\":{";
  for (std::size_t i = 0; i < static_cast<std::size_t>(Phase::count); ++i) {
    out << (i ? "," : "") << json_string(kPhaseNames[i]) << ":" << json_number(s.phases.seconds[i]);
  }
  out << "},\"check\":" << json_string(s.failure ? "failed" : "ok");
  if (!p.restart.empty())
    out << ",\"restarted_at_step\":" << s.first_step << ",\"restart_s\":" << json_number(s.restart_s);
  if (!p.checkpoint.empty())
    out << ",\"checkpoints\":" << s.checkpoints_written << ",\"checkpoint_s\":" << json_number(s.checkpoint_s)
        << ",\"checkpoint_bytes\":" << s.checkpoint_bytes;
  if (!s.counters.empty()) {
    out << ",\"counters\":{";
    bool first = true;
    for (const auto& [name, value] : s.counters)
      out << (first ? "" : ",") << json_string(name) << ":" << json_number(value), first = false;
    out << "}";
  }
  if (s.failure) {
    out << ",\"failure\":{\"step\":" << s.failure->step << ",\"time\":" << json_number(s.failure->time)
        << ",\"particle\":" << s.failure->particle << ",\"field\":" << json_string(s.failure->field)
        << ",\"value\":" << json_number(s.failure->value) << ",\"reason\":" << json_string(s.failure->reason) << "}";
  }
  out << "}";
  return out.str();
}

template <class Real>
RunSummary run_simulation(const Params& params, const RungInfo& info, RungFactory<Real> make, const RunRole& role) {
  RunSummary summary;
  summary.variant = info.ident;
  summary.precision = sizeof(Real) == sizeof(float) ? "float" : "double";
  summary.threads = threads_for(info.kind);

  // Everything that can refuse the run happens before any work: the rung's own size limit (it knows n
  // once the particles are placed), then the output file; only then the O(n) mass normalisation.
  const Model model = gate_model(info.gate);
  if (params.model != model)
    throw BadInput(std::string("--physics ") + model_name(params.model) + ": rung " + info.ident + " runs the " +
                   model_name(model) + " model" +
                   (model == Model::starter ? "; the wcsph model runs in sph-wcsph and sph-wcsph-f64"
                                            : "; the starter's runs in every other rung (sph-naive, ...)"));
  const bool wcsph = model == Model::wcsph;
  // A restart reads and verifies its checkpoint first: a bad one refuses the run before anything is placed or opened.
  std::optional<Checkpoint> restart;
  const auto read_start = WallClock::now();
  if (!params.restart.empty()) restart = read_checkpoint(params.restart);
  summary.restart_s = seconds_since(read_start);
  ParticleState<Real> state =
      wcsph ? wcsph_initial_state<Real>(params) : place_particles<Real>(params.scene, params.h, params.spacing_ratio);
  std::unique_ptr<Simulation<Real>> sim = make(RungConfig{params, state.n});
  CheckpointInfo here{info.ident, summary.precision, build_identity(), checkpoint_parameters(params), state.n};
  if (restart) check_continues(restart->info, here, params, params.restart);
  // Every output path is checked before any of them is created: a run refused for one leaves no other behind.
  if (!params.observables.empty()) check_creatable(params.observables, "--observables");
  if (!params.final_state.empty()) check_creatable(params.final_state, "--final-state");
  if (params.write_output) check_creatable(params.output, "-o (output file)");
  // The sidecar goes beside a file, not beside a device or a pipe (-o /dev/full, -o /dev/stdout): none is written then.
  std::error_code no_file;
  const bool sidecar = params.write_output && (!std::filesystem::exists(params.output, no_file) ||
                                               std::filesystem::is_regular_file(params.output, no_file));
  if (sidecar) check_creatable(sidecar_path(params.output), "-o's sidecar");
  if (!params.checkpoint.empty()) check_creatable(params.checkpoint, "--checkpoint");
  std::unique_ptr<ObservablesWriter> observables;
  std::unique_ptr<SphViewWriter> writer;
  std::string open_error;
  const auto n32 = static_cast<std::uint32_t>(state.n);
  if (role.writes) try {
      if (restart) check_restart_outputs(restart->info, params, n32);  // both, before either is cut back
      if (!params.observables.empty())
        observables = restart ? std::make_unique<ObservablesWriter>(params.observables, restart->info.observables_bytes)
                              : std::make_unique<ObservablesWriter>(params.observables);
      if (params.write_output)
        writer = restart ? std::make_unique<SphViewWriter>(params.output, n32, restart->info.frames)
                         : std::make_unique<SphViewWriter>(params.output);
    } catch (const OutputWriteError&) {
      throw;  // opened, but the disk is full: exit 4 (under MPI, rank 0's alone: every rank is ended)
    } catch (const std::runtime_error& e) {
      open_error = e.what();
    }
  if (role.all_ok && !role.all_ok(open_error.empty()) && open_error.empty())
    throw BadInput("rank 0 could not open the output files");  // agreed by every rank: each exits 2
  if (!open_error.empty()) throw BadInput(open_error);
  if (!wcsph) {  // the wcsph state is whole as placed (mass, hydrostatic density, perturbation)
    normalise_mass(state, params);
    perturb_positions(state, params.h, params.perturb, params.seed, params.spacing_ratio);
  }
  summary.n = state.n;
  summary.mass = static_cast<double>(state.mass);
  if (restart) {
    const auto resume_start = WallClock::now();
    SnapshotReader snapshot(restart->snapshot);
    try {
      sim->resume(snapshot);  // in place of load: the rung as it stood at the checkpoint
      snapshot.finish();
    } catch (const SnapshotError& e) {
      throw BadInput("--restart " + params.restart + ": rung " + info.ident + " cannot read its snapshot (" + e.what() +
                     ")");
    }
    summary.restart_s += seconds_since(resume_start);
    summary.steps = summary.first_step = restart->info.steps;
    summary.frames_written = restart->info.frames;
  } else {
    sim->load(state);
  }

  const double dt = params.dt;  // the starter passes the float dt to the integrator as a double
  const bool tty = isatty(STDERR_FILENO) != 0;
  Progress progress(role.writes && (params.progress || (tty && !params.json)));
  std::vector<float> frame;
  PhaseTimes& times = summary.phases;

  const auto start = WallClock::now();  // mass normalisation excluded, output included (docs/physics.md, the run)
  ParticleState<Real> observed;         // only with --observables / --final-state: a copy, with its own densities
  auto observe_frame = [&](bool last) {
    if (params.observables.empty() && !(last && !params.final_state.empty())) return;
    sim->store(observed);  // every process: collective for the MPI rung, whose rank 0 receives the whole state
    if (!role.writes) return;
    frame_densities(observed, params);
    if (observables)
      observables->write(summary.frames_written, static_cast<double>(summary.steps) * dt, observed.n,
                         observe(observed, params));
    if (last && !params.final_state.empty()) write_state_csv(params.final_state, observed, params);
  };
  auto write_frame = [&](bool last) {
    const auto t0 = WallClock::now();
    if (params.write_output) {
      sim->positions(frame);  // every process (collective for the MPI rung); the writer's writes it
      if (writer) writer->write_frame(frame);
    }
    observe_frame(last);
    ++summary.frames_written;
    times[Phase::output] += seconds_since(t0);
  };
  // Where the run stands after a step, for a restart; charged to the output phase.
  SnapshotWriter snapshot;  // one buffer for every checkpoint of the run
  auto write_checkpoint_now = [&] {
    const auto t0 = WallClock::now();
    snapshot.clear();
    sim->save(snapshot);  // every process (collective for the MPI rung); rank 0 writes it
    if (role.writes) {
      CheckpointInfo now = here;
      now.steps = summary.steps;
      now.frames = summary.frames_written;
      now.output_bytes = writer ? writer->whole_bytes() : 0;
      now.observables_bytes = observables ? observables->whole_bytes() : 0;
      write_checkpoint(params.checkpoint, now, snapshot.bytes());
      summary.checkpoint_bytes = std::filesystem::file_size(params.checkpoint);
    }
    ++summary.checkpoints_written;
    const double seconds = seconds_since(t0);
    summary.checkpoint_s += seconds;
    times[Phase::output] += seconds;
  };
  StopSignals signals(role.ranks == 1);
  auto one_step = [&] {
    auto failure = timed_step(*sim, summary.steps == 0, dt, times);
    ++summary.steps;
    if (failure) {
      failure->step = summary.steps;
      failure->time = static_cast<double>(summary.steps) * dt;
      summary.failure = std::move(failure);
    }
    return !summary.failure;
  };

  // Frame 0 is the initial state; frame f follows step 1 + f x steps_per_frame (the starter's start step, then
  // steps_per_frame steps a frame). A restart begins after the checkpoint's step, its frames already written.
  const long long total = params.total_steps();
  if (writer && sidecar)  // before frame 0: a killed run's frames are read with their h, dt and scene
    write_sidecar(params.output,
                  RunSidecar{"", info.ident, summary.precision, model_name(params.model), scene_name(params.scene),
                             build_commit(), params.h, params.spacing_ratio, params.dt, params.steps_per_frame,
                             params.frames, static_cast<long long>(state.n)});
  if (!restart) {
    if (writer) writer->write_header(n32);
    write_frame(params.frames == 1);
  }
  while (summary.steps < total && one_step()) {
    if (summary.steps > 1 && (summary.steps - 1) % params.steps_per_frame == 0) {
      write_frame(summary.frames_written + 1 == params.frames);
      progress.frame(summary.frames_written, params.frames);
    }
    const bool due = params.checkpoint_every > 0 && summary.steps % params.checkpoint_every == 0;
    summary.stop_signal = StopSignals::received();
    if (!params.checkpoint.empty() && (due || summary.stop_signal != 0)) write_checkpoint_now();
    if (summary.stop_signal != 0) break;
  }
  summary.wall_s = seconds_since(start);
  if (summary.failure && !params.final_state.empty()) {  // the state the check refused, to see what went wrong
    sim->store(observed);
    if (role.writes) {
      frame_densities(observed, params);
      write_state_csv(params.final_state, observed, params);
    }
  }
  if (params.json) summary.counters = sim->counters();  // only --json prints them (NoState counts pairs for it)
  if (writer) writer->close();  // every frame was flushed as written; a failed run keeps them whole
  return summary;
}

template <class Real>
int run_driver(int argc, const char* const* argv, const RungInfo& info, RungFactory<Real> make, const RunRole& role) {
  const std::string program = program_name(argc > 0 ? argv[0] : nullptr);
  // Under MPI every rank parses and decides the same; only rank 0 says so.
  std::ostream& out = role.writes ? std::cout : null_stream();
  std::ostream& err = role.writes ? std::cerr : null_stream();
  Params params;
  try {
    const CommandLine cl = parse_command_line(argc, argv, gate_model(info.gate));
    if (cl.request == Request::help) {
      out << usage(program, gate_model(info.gate)) << "\nThis rung: " << info.report_name << " (" << info.summary
          << ")\n";
      return kExitOk;
    }
    if (cl.request == Request::list) {
      out << format_catalogue();
      return kExitOk;
    }
    params = cl.params;
    if (params.threads > 0) omp_set_num_threads(params.threads);
  } catch (const BadInput& e) {
    err << program << ": error: " << e.what() << "\nRun '" << program << " --help' for the options.\n";
    return kExitBadInput;
  }

  // A failure that may be this process's alone: under MPI every rank is ended (role.abort_all), else said here.
  auto local_failure = [&](const std::string& cause, int status) {
    if (role.abort_all) role.abort_all(status, cause);
    err << program << ": error: " << cause << "\n";
    return status;
  };
  RunSummary summary;
  try {
    summary = run_simulation<Real>(params, info, make, role);
  } catch (const BadInput& e) {
    err << program << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputWriteError& e) {
    return local_failure(e.what() + std::string("; exit ") + std::to_string(kExitOutputFailed), kExitOutputFailed);
  } catch (const std::runtime_error& e) {
    return local_failure(e.what(), kExitBadInput);
  } catch (const std::bad_alloc&) {
    return local_failure("out of memory for " + params.scene_description() + "; use a larger -s (fewer particles)",
                         kExitBadInput);
  }

  if (summary.stop_signal != 0) {
    err << program << ": stopped by " << (summary.stop_signal == SIGINT ? "SIGINT" : "SIGTERM") << " at step "
        << summary.steps << " of " << params.total_steps() << " (t = " << static_cast<double>(summary.steps) * params.dt
        << " s); " << summary.frames_written << " whole frames"
        << (params.write_output ? " in " + params.output : std::string())
        << (params.checkpoint.empty() ? std::string()
                                      : "; checkpoint " + params.checkpoint +
                                            "; resume with: " + resume_command(argc, argv, params.checkpoint))
        << "; exit " << 128 + summary.stop_signal << "\n";
    return 128 + summary.stop_signal;
  }
  if (summary.failure) {
    err << program << ": " << summary.failure->describe() << "\n";
    if (params.model == Model::starter && params.acoustic_number() > kAcousticLimit)
      err << program << ": the time step is beyond the acoustic stability limit: c0*dt/h = " << params.acoustic_number()
          << " with c0 = sqrt(k) (stable runs stay below about " << kAcousticLimit << ", README 'Stability'); try -t "
          << kAcousticLimit * 0.8 * params.h / std::sqrt(params.k) << "\n";
    if (params.model == Model::wcsph)
      err << program << ": this run's c0 dt / h is " << params.acoustic_number()
          << " (c0 = " << wcsph_sound_speed(params) << " m/s); the default -t is at " << kWcsphDefaultCourant
          << ", and docs/wcsph.md's stability table has the largest stable value per scene\n";
    err << program << ": " << summary.frames_written << " whole frames were written"
        << (params.write_output ? " to " + params.output : std::string()) << " before it; exit " << kExitCheckFailed
        << "\n";
  }
  if (!params.json) {
    const long long steps_run = summary.steps - summary.first_step;
    const double particle_steps = static_cast<double>(summary.n) * static_cast<double>(steps_run);
    const std::string from =
        summary.first_step > 0 ? " (from step " + std::to_string(summary.first_step) + ")" : std::string();
    char line[320];
    std::snprintf(line, sizeof line,
                  "Ran in %g seconds\n%s (%s): n = %zu, %lld steps%s, %d thread(s)%s, %.3g ns per particle-step\n",
                  summary.wall_s, info.report_name.c_str(), summary.precision.c_str(), summary.n, steps_run,
                  from.c_str(), summary.threads,
                  role.ranks > 1 ? (" x " + std::to_string(role.ranks) + " ranks").c_str() : "",
                  1e9 * summary.wall_s / particle_steps);
    out << line;
  } else {
    out << to_json(summary, params) << std::endl;
  }
  return summary.failure ? kExitCheckFailed : kExitOk;
}

template RunSummary run_simulation<float>(const Params&, const RungInfo&, RungFactory<float>, const RunRole&);
template RunSummary run_simulation<double>(const Params&, const RungInfo&, RungFactory<double>, const RunRole&);
template int run_driver<float>(int, const char* const*, const RungInfo&, RungFactory<float>, const RunRole&);
template int run_driver<double>(int, const char* const*, const RungInfo&, RungFactory<double>, const RunRole&);

}  // namespace sph
