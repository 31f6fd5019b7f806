// The experiment config: TOML (toml++, header-only here so the library carries no toml++ ABI) →
// the expanded list of cells. Every error names the file and the line of the offending key or value.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/experiments/grid.hpp"
#include "molar/io/error.hpp"

namespace molar::experiments {

namespace {

using triangulation::HullMode;
using triangulation::InsertionOrder;
using triangulation::LocateMode;

/// FNV-1a, 64 bits, as 16 hex digits: a stable id of a cell's canonical parameters (nlohmann's
/// dump() sorts object keys, so the text is canonical).
std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

class ConfigReader {
 public:
  explicit ConfigReader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& where, const std::string& reason) const {
    throw io::InputError(file_.string(), where.begin.line, reason);
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& reason) const { fail(n.source(), reason); }

  /// Every key of `t` must be in `allowed`.
  void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                 const std::string& where) const {
    for (const auto& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      std::string list;
      for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(k.source(), "unknown key '" + std::string(k.str()) + "' in " + where + " (known: " + list + ")");
    }
  }

  /// An axis: one value or an array of values, each checked by `item`.
  template <class T, class F>
  std::vector<T> axis(const toml::table& t, std::string_view key, std::vector<T> fallback, F item) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    std::vector<T> out;
    if (const toml::array* a = n->as_array()) {
      if (a->empty()) fail(*n, "axis '" + std::string(key) + "' is empty");
      for (const toml::node& e : *a) out.push_back(item(e));
    } else {
      out.push_back(item(*n));
    }
    return out;
  }

  std::string string_of(const toml::node& n, std::string_view what) const {
    if (const auto s = n.value<std::string>(); s && n.is_string()) return *s;
    fail(n, std::string(what) + ": expected a string");
  }
  std::int64_t integer_of(const toml::node& n, std::string_view what) const {
    if (!n.is_integer()) fail(n, std::string(what) + ": expected an integer");
    return *n.value<std::int64_t>();
  }
  double real_of(const toml::node& n, std::string_view what) const {
    if (!n.is_number()) fail(n, std::string(what) + ": expected a number");
    return *n.value<double>();
  }

  std::string one_of(const toml::node& n, std::string_view what,
                     const std::vector<std::string>& names) const {
    const std::string s = string_of(n, what);
    if (std::find(names.begin(), names.end(), s) != names.end()) return s;
    std::string list;
    for (const auto& a : names) list += (list.empty() ? "" : ", ") + a;
    fail(n, "unknown " + std::string(what) + " '" + s + "' (known: " + list + ")");
  }

  std::string family_of(const toml::node& n) const {
    const std::string s = string_of(n, "family");
    const auto names = family_names();
    if (std::find(names.begin(), names.end(), s) != names.end()) return s;
    if (s == "tooth-phantom") return s;
    if (s.rfind("gen:", 0) == 0) {
      const auto kinds = generator_kind_names();
      if (std::find(kinds.begin(), kinds.end(), s.substr(4)) != kinds.end()) return s;
      std::string list;
      for (const auto& k : kinds) list += (list.empty() ? "" : ", ") + k;
      fail(n, "unknown generator family '" + s + "' (gen: takes " + list + ")");
    }
    if (s.rfind("file:", 0) == 0) {
      std::filesystem::path p = s.substr(5);
      if (p.is_relative()) p = file_.parent_path() / p;
      if (!std::filesystem::is_regular_file(p)) fail(n, "family '" + s + "': no such file " + p.string());
      return "file:" + std::filesystem::weakly_canonical(p).string();
    }
    std::string list;
    for (const auto& a : names) list += a + ", ";
    fail(n, "unknown family '" + s + "' (known: " + list + "tooth-phantom, gen:KIND, file:PATH)");
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

/// One `[[grid]]` table (or the top-level axes) expanded into cells.
void expand(const ConfigReader& r, const toml::table& g, GridConfig& config,
            std::vector<std::string>& peers_out, const std::string& where) {
  r.only_keys(
      g,
      {"predicates", "strategies", "families", "sizes", "seeds", "hull", "locate", "order", "retries",
       "perturbation", "strategy_seed", "steiner_offset", "box_scale", "walk_step_factor", "peers", "check"},
      where);
  const auto backends = degeneracy::backend_names();
  const auto strategies = degeneracy::strategy_names();
  auto str = [&](std::string_view what, const std::vector<std::string>& names) {
    return [&r, what, &names](const toml::node& n) { return r.one_of(n, what, names); };
  };
  const std::vector<std::string> peer_names(std::begin(peer_tools), std::end(peer_tools));
  const auto preds = r.axis<std::string>(g, "predicates", {}, str("predicates", backends));
  const auto strats = r.axis<std::string>(g, "strategies", {"symbolic"}, str("strategy", strategies));
  const auto peers = r.axis<std::string>(g, "peers", {}, str("peer", peer_names));
  if (!g.get("families")) r.fail(g.source(), where + ": 'families' is required");
  const auto families =
      r.axis<std::string>(g, "families", {}, [&](const toml::node& n) { return r.family_of(n); });
  if (!g.get("sizes")) r.fail(g.source(), where + ": 'sizes' is required");
  const auto sizes = r.axis<std::size_t>(g, "sizes", {}, [&](const toml::node& n) {
    const auto v = r.integer_of(n, "size");
    if (v < 1 || v > 100'000'000) r.fail(n, "size " + std::to_string(v) + " out of range [1, 1e8]");
    return static_cast<std::size_t>(v);
  });
  std::vector<std::uint64_t> seeds;
  if (const toml::node* s = g.get("seeds"); s && s->is_integer()) {
    // seeds = N: the seeds 1..N.
    const auto n = r.integer_of(*s, "seeds");
    if (n < 1 || n > 100000) r.fail(*s, "seeds = N needs 1 <= N <= 100000");
    for (std::int64_t i = 1; i <= n; ++i) seeds.push_back(static_cast<std::uint64_t>(i));
  } else {
    seeds = r.axis<std::uint64_t>(g, "seeds", {1}, [&](const toml::node& n) {
      const auto v = r.integer_of(n, "seed");
      if (v < 0) r.fail(n, "a seed is a non-negative integer");
      return static_cast<std::uint64_t>(v);
    });
  }
  if (preds.empty() && peers.empty()) r.fail(g.source(), where + ": neither 'predicates' nor 'peers' given");

  const std::vector<std::string> locate_names{"walk", "scan"}, order_names{"brio", "hilbert", "input"},
      hull_names{"infinite", "box"};
  const auto hulls = r.axis<std::string>(g, "hull", {"infinite"}, str("hull", hull_names));
  const auto locates = r.axis<std::string>(g, "locate", {"walk"}, str("locate", locate_names));
  const auto orders = r.axis<std::string>(g, "order", {"brio"}, str("order", order_names));
  const triangulation::StrategyOptions so0;
  const triangulation::DelaunayOptions d0;
  auto unit_interval = [&](std::string_view what) {
    return [&r, what](const toml::node& n) {
      const double v = r.real_of(n, what);
      if (!(v > 0 && v < 1)) r.fail(n, std::string(what) + " must be in (0, 1)");
      return v;
    };
  };
  const auto retries = r.axis<int>(g, "retries", {so0.retries}, [&](const toml::node& n) {
    const auto v = r.integer_of(n, "retries");
    if (v < 0 || v > 50) r.fail(n, "retries must be in [0, 50]");
    return static_cast<int>(v);
  });
  const auto perturbations =
      r.axis<double>(g, "perturbation", {so0.perturbation}, unit_interval("perturbation"));
  const auto offsets =
      r.axis<double>(g, "steiner_offset", {so0.steiner_offset}, unit_interval("steiner_offset"));
  const auto strategy_seeds = r.axis<std::uint64_t>(g, "strategy_seed", {so0.seed}, [&](const toml::node& n) {
    const auto v = r.integer_of(n, "strategy_seed");
    if (v < 0) r.fail(n, "strategy_seed is a non-negative integer");
    return static_cast<std::uint64_t>(v);
  });
  const auto box_scales = r.axis<double>(g, "box_scale", {d0.box_scale}, [&](const toml::node& n) {
    const double v = r.real_of(n, "box_scale");
    if (!(v > 1 && v < 1e6)) r.fail(n, "box_scale must be in (1, 1e6)");
    return v;
  });
  const auto walk_factors =
      r.axis<double>(g, "walk_step_factor", {d0.walk_step_factor}, [&](const toml::node& n) {
        const double v = r.real_of(n, "walk_step_factor");
        if (!(v >= 1 && v <= 1e6)) r.fail(n, "walk_step_factor must be in [1, 1e6]");
        return v;
      });
  bool check = true;
  if (const toml::node* c = g.get("check")) {
    if (!c->is_boolean()) r.fail(*c, "check: expected true or false");
    check = *c->value<bool>();
  }

  auto add = [&](Cell c) {
    c.id = fnv1a_hex(c.key().dump());
    for (const Cell& e : config.cells)
      if (e.id == c.id) return;  // the same cell from two [[grid]] tables runs once
    config.cells.push_back(std::move(c));
  };
  for (const auto& family : families)
    for (const std::size_t size : sizes)
      for (const std::uint64_t seed : seeds) {
        for (const auto& p : preds)
          for (const auto& s : strats)
            for (const auto& h : hulls)
              for (const auto& l : locates)
                for (const auto& o : orders)
                  for (const int rt : retries)
                    for (const double pt : perturbations)
                      for (const double so : offsets)
                        for (const std::uint64_t ss : strategy_seeds)
                          for (const double bs : box_scales)
                            for (const double wf : walk_factors) {
                              Cell c;
                              c.tool = "molar";
                              c.family = family;
                              c.size = size;
                              c.seed = seed;
                              triangulation::DelaunayOptions& d = c.options.delaunay;
                              d.predicates = p;
                              d.strategy = s;
                              d.hull = nlohmann::json(h).get<HullMode>();
                              d.locate = nlohmann::json(l).get<LocateMode>();
                              d.order = nlohmann::json(o).get<InsertionOrder>();
                              d.seed = seed;
                              d.box_scale = bs;
                              d.walk_step_factor = wf;
                              d.strategy_options = {rt, pt, ss, so};
                              c.options.check = check;
                              c.options.isolate = true;
                              c.options.timeout_seconds = config.timeout_seconds;
                              c.options.memory_limit_mb = config.memory_mb;
                              add(std::move(c));
                            }
        for (const auto& peer : peers) {
          Cell c;
          c.tool = peer;
          c.family = family;
          c.size = size;
          c.seed = seed;
          c.options.check = check;
          c.options.isolate = true;
          c.options.timeout_seconds = config.timeout_seconds;
          c.options.memory_limit_mb = config.memory_mb;
          add(std::move(c));
        }
      }
  peers_out.insert(peers_out.end(), peers.begin(), peers.end());
}

/// The option keys of a molar cell's key() that may become axes, with their values.
nlohmann::json axis_values(const Cell& c) {
  const auto& d = c.options.delaunay;
  const auto& so = d.strategy_options;
  return {{"hull", d.hull},
          {"locate", d.locate},
          {"order", d.order},
          {"retries", so.retries},
          {"perturbation", so.perturbation},
          {"strategy_seed", so.seed},
          {"steiner_offset", so.steiner_offset},
          {"box_scale", d.box_scale},
          {"walk_step_factor", d.walk_step_factor},
          {"check", c.options.check}};
}

}  // namespace

