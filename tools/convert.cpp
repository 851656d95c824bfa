// sph-convert: an SPHView01 run as VTK XML files for ParaView, one PolyData file (.vtp) per frame and a
// collection (.pvd) that opens them as one time series. The frames stream through a window of three (the
// one written and its two neighbours, for the velocity estimate), so a run of any length converts in the
// memory of three frames. Everything that can be refused (the options, the run, the output directory, the
// final-state file) is checked before anything is written: exit status 2, as the simulator and
// sph-compare do for bad input.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/params.hpp"
#include "common/sphview.hpp"
#include "tools/lib/run_parameters.hpp"

namespace {

constexpr const char* kProgram = "sph-convert";

std::string usage() {
  return R"(Usage: sph-convert RUN.out --vtk DIR [options]

Converts an SPHView01 run (written by any sph-<rung> with -o) into VTK XML files for ParaView:
  DIR/frame_NNNNN.vtp  one PolyData file per frame written (NNNNN: the frame number in the run), with the
                       particles as points (z = 0) and vertex cells, so that ParaView draws each one, and
                       the point data "velocity" (3 components, z = 0) and "speed" (|velocity|)
  DIR/RUN.pvd          a collection of those files with each frame's time, frame x dt x steps-per-frame:
                       open this one in ParaView to play the run
DIR is created if it does not exist.

The velocity is an estimate from the frames, not the simulator's velocity: positions differenced
between neighbouring frames of the run, central differences (x[f+1] - x[f-1]) / (2 T) inside and
one-sided differences at the first and the last frame, with T = dt x steps-per-frame the time between
frames. It is as good as the frames are dense (a particle that bounces between two frames shows the
mean of the two velocities); a run of one frame has no estimate and is written with velocity 0. (The
simulator writes frame 1 after one start step more than T, so the estimate at frame 0 is high by a
factor of 1 + 1 / steps-per-frame.) For the exact velocity of the last frame, give --final-state.

Options:
  --vtk DIR                 the output directory (required)
  --dt T                    the run's time step, the simulator's -t (default: RUN.out.json's, the run's
                            sidecar, else 1e-4; T > 0)
  --steps-per-frame N       the run's steps between frames, the simulator's -f (default: the sidecar's,
                            else 100; N >= 1). A flag that disagrees with the sidecar wins, with a
                            one-line warning; so does no sidecar with n not the default dam's.
  --every K                 write every K-th frame: 0, K, 2K, ... and always the last one (default 1;
                            K >= 1); the velocity still comes from the run's own neighbouring frames
  --final-state FILE        the CSV the simulator wrote with --final-state FILE (id,x,y,vx,vy,rho,p, one
                            row per particle): its exact velocity and density are added to the last
                            frame as "velocity_exact" and "density" (its row count must be the run's n)
  --strict                  refuse a run that ends in a partial frame (by default its whole frames are
                            converted, with a one-line warning: what a run killed while writing leaves)
  -h, --help                print this text and exit

Exit status: 0 when converted; 2 for bad input (a missing option or value, an unknown option, a bad
number, a missing, unreadable or damaged SPHView01 file (a partial last frame only under --strict, or with
--final-state, whose state is the run's end and not its last whole frame), a DIR that is not a directory, a final-state
file that is malformed or has another particle count), before anything is written; 1 when writing fails.
)";
}

struct Options {
  std::string run;
  std::string vtk_dir;
  sph::GivenRunParameters given;  // --dt, --steps-per-frame as given: they win over the run's sidecar
  double dt = 1e-4;               // as resolved (tools/lib/run_parameters.hpp)
  long long steps_per_frame = 100;
  long long every = 1;
  std::optional<std::string> final_state;
  bool strict = false;
  bool help = false;
};

long long parse_count(const std::string& flag, const std::string& text, const std::string& what) {
  const long long value = sph::parse_integer(flag, text);
  if (value < 1 || value > 2147483647) sph::refuse(flag, text, what + ", an integer >= 1 below 2^31");
  return value;
}

Options parse_options(int argc, char** argv) {
  Options options;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    // --name=value is the same as --name value.
    std::string flag = arg;
    std::optional<std::string> attached;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      flag = arg.substr(0, eq);
      attached = arg.substr(eq + 1);
    }
    auto value = [&]() -> std::string {
      if (attached) return *attached;
      if (i + 1 >= argc) throw sph::BadInput(flag + " needs a value");
      return argv[++i];
    };
    auto path = [&]() {
      const std::string v = value();
      if (v.empty()) sph::refuse(flag, v, "a path");
      return v;
    };

    if (flag == "-h" || flag == "--help") {
      if (attached) throw sph::BadInput(flag + " takes no value, got '" + *attached + "'");
      options.help = true;
    } else if (flag == "--vtk") {
      options.vtk_dir = path();
    } else if (flag == "--dt") {
      const std::string v = value();
      options.given.dt = sph::parse_real(flag, v);
      if (!(*options.given.dt > 0)) sph::refuse(flag, v, "a time step > 0 (seconds)");
    } else if (flag == "--steps-per-frame") {
      options.given.steps_per_frame = parse_count(flag, value(), "steps between frames");
    } else if (flag == "--every") {
      options.every = parse_count(flag, value(), "a frame stride");
    } else if (flag == "--final-state") {
      options.final_state = path();
    } else if (flag == "--strict") {
      if (attached) throw sph::BadInput(flag + " takes no value, got '" + *attached + "'");
      options.strict = true;
    } else {
      throw sph::BadInput("unknown option '" + arg + "'");
    }
  }
  if (options.help) return options;
  if (positional.size() != 1)
    throw sph::BadInput("expected one run file, RUN.out; got " + std::to_string(positional.size()));
  if (options.vtk_dir.empty()) throw sph::BadInput("--vtk DIR is required (the output directory)");
  options.run = positional[0];
  return options;
}

