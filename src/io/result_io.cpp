#include "mawpf/io/result_io.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "mawpf/io/text.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf {

namespace {

// "(x,y,θ,v)," per state, appended in place.
void append_config(std::string& out, const Config& config, const Grid& grid, int trot) {
  for (const auto& s : config) {
    append_state(out, s, grid, trot);
    out += ',';
  }
}

std::string format_config(const Config& config, const Grid& grid, int trot) {
  std::string out;
  append_config(out, config, grid, trot);
  return out;
}

}  // namespace

std::string format_milliseconds(double ms) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", ms);
  return buffer;
}

std::string format_result(const ResultFile& r, const Grid& grid,
                          const std::vector<std::pair<std::string, std::string>>& extra) {
  const int trot = r.params.trot;
  std::string out;
  out += "agents=" + std::to_string(r.agents) + "\n";
  out += "map_file=" + r.map_file + "\n";
  out += "solver=" + r.solver + "\n";
  out += "solved=" + std::string(r.solved ? "1" : "0") + "\n";
  if (r.lifelong) {
    out += "lifelong=1\n";
  } else {
    out += "soc=" + std::to_string(r.soc) + "\n";
    out += "soc_lb=" + std::to_string(r.soc_lb) + "\n";
    out += "makespan=" + std::to_string(r.makespan) + "\n";
  }
  out += "comp_time=" + format_milliseconds(r.comp_time_ms) + "\n";
  out += "vmax=" + std::to_string(r.params.vmax) + "\n";
  out += "trot=" + std::to_string(trot) + "\n";
  out += "follower=" + to_string(r.params.follower) + "\n";
  for (const auto& [key, value] : extra) out += key + "=" + value + "\n";
  out += "starts=" + format_config(r.starts, grid, trot) + "\n";
  if (!r.lifelong) out += "goals=" + format_config(r.goals, grid, trot) + "\n";
  out += "solution=\n";
  constexpr std::size_t kBytesPerState = 16;  // "(123,45,270,1)," and a little
  const auto agents = static_cast<std::size_t>(std::max(r.agents, 0));
  out.reserve(out.size() + r.plan.size() * (agents * kBytesPerState + 8));
  for (std::size_t t = 0; t < r.plan.size(); ++t) {
    out += std::to_string(t);
    out += ':';
    append_config(out, r.plan[t], grid, trot);
    out += '\n';
  }
  return out;
}

namespace {

class StateListParser {
 public:
  StateListParser(const std::string& text, const std::string& file, int line, const Grid& grid,
                  int trot)
      : text_(text), file_(file), line_(line), grid_(grid), trot_(trot) {}

