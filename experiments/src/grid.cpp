// The experiment grid's runner: cell inputs, one cell's record, worker processes, resumption,
// merging.
#include "molar/experiments/grid.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "molar/experiments/families.hpp"
#include "molar/experiments/generators.hpp"
#include "molar/experiments/provenance_info.hpp"
#include "molar/io/atomic.hpp"
#include "molar/io/error.hpp"
#include "molar/io/points.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/points.hpp"

namespace molar::experiments {

nlohmann::json run_peer_cell(const Cell& cell, const GridConfig& config, triangulation::PointSet points,
                             const std::string& recipe);  // peers.cpp

std::vector<std::string> generator_kind_names() {
  std::vector<std::string> names;
  for (const Kind k : all_kinds) names.push_back(to_string(k));
  return names;
}

triangulation::PointSet cell_points(const Cell& cell, std::string* recipe) {
  const std::string& f = cell.family;
  std::string r = f + ":" + std::to_string(cell.size) + ":seed=" + std::to_string(cell.seed);
  triangulation::PointSet points;
  if (f.rfind("gen:", 0) == 0) {
    const std::string kind = f.substr(4);
    for (const Kind k : all_kinds)
      if (to_string(k) == kind) {
        Cloud c = make_cloud(k, cell.seed, cell.size);
        r += " (" + c.recipe + ")";
        points = std::move(c.points);
      }
  } else if (f == "tooth-phantom") {
    // `size` cuts spread over the paper's range of heights (−4.5 … 6.5 mm), default point spacing.
    const int cuts = static_cast<int>(std::max<std::size_t>(cell.size, 2));
    const tooth::MolarPhantom phantom;
    const auto set = tooth::phantom_slices(phantom, tooth::phantom_heights(cuts, 11.0 / (cuts - 1)));
    points = tooth::contours_to_points(set).point_set();
  } else if (f.rfind("file:", 0) == 0) {
    r = f;
    points = io::read_points(f.substr(5));
  } else {
    points = family(f, cell.size, cell.seed);
  }
  if (recipe) *recipe = r;
  return points;
}

namespace {

nlohmann::json molar_cell(const Cell& cell, triangulation::PointSet points, const std::string& recipe) {
  const RunRecord rec = run_delaunay(std::move(points), recipe, cell.options);
  return nlohmann::json(rec);
}

}  // namespace

nlohmann::json run_cell(const Cell& cell, const GridConfig& config) {
  std::string recipe = cell.family;
  nlohmann::json j;
  triangulation::PointSet points;
  try {
    points = cell_points(cell, &recipe);
  } catch (const std::exception& e) {
    RunRecord rec;
    rec.input = recipe;
    rec.options = cell.options;
    rec.outcome = triangulation::Outcome::failed;
    rec.failure = std::string("input: ") + e.what();
    rec.input_error = InputErrorInfo{recipe, 0, e.what()};
    if (const auto* ie = dynamic_cast<const io::InputError*>(&e)) rec.input_error->line = ie->line();
    rec.provenance = current_provenance();
    j = rec;
  }
  if (j.is_null())
    j = cell.tool == "molar" ? molar_cell(cell, std::move(points), recipe)
                             : run_peer_cell(cell, config, std::move(points), recipe);
  j["tool"] = cell.tool;
  j["cell"] = cell.record_json(config.name);
  return j;
}

std::string record_key(const nlohmann::json& r) {
  std::string id, commit = "unknown";
  bool dirty = false;
  if (r.contains("cell") && r["cell"].is_object()) id = r["cell"].value("id", std::string());
  if (r.contains("provenance") && r["provenance"].is_object()) {
    commit = r["provenance"].value("commit", commit);
    dirty = r["provenance"].value("dirty", false);
  }
  return id + " " + commit + (dirty ? " dirty" : "");
}

std::vector<nlohmann::json> read_records(const std::filesystem::path& file, std::size_t* bad_lines) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  std::string line;
  std::size_t bad = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      ++bad;
      continue;
    }
    out.push_back(std::move(j));
  }
  if (bad_lines) *bad_lines += bad;
  return out;
}

namespace {

/// This build's key suffix (commit and dirty flag), as record_key forms it.
std::string this_build_suffix() {
  return std::string(" ") + build_info::git_commit + (build_info::git_dirty ? " dirty" : "");
}

/// A file cut short by a killed writer can end in a partial line: drop it, so the next append starts
/// a line of its own.
void drop_partial_last_line(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size == 0) return;
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!text.empty() && text.back() == '\n') return;
  const auto cut = text.find_last_of('\n');
  std::filesystem::resize_file(file, cut == std::string::npos ? 0 : cut + 1);
}