// ---- the final-state CSV -------------------------------------------------------------------------------

// The exact per-particle values of the run's last state, from the simulator's --final-state file.
struct FinalState {
  std::vector<float> velocity;  // 2n: vx0, vy0, vx1, ...
  std::vector<float> density;   // n
};

// One CSV line into its fields (the simulator writes no quotes and no spaces).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops a last, empty field
  return fields;
}

// Reads the file and checks it against the run: the columns it needs, a number in each, ids 0, 1, 2, ...
// in order (so that each row lands on its particle) and exactly n rows. Rows past n are counted for the
// message but not kept, so a hostile file costs no more memory than n particles.
FinalState read_final_state(const std::string& path, std::uint32_t n) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw sph::BadInput("--final-state " + path + " is a directory, not a CSV file");
  std::ifstream in(path);
  if (!in) throw sph::BadInput("--final-state " + path + ": cannot open: " + std::strerror(errno));
  std::string line;
  std::size_t line_number = 1;
  auto fail = [&](const std::string& what) {
    return sph::BadInput("--final-state " + path + " line " + std::to_string(line_number) + ": " + what);
  };
  if (!std::getline(in, line)) throw sph::BadInput("--final-state " + path + ": empty file (no header line)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> columns = csv_fields(line);
  auto column = [&](const char* name) {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    throw fail(std::string("the header has no '") + name + "' column (the simulator writes id,x,y,vx,vy,rho,p)");
  };
  const std::size_t id_at = column("id"), vx_at = column("vx"), vy_at = column("vy"), rho_at = column("rho");

  FinalState state;
  state.velocity.reserve(2 * std::size_t{n});
  state.density.reserve(n);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::size_t row = rows++;
    if (row >= n) continue;  // too many rows: counted for the message below, not parsed or kept
    const std::vector<std::string> fields = csv_fields(line);
    if (fields.size() != columns.size())
      throw fail(std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns.size()));
    auto number = [&](std::size_t at) {
      // strtod takes nan and inf too: a run that blew up writes them, and that is data.
      char* end = nullptr;
      const double value = std::strtod(fields[at].c_str(), &end);
      if (fields[at].empty() || *end != '\0')
        throw fail("field " + std::to_string(at + 1) + " (" + columns[at] + ") is '" + fields[at] + "', not a number");
      return value;
    };
    if (number(id_at) != static_cast<double>(row))
      throw fail("id " + fields[id_at] + " where particle " + std::to_string(row) + " was expected");
    state.velocity.push_back(static_cast<float>(number(vx_at)));
    state.velocity.push_back(static_cast<float>(number(vy_at)));
    state.density.push_back(static_cast<float>(number(rho_at)));
  }
  if (in.bad()) throw sph::BadInput("--final-state " + path + ": read error: " + std::strerror(errno));
  if (rows != n)
    throw sph::BadInput("--final-state " + path + " has " + std::to_string(rows) +
                        " particle rows but the run has n = " + std::to_string(n) + ": not this run's final state");
  return state;
}

