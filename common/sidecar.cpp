#include "sidecar.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

#include "commit.hpp"
#include "json.hpp"
#include "sphview.hpp"

namespace sph {

namespace {

constexpr const char* kFormat = "sph-run 1";

// A value of the flat object: a string, or a number (null reads as NaN).
struct Value {
  bool is_string = false;
  std::string text;
  double number = NAN;
};

// Just enough JSON for a flat object of strings, numbers, booleans and nulls (what sidecar_json writes, in any
// spacing and key order); anything else is refused.
class FlatObject {
 public:
  FlatObject(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::map<std::string, Value> parse() {
    std::map<std::string, Value> values;
    expect('{');
    if (peek() == '}') return ++at_, values;
    for (;;) {
      const std::string key = string();
      expect(':');
      values[key] = value();
      const char c = next();
      if (c == '}') break;
      if (c != ',') fail("',' or '}'");
    }
    skip();
    if (at_ != s_.size()) fail("the end after the object");
    return values;
  }

 private:
  [[noreturn]] void fail(const std::string& wanted) const {
    throw std::runtime_error(path_ + ": not a run sidecar (JSON): expected " + wanted + " at byte " +
                             std::to_string(at_));
  }
  void skip() {
    while (at_ < s_.size() && std::strchr(" \t\r\n", s_[at_])) ++at_;
  }
  char peek() {
    skip();
    return at_ < s_.size() ? s_[at_] : '\0';
  }
  char next() {
    const char c = peek();
    if (at_ < s_.size()) ++at_;
    return c;
  }
  void expect(char c) {
    if (next() != c) fail(std::string("'") + c + "'");
  }
  std::string string() {
    expect('"');
    std::string out;
    while (at_ < s_.size() && s_[at_] != '"') {
      char c = s_[at_++];
      if (c == '\\') {
        if (at_ >= s_.size()) fail("an escape");
        c = s_[at_++];
        if (c == 'u') {
          if (at_ + 4 > s_.size()) fail("four hex digits");
          c = static_cast<char>(std::strtol(s_.substr(at_, 4).c_str(), nullptr, 16));
          at_ += 4;
        } else if (c == 'n') {
          c = '\n';
        } else if (c == 't') {
          c = '\t';
        }
      }
      out += c;
    }
    if (at_ >= s_.size()) fail("a closing '\"'");
    ++at_;
    return out;
  }
  Value value() {
    Value v;
    const char c = peek();
    if (c == '"') {
      v.is_string = true;
      v.text = string();
      return v;
    }
    for (const char* word : {"null", "true", "false"})
      if (s_.compare(at_, std::strlen(word), word) == 0) {
        at_ += std::strlen(word);
        v.number = std::strcmp(word, "true") == 0 ? 1 : std::strcmp(word, "false") == 0 ? 0 : NAN;
        return v;
      }
    const char* begin = s_.c_str() + at_;
    char* end = nullptr;
    v.number = std::strtod(begin, &end);
    if (end == begin) fail("a value");
    at_ += static_cast<std::size_t>(end - begin);
    return v;
  }

  const std::string& s_;
  std::string path_;
  std::size_t at_ = 0;
};

}  // namespace

const char* build_commit() { return SPH_COMMIT; }

std::string sidecar_json(const RunSidecar& r) {
  std::ostringstream out;
  out << "{\"format\": " << json_string(kFormat) << ", \"rung\": " << json_string(r.rung)
      << ", \"precision\": " << json_string(r.precision) << ", \"physics\": " << json_string(r.physics)
      << ", \"scene\": " << json_string(r.scene) << ", \"h\": " << shortest_text(static_cast<float>(r.h))
      << ", \"spacing_ratio\": " << shortest_text(r.spacing_ratio)
      << ", \"dt\": " << shortest_text(static_cast<float>(r.dt)) << ", \"steps_per_frame\": " << r.steps_per_frame
      << ", \"frames\": " << r.frames << ", \"n\": " << r.n << ", \"commit\": " << json_string(r.commit) << "}\n";
  return out.str();
}

void write_sidecar(const std::string& output, const RunSidecar& run) {
  const std::string path = sidecar_path(output), temporary = path + ".partial";
  const std::string text = sidecar_json(run);
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  const bool written = file && std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int error = errno;
  if (file && std::fclose(file) == 0 && written && std::rename(temporary.c_str(), path.c_str()) == 0) return;
  std::remove(temporary.c_str());
  throw OutputWriteError("cannot write the run's sidecar '" + path + "': " + std::strerror(errno ? errno : error));
}

std::optional<RunSidecar> read_sidecar(const std::string& output) {
  const std::string path = sidecar_path(output);
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(path, ignored)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the run's sidecar: " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::map<std::string, Value> values = FlatObject(text, path).parse();
  auto text_of = [&](const char* key) {
    const auto found = values.find(key);
    return found != values.end() && found->second.is_string ? found->second.text : std::string();
  };
  auto number_of = [&](const char* key) {
    const auto found = values.find(key);
    if (found == values.end() || found->second.is_string || !std::isfinite(found->second.number))
      throw std::runtime_error(path + ": the run's sidecar has no number \"" + key + "\"");
    return found->second.number;
  };
  if (text_of("format") != kFormat)
    throw std::runtime_error(path + ": not a run sidecar (its \"format\" is not \"" + kFormat + "\")");
  RunSidecar r;
  r.path = path;
  r.rung = text_of("rung");
  r.precision = text_of("precision");
  r.physics = text_of("physics");
  r.scene = text_of("scene");
  r.commit = text_of("commit");
  r.h = number_of("h");
  r.spacing_ratio = number_of("spacing_ratio");
  r.dt = number_of("dt");
  r.steps_per_frame = static_cast<long long>(number_of("steps_per_frame"));
  r.frames = static_cast<long long>(number_of("frames"));
  r.n = static_cast<long long>(number_of("n"));
  if (!(r.h > 0 && r.h <= 1 && r.dt > 0 && r.steps_per_frame >= 1 && r.spacing_ratio >= 1 && r.n >= 0))
    throw std::runtime_error(path +
                             ": the run's sidecar holds an h, dt, steps_per_frame or spacing_ratio out of range");
  return r;
}

}  // namespace sph