  Config parse() {
    Config config;
    while (pos_ < text_.size()) {
      config.push_back(parse_state());
      if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
    }
    return config;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_, line_, what + " at column " + std::to_string(pos_ + 1));
  }
  void expect(char c) {
    if (pos_ >= text_.size() || text_[pos_] != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string field() {
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != ')') ++pos_;
    return text_.substr(begin, pos_ - begin);
  }
  int int_field(const char* what) {
    const auto v = parse_int(field());
    if (!v) fail(std::string("bad ") + what);
    return *v;
  }
  AgentState parse_state() {
    expect('(');
    const int x = int_field("x");
    expect(',');
    const int y = int_field("y");
    expect(',');
    const auto degrees = parse_double(field());
    if (!degrees) fail("bad heading");
    expect(',');
    const int v = int_field("speed");
    expect(')');
    // Off-map cells, unknown headings and large speeds are kept as out-of-model
    // values so that the validator reports them as violations of the plan.
    AgentState s;
    s.cell = grid_.inside(x, y) ? grid_.cell(x, y) : -1;
    const int h = heading_from_degrees(*degrees, trot_);
    s.heading = static_cast<std::uint8_t>(h < 0 ? 0xFF : h);
    s.speed = static_cast<std::uint8_t>(v < 0 || v > 0xFE ? 0xFF : v);
    return s;
  }

  const std::string& text_;
  const std::string& file_;
  int line_;
  const Grid& grid_;
  int trot_;
  std::size_t pos_ = 0;
};

const std::string& required(const ResultFile& r, const std::string& key, const std::string& file,
                            int last_line) {
  const auto it = r.keys.find(key);
  if (it == r.keys.end()) throw InputError(file, last_line, "missing required key '" + key + "'");
  return it->second;
}

long long required_int(const ResultFile& r, const std::string& key, const std::string& file,
                       int last_line, long long lo, long long hi) {
  const std::string& text = required(r, key, file, last_line);
  // Decimal digits only: "10.0", "0xA" and "9e28" are not integers here (and
  // no out-of-range double is ever cast).
  const auto v = parse_int64(text);
  if (!v || *v < lo || *v > hi) {
    throw InputError(file, r.key_lines.at(key),
                     "'" + key + "' must be an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got " + quote(text));
  }
  return *v;
}

void read_header(ResultFile& r, const std::string& file, int last_line) {
  r.agents = static_cast<int>(required_int(r, "agents", file, last_line, 0, 1 << 24));
  r.map_file = required(r, "map_file", file, last_line);
  r.solver = required(r, "solver", file, last_line);
  r.solved = required_int(r, "solved", file, last_line, 0, 1) == 1;
  r.lifelong = r.keys.count("lifelong") && required_int(r, "lifelong", file, last_line, 0, 1) == 1;
  if (!r.lifelong) {
    r.soc = required_int(r, "soc", file, last_line, -1, 1LL << 40);
    r.soc_lb = required_int(r, "soc_lb", file, last_line, -1, 1LL << 40);
    r.makespan = required_int(r, "makespan", file, last_line, -1, 1LL << 40);
  }
  const auto ms = parse_double(required(r, "comp_time", file, last_line));
  if (!ms || *ms < 0)
    throw InputError(file, r.key_lines.at("comp_time"), "'comp_time' is not a number >= 0");
  r.comp_time_ms = *ms;
  r.params.vmax =
      static_cast<int>(required_int(r, "vmax", file, last_line, 1, ModelParams::kMaxVmax));
  r.params.trot =
      static_cast<int>(required_int(r, "trot", file, last_line, 1, ModelParams::kMaxTrot));
  const std::string& follower = required(r, "follower", file, last_line);
  if (follower != "forbid" && follower != "allow") {
    throw InputError(file, r.key_lines.at("follower"), "'follower' must be forbid or allow");
  }
  r.params.follower = follower == "forbid" ? FollowerMode::kForbid : FollowerMode::kAllow;
}

}  // namespace

ResultFile parse_result(const std::string& text, const std::string& file, const Grid& grid) {
  ResultFile r;
  const auto lines = split_lines(text);
  std::size_t row = 0;
  for (; row < lines.size(); ++row) {
    const int line_no = static_cast<int>(row) + 1;
    const std::string& line = lines[row];
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(file, line_no, "expected key=value");
    const std::string key = line.substr(0, eq);
    if (r.keys.count(key)) throw InputError(file, line_no, "duplicate key " + quote(key));
    r.keys[key] = line.substr(eq + 1);
    r.key_lines[key] = line_no;
    if (key == "solution") break;
  }
  const int last_line = static_cast<int>(lines.size());
  read_header(r, file, last_line);
  for (const char* key : {"starts", "goals"}) {
    if (r.lifelong && std::string(key) == "goals")
      continue;  // SPEC 8: lifelong results have no goals
    required(r, key, file, last_line);
    Config config =
        StateListParser(r.keys[key], file, r.key_lines[key], grid, r.params.trot).parse();
    if (static_cast<int>(config.size()) != r.agents) {
      throw InputError(file, r.key_lines[key],
                       std::string("'") + key + "' has " + std::to_string(config.size()) +
                           " states for " + std::to_string(r.agents) + " agents");
    }
    (std::string(key) == "starts" ? r.starts : r.goals) = std::move(config);
  }
  required(r, "solution", file, last_line);
  for (++row; row < lines.size(); ++row) {
    const int line_no = static_cast<int>(row) + 1;
    const std::string& line = lines[row];
    if (line.empty()) continue;
    const auto colon = line.find(':');
    const auto t = parse_int(colon == std::string::npos ? "" : line.substr(0, colon));
    if (!t || *t != static_cast<int>(r.plan.size())) {
      throw InputError(
          file, line_no,
          "expected '" + std::to_string(r.plan.size()) + ":' at the start of the line");
    }
    Config config =
        StateListParser(line.substr(colon + 1), file, line_no, grid, r.params.trot).parse();
    if (static_cast<int>(config.size()) != r.agents) {
      throw InputError(file, line_no,
                       "configuration has " + std::to_string(config.size()) + " states for " +
                           std::to_string(r.agents) + " agents");
    }
    if (r.plan.empty()) r.solution_first_line = line_no;
    r.plan.push_back(std::move(config));
  }
  return r;
}

ResultFile load_result(const std::string& path, const Grid& grid) {
  return parse_result(read_file_text(path), path, grid);
}

}  // namespace mawpf