// ---- VTK output ----------------------------------------------------------------------------------------

// A file written through a large buffer: the .vtp files are text of 10 to 20 bytes a number, and one
// fprintf per number would dominate the conversion.
class TextFile {
 public:
  explicit TextFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
    buffer_.reserve(kFlushBytes + 256);
  }
  ~TextFile() {
    if (file_) std::fclose(file_);
  }
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  TextFile& operator<<(const std::string& text) {
    buffer_ += text;
    flush_if_full();
    return *this;
  }
  // The shortest text that reads back as the same float: positions are written exactly.
  TextFile& number(float value) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    buffer_.append(text, result.ptr);
    buffer_ += ' ';
    flush_if_full();
    return *this;
  }
  void close() {
    write_buffer();
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (closed != 0) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
  void flush_if_full() {
    if (buffer_.size() >= kFlushBytes) write_buffer();
  }
  void write_buffer() {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    buffer_.clear();
  }
  std::string path_;
  std::FILE* file_;
  std::string buffer_;
};

// A DataArray of n three-component vectors from 2n planar ones (z = 0): ParaView's vectors and points
// are three-dimensional.
void write_planar_vectors(TextFile& out, const std::string& attributes, const std::vector<float>& xy) {
  out << "        <DataArray type=\"Float32\" " << attributes << " NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < xy.size() / 2; ++i) out.number(xy[2 * i]).number(xy[2 * i + 1]).number(0.0f);
  out << "\n        </DataArray>\n";
}

void write_scalars(TextFile& out, const std::string& name, const std::vector<float>& values) {
  out << "        <DataArray type=\"Float32\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const float v : values) out.number(v);
  out << "\n        </DataArray>\n";
}

void write_vtp(const std::string& path, const std::vector<float>& xy, const std::vector<float>& velocity,
               const FinalState* exact) {
  const std::size_t n = xy.size() / 2;
  std::vector<float> speed(n);
  for (std::size_t i = 0; i < n; ++i) speed[i] = std::hypot(velocity[2 * i], velocity[2 * i + 1]);

  TextFile out(path);
  const std::string count = std::to_string(n);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <PolyData>\n    <Piece NumberOfPoints=\"" << count << "\" NumberOfVerts=\"" << count
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <PointData Scalars=\"speed\" Vectors=\"velocity\">\n";
  write_planar_vectors(out, "Name=\"velocity\"", velocity);
  write_scalars(out, "speed", speed);
  if (exact) {
    write_planar_vectors(out, "Name=\"velocity_exact\"", exact->velocity);
    write_scalars(out, "density", exact->density);
  }
  out << "      </PointData>\n      <Points>\n";
  write_planar_vectors(out, "Name=\"position\"", xy);
  // One vertex cell per particle: without cells ParaView reads the points but draws nothing.
  out << "      </Points>\n      <Verts>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << std::to_string(i) << " ";
  out << "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= n; ++i) out << std::to_string(i) << " ";
  out << "\n        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  out.close();
}

std::string frame_file_name(std::size_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.vtp", frame);
  return name;
}

std::string format_time(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", seconds);
  return text;
}

// (later - earlier) / interval for every coordinate, in double: the float positions' difference is exact
// in double, and so is the division up to its own rounding.
void difference(const std::vector<float>& earlier, const std::vector<float>& later, double interval,
                std::vector<float>& velocity) {
  velocity.resize(earlier.size());
  for (std::size_t i = 0; i < earlier.size(); ++i)
    velocity[i] = static_cast<float>((double{later[i]} - double{earlier[i]}) / interval);
}