nlohmann::json Cell::key() const {
  nlohmann::json k = {
      {"tool", tool}, {"family", family}, {"size", size}, {"seed", seed}, {"check", options.check}};
  if (tool == "molar") {
    k["predicates"] = options.delaunay.predicates;
    k["strategy"] = options.delaunay.strategy;
    k["options"] = axis_values(*this);
  }
  k["timeout"] = options.timeout_seconds;
  k["memory_limit_mb"] = options.memory_limit_mb;
  return k;
}

nlohmann::json Cell::record_json(const std::string& config_name) const {
  nlohmann::json j = {
      {"id", id}, {"config", config_name}, {"family", family}, {"size", size}, {"seed", seed}};
  if (tool == "molar") {
    j["predicates"] = options.delaunay.predicates;
    j["strategy"] = options.delaunay.strategy;
  } else {
    j["predicates"] = nullptr;
    j["strategy"] = nullptr;
  }
  for (const auto& [k, v] : varied.items()) j[k] = v;
  return j;
}

GridConfig parse_config(const std::string& text, const std::filesystem::path& file) {
  ConfigReader r(file);
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw io::InputError(file.string(), e.source().begin.line, std::string(e.description()));
  }
  GridConfig config;
  config.file = file;
  r.only_keys(root, {"name", "timeout", "memory_mb", "slurm", "grid"}, "the config");
  config.name = file.stem().string();
  if (const toml::node* n = root.get("name")) config.name = r.string_of(*n, "name");
  if (config.name.empty() || config.name.find_first_of(" \t\n/\"'\\") != std::string::npos)
    r.fail(root.get("name") ? root.get("name")->source() : root.source(),
           "name must be a non-empty word without spaces, quotes or slashes");
  if (const toml::node* n = root.get("timeout")) {
    config.timeout_seconds = r.real_of(*n, "timeout");
    if (!(config.timeout_seconds > 0 && config.timeout_seconds <= 7 * 86400))
      r.fail(*n, "timeout (seconds per cell) must be in (0, 604800]");
  }
  if (const toml::node* n = root.get("memory_mb")) {
    const auto v = r.integer_of(*n, "memory_mb");
    if (v < 64 || v > (1 << 24)) r.fail(*n, "memory_mb (per cell) must be in [64, 16777216]");
    config.memory_mb = static_cast<std::size_t>(v);
  }
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space: under RLIMIT_AS every cell would fail
  // (isolation.hpp). A sanitized build runs its cells without a memory limit (its records say so).
  config.memory_mb = 0;