/// Appends one whole line with one write(2) (O_APPEND: concurrent workers never interleave) and
/// fsyncs it.
void append_line(const std::filesystem::path& file, const std::string& line) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  const std::string text = line + "\n";
  const ssize_t w = ::write(fd, text.data(), text.size());
  const int err = errno;
  ::fsync(fd);
  ::close(fd);
  if (w != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot append to " + file.string() + ": " + std::strerror(err));
}

bool is_failure(const std::string& outcome) {
  return outcome != "valid-delaunay" && outcome != "valid-not-delaunay" && outcome != "unchecked";
}

/// stderr progress: cells done, failures so far, time left.
class Progress {
 public:
  Progress(std::size_t total, bool on) : total_(total), on_(on && total > 0) {}
  void done(const std::string& outcome) {
    ++done_;
    if (is_failure(outcome)) ++failures_;
    draw();
  }
  void finish() {
    if (on_) std::cerr << "\n";
  }

 private:
  void draw() const {
    if (!on_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double left = done_ ? elapsed / double(done_) * double(total_ - done_) : 0;
    const int width = 30, filled = static_cast<int>(double(width) * double(done_) / double(total_));
    char line[160];
    std::snprintf(line, sizeof line, "\r[%s%s] %zu/%zu cells, %zu failures, ~%.0f s left ",
                  std::string(std::size_t(filled), '#').c_str(),
                  std::string(std::size_t(width - filled), '.').c_str(), done_, total_, failures_, left);
    std::cerr << line << std::flush;
  }
  std::size_t total_, done_ = 0, failures_ = 0;
  bool on_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool write_all(int fd, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n) {
    const ssize_t w = ::write(fd, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    c += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}
bool read_all(int fd, void* p, std::size_t n) {
  char* c = static_cast<char*>(p);
  while (n) {
    const ssize_t r = ::read(fd, c, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    c += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

/// A worker's report to the parent: which cell, which outcome (index into the names below).
struct Report {
  std::uint32_t worker;
  std::uint32_t cell;
  char outcome[24];
};
static_assert(sizeof(Report) <= PIPE_BUF, "a report must be one atomic pipe write");

}  // namespace

GridRunSummary run_grid(const GridConfig& config, const GridRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  GridRunSummary summary;
  std::filesystem::create_directories(options.out_dir);
  const std::filesystem::path file = options.out_dir / options.records_file;
  drop_partial_last_line(file);
  std::set<std::string> done;
  for (const auto& r : read_records(file)) done.insert(record_key(r));
  std::vector<std::size_t> todo;
  std::vector<std::size_t> wanted = options.only;
  if (wanted.empty())
    for (std::size_t i = 0; i < config.cells.size(); ++i) wanted.push_back(i);
  const std::string suffix = this_build_suffix();
  for (const std::size_t i : wanted) {
    if (i >= config.cells.size())
      throw std::invalid_argument("cell index " + std::to_string(i) + " out of range");
    ++summary.cells;
    if (done.count(config.cells[i].id + suffix))
      ++summary.skipped;
    else
      todo.push_back(i);
  }
  Progress progress(todo.size(), options.progress);
  auto one = [&](std::size_t i) {
    const nlohmann::json j = run_cell(config.cells[i], config);
    append_line(file, j.dump());
    return j.value("outcome", std::string("failed"));
  };
  const int jobs = static_cast<int>(std::min<std::size_t>(std::max(options.jobs, 1), todo.size()));
  if (jobs <= 1) {
    for (const std::size_t i : todo) {
      const std::string o = one(i);
      ++summary.outcomes[o];
      ++summary.ran;
      progress.done(o);
    }
  } else {
    // Worker processes, forked while this process is single-threaded: each reads cell indices from its
    // own pipe, runs the cell (itself isolated in a child), appends the line and reports back.
    int results[2];
    if (::pipe(results) != 0) throw std::runtime_error("pipe failed");
    struct Worker {
      pid_t pid;
      int cmd;
    };
    std::vector<Worker> workers;
    for (int w = 0; w < jobs; ++w) {
      int cmd[2];
      if (::pipe(cmd) != 0) throw std::runtime_error("pipe failed");
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        ::close(cmd[1]);
        ::close(results[0]);
        for (const Worker& o : workers) ::close(o.cmd);
        std::uint32_t i;
        int code = 0;
        while (read_all(cmd[0], &i, sizeof i)) {
          Report r{static_cast<std::uint32_t>(w), i, {}};
          try {
            const std::string o = one(i);
            std::snprintf(r.outcome, sizeof r.outcome, "%s", o.c_str());
          } catch (const std::exception& e) {
            std::cerr << "molar experiment: cell " << config.cells[i].id << ": " << e.what() << "\n";
            std::snprintf(r.outcome, sizeof r.outcome, "%s", "lost");
            code = 1;
          }
          if (!write_all(results[1], &r, sizeof r)) break;
        }
        std::cerr.flush();
        ::_exit(code);
      }
      ::close(cmd[0]);
      workers.push_back({pid, cmd[1]});
    }
    ::close(results[1]);
    std::size_t next = 0, running = 0;
    auto give = [&](int w) {
      if (next < todo.size()) {
        const auto i = static_cast<std::uint32_t>(todo[next++]);
        if (write_all(workers[std::size_t(w)].cmd, &i, sizeof i)) ++running;
      } else if (workers[std::size_t(w)].cmd >= 0) {
        ::close(workers[std::size_t(w)].cmd);  // no more cells: the worker leaves
        workers[std::size_t(w)].cmd = -1;
      }
    };
    for (int w = 0; w < jobs; ++w) give(w);
    while (running > 0) {
      Report r{};
      if (!read_all(results[0], &r, sizeof r)) break;  // every worker died
      --running;
      r.outcome[sizeof r.outcome - 1] = 0;
      ++summary.outcomes[r.outcome];
      ++summary.ran;
      progress.done(r.outcome);
      give(static_cast<int>(r.worker));
    }
    for (auto& w : workers)
      if (w.cmd >= 0) ::close(w.cmd);
    ::close(results[0]);
    bool lost = false;
    for (auto& w : workers) {
      int status = 0;
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      lost |= !WIFEXITED(status) || WEXITSTATUS(status) != 0;
    }
    if (lost || summary.ran != todo.size())
      throw std::runtime_error("a grid worker failed: " + std::to_string(todo.size() - summary.ran) +
                               " cells without a record (rerun to resume)");
  }
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

void write_manifest(const GridConfig& config, const std::filesystem::path& dir) {
  nlohmann::json cells = nlohmann::json::array();
  for (const Cell& c : config.cells) {
    nlohmann::json j = c.record_json(config.name);
    j["tool"] = c.tool;
    cells.push_back(std::move(j));
  }
  std::filesystem::create_directories(dir);
  const nlohmann::json m = {{"config", config.name}, {"file", config.file.string()}, {"cells", cells}};
  io::write_atomically(dir / "cells.json", [&](std::ostream& os) { os << m.dump(1) << "\n"; });
}

MergeReport merge_records(const std::vector<std::filesystem::path>& inputs, const GridConfig* config) {
  MergeReport m;
  std::vector<std::filesystem::path> files, manifests;
  for (const auto& in : inputs) {
    if (std::filesystem::is_directory(in)) {
      std::vector<std::filesystem::path> found;
      for (const auto& e : std::filesystem::recursive_directory_iterator(in)) {
        if (!e.is_regular_file()) continue;
        if (e.path().extension() == ".jsonl") found.push_back(e.path());
        if (e.path().filename() == "cells.json") manifests.push_back(e.path());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(in)) {
      files.push_back(in);
    } else {
      throw io::InputError(in.string(), 0, "no such record file or directory");
    }
  }
  std::set<std::string> keys, ids;
  for (const auto& f : files) {
    ++m.files;
    for (auto& r : read_records(f, &m.bad_lines)) {
      ++m.records;
      if (!keys.insert(record_key(r)).second) {
        ++m.duplicates;
        continue;
      }
      if (r.contains("cell") && r["cell"].is_object()) ids.insert(r["cell"].value("id", std::string()));
      m.merged.push_back(std::move(r));
    }
  }
  std::set<std::string> expected;
  auto expect = [&](nlohmann::json cell) {
    const std::string id = cell.value("id", std::string());
    if (!expected.insert(id).second) return;
    if (!ids.count(id)) m.missing.push_back(std::move(cell));
  };
  if (config)
    for (const Cell& c : config->cells) {
      nlohmann::json j = c.record_json(config->name);
      j["tool"] = c.tool;
      expect(std::move(j));
    }
  std::sort(manifests.begin(), manifests.end());
  for (const auto& f : manifests) {
    std::ifstream in(f);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("cells") || !j["cells"].is_array())
      throw io::InputError(f.string(), 0, "not a cells.json manifest");
    for (const auto& c : j["cells"]) expect(c);
  }
  m.expected = expected.size();
  return m;
}

}  // namespace molar::experiments