// Called once every refusal has been made: creates DIR and writes the frames, then the collection.
int convert(const Options& options, sph::SphViewReader& run, const FinalState* exact) {
  const std::filesystem::path dir(options.vtk_dir);
  std::filesystem::create_directories(dir);
  const double frame_interval = options.dt * static_cast<double>(options.steps_per_frame);
  const std::size_t frames = run.frames();
  const auto every = static_cast<std::size_t>(options.every);

  // The window: the frame being written and its two neighbours, swapped along as the run streams.
  std::vector<float> previous, current, next, velocity;
  run.next_frame(current);
  if (frames > 1) run.next_frame(next);
  std::vector<std::size_t> written;
  for (std::size_t f = 0; f < frames; ++f) {
    const bool last = f + 1 == frames;
    if (f % every == 0 || last) {
      if (frames == 1)
        velocity.assign(current.size(), 0.0f);  // no neighbour: no estimate
      else if (f == 0)
        difference(current, next, frame_interval, velocity);
      else if (last)
        difference(previous, current, frame_interval, velocity);
      else
        difference(previous, next, 2 * frame_interval, velocity);
      write_vtp((dir / frame_file_name(f)).string(), current, velocity, last ? exact : nullptr);
      written.push_back(f);
    }
    previous.swap(current);
    current.swap(next);
    if (f + 2 < frames) run.next_frame(next);
  }

  std::string stem = std::filesystem::path(options.run).stem().string();
  if (stem.empty()) stem = "run";
  TextFile pvd((dir / (stem + ".pvd")).string());
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const std::size_t f : written)
    pvd << "    <DataSet timestep=\"" << format_time(static_cast<double>(f) * frame_interval)
        << "\" group=\"\" part=\"0\" file=\"" << frame_file_name(f) << "\"/>\n";
  pvd << "  </Collection>\n</VTKFile>\n";
  pvd.close();
  return 0;
}

int run(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const sph::BadInput& e) {
    std::cerr << kProgram << ": error: " << e.what() << " (" << kProgram << " --help lists the options)\n";
    return 2;
  }
  if (options.help) {
    std::cout << usage();
    return 0;
  }

  try {
    sph::SphViewReader reader(options.run, options.strict ? sph::PartialFrame::refuse : sph::PartialFrame::drop);
    if (!reader.partial_frame_note().empty()) {
      if (options.final_state)
        throw sph::BadInput(reader.partial_frame_note() + ", and --final-state " + *options.final_state +
                            " is the state at the run's end, not at its last whole frame: drop --final-state");
      std::cerr << kProgram << ": warning: " << reader.partial_frame_note() << "\n";
    }
    // dt and steps per frame: the flags, else the run's sidecar, else the defaults.
    std::vector<std::string> warnings;
    try {
      const sph::RunParameters resolved =
          sph::resolve_run_parameters({options.run}, reader.n(), options.given, warnings);
      options.dt = resolved.dt;
      options.steps_per_frame = resolved.steps_per_frame;
    } catch (const std::runtime_error& e) {  // a sidecar that is not one
      throw sph::BadInput(e.what());
    }
    if (reader.frames() == 0)
      throw sph::BadInput(options.run + " has no frame to convert (n = " + std::to_string(reader.n()) +
                          ", the header and nothing after it)");
    std::error_code error;
    if (std::filesystem::exists(options.vtk_dir, error) && !std::filesystem::is_directory(options.vtk_dir, error))
      throw sph::BadInput("--vtk " + options.vtk_dir + " exists and is not a directory");
    std::optional<FinalState> exact;
    if (options.final_state) exact = read_final_state(*options.final_state, reader.n());
    for (const std::string& line : warnings)  // once every refusal is made: a refusal stays one line
      std::cerr << kProgram << ": warning: " << line << "\n";
    return convert(options, reader, exact ? &*exact : nullptr);
  } catch (const sph::SphViewError& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 2;
  } catch (const sph::BadInput& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // create_directories: a parent that is a file, no permission. The message names the path.
    std::cerr << kProgram << ": error: --vtk " << options.vtk_dir << ": " << e.code().message() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << kProgram << ": error: out of memory converting " << options.run << "\n";
    return 1;
  } catch (const std::exception& e) {  // a write that failed (disk full, a file that cannot be created)
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (...) {
    std::cerr << kProgram << ": error: an unexpected exception\n";
    return 1;
  }
}