#endif
  if (const toml::node* n = root.get("slurm")) {
    const toml::table* t = n->as_table();
    if (!t) r.fail(*n, "slurm: expected a table");
    r.only_keys(*t, {"time", "memory_mb", "partition", "cells_per_task", "extra"}, "[slurm]");
    if (const toml::node* x = t->get("time")) {
      config.slurm.time = r.string_of(*x, "slurm.time");
      int h, m, s;
      char tail;
      if (std::sscanf(config.slurm.time.c_str(), "%d:%d:%d%c", &h, &m, &s, &tail) != 3 || m > 59 || s > 59 ||
          h < 0 || m < 0 || s < 0)
        r.fail(*x, "slurm.time must be HH:MM:SS");
    }
    if (const toml::node* x = t->get("memory_mb")) {
      const auto v = r.integer_of(*x, "slurm.memory_mb");
      if (v < 64) r.fail(*x, "slurm.memory_mb must be at least 64");
      config.slurm.memory_mb = static_cast<std::size_t>(v);
    }
    if (const toml::node* x = t->get("partition"))
      config.slurm.partition = r.string_of(*x, "slurm.partition");
    if (const toml::node* x = t->get("cells_per_task")) {
      const auto v = r.integer_of(*x, "slurm.cells_per_task");
      if (v < 1) r.fail(*x, "slurm.cells_per_task must be at least 1");
      config.slurm.cells_per_task = static_cast<std::size_t>(v);
    }
    if (t->get("extra"))
      config.slurm.extra = r.axis<std::string>(*t, "extra", {}, [&](const toml::node& e) {
        const std::string s = r.string_of(e, "slurm.extra");
        if (s.find('\n') != std::string::npos) r.fail(e, "slurm.extra: one line per entry");
        return s;
      });
  }
  const toml::node* grids = root.get("grid");
  if (!grids) r.fail(root.source(), "no [[grid]] table: nothing to run");
  const toml::array* ga = grids->as_array();
  if (!ga || !ga->is_array_of_tables()) r.fail(*grids, "grid: expected [[grid]] tables");
  std::vector<std::string> peers;
  int index = 0;
  for (const toml::node& g : *ga)
    expand(r, *g.as_table(), config, peers, "[[grid]] #" + std::to_string(++index));
  if (config.cells.empty()) r.fail(root.source(), "the config has no cells");

  // The per-axis options that vary over the molar cells become keys of every molar cell's record.
  std::map<std::string, std::set<std::string>> seen;
  for (const Cell& c : config.cells)
    if (c.tool == "molar") {
      const nlohmann::json values = axis_values(c);
      for (const auto& [k, v] : values.items()) seen[k].insert(v.dump());
    }
  for (Cell& c : config.cells)
    if (c.tool == "molar") {
      const nlohmann::json values = axis_values(c);
      for (const auto& [k, vals] : seen)
        if (vals.size() > 1) c.varied[k] = values[k];
    }
  return config;
}

GridConfig load_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw io::InputError(file.string(), 0, "cannot open the config");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), std::filesystem::absolute(file));
}

}  // namespace molar::experiments
