// Sweep files: parsing, checks against the parameter table, and the expansion into members.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "dunes/app/sweep.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/io/scene.hpp"

namespace dunes::sweep {

namespace {

std::string at(const std::string& path, const toml::node& node) {
  const auto& s = node.source().begin;
  return path + ":" + std::to_string(s.line) + ":" + std::to_string(s.column) + ": ";
}

[[noreturn]] void fail(const std::string& where, const std::string& message) {
  throw SceneError(where + message);
}

const char* top_keys = "scene, output_dir, combine, set, [[axis]]";
const char* axis_keys = "key or keys, then values or start/stop/count (and spacing)";

// The table entry of a swept key (section.key, or flow.phase[K].key); the fluid cannot be swept.
const ParamSpec& swept_parameter(const std::string& name, const std::string& where) {
  const ParamSpec* spec = find_named_parameter(name);
  if (!spec) {
    // A phase's key is looked for among the phase keys, and suggested with its phase's number.
    const auto phase = phase_key_name(name);
    const auto dot = phase ? name.size() - phase->key.size() - 1 : name.find('.');
    const std::string prefix = dot == std::string::npos ? "" : name.substr(0, dot);
    const std::string key = dot == std::string::npos ? name : name.substr(dot + 1);
    const auto hint = suggest_key(phase ? "flow.phase" : prefix, key);
    fail(where, "unknown key '" + name +
                    "'; expected section.key of the parameter table, or flow.phase[K].key" +
                    (hint ? " (did you mean '" + prefix + "." + *hint + "'?)" : ""));
  }
  if (spec->name() == "flow.fluid")
    fail(where, "flow.fluid cannot be swept: it selects the defaults of the base scene");
  return *spec;
}

// A TOML scalar as a scene file would write it.
std::string written(const toml::node& node, const std::string& where) {
  if (auto* i = node.as_integer())
    return std::to_string(i->get());
  if (auto* f = node.as_floating_point())
    return format_value(f->get());
  if (auto* s = node.as_string())
    return format_value(std::string(s->get()));
  if (auto* b = node.as_boolean())
    return b->get() ? "true" : "false";
  fail(where, "a value must be a number, a string or a boolean");
}

// Checks `key=value` through the scene parser's override path (types and ranges of the
// parameter table) and reports a bad value at its place in the sweep file. Contradictions with
// other keys are left to check_members, which sees whole members.
void check_value(const std::string& scene_text, const std::string& scene_path,
                 const std::string& assignment, const std::string& where) {
  try {
    parse_scene(scene_text, scene_path, {assignment});
  } catch (const SceneError& e) {
    const std::string message = e.what();
    const std::string prefix = "--set " + assignment + ": [";
    if (message.starts_with(prefix))
      fail(where, message.substr(prefix.size() - 1));
  }
}

// An optional string key: its value, `fallback` when absent; refused when not a string.
std::string text_or(const toml::table& table, const char* key, const std::string& fallback,
                    const std::string& path) {
  const toml::node* node = table.get(key);
  if (!node)
    return fallback;
  if (auto* s = node->as_string())
    return std::string(s->get());
  fail(at(path, *node), std::string(key) + " must be a string");
}

double number(const toml::node& node, const std::string& where) {
  if (auto* i = node.as_integer())
    return static_cast<double>(i->get());
  if (auto* f = node.as_floating_point())
    return f->get();
  fail(where, "start and stop must be numbers");
}

// start/stop (numbers, or arrays with one number per key), count and spacing -> points.
std::vector<std::vector<std::string>> range_points(const toml::table& axis,
                                                   const std::vector<const ParamSpec*>& specs,
                                                   const std::string& path,
                                                   const std::string& where) {
  auto ends = [&](const char* name) {
    const toml::node* node = axis.get(name);
    if (!node)
      fail(where, "[[axis]] needs values, or start, stop and count");
    std::vector<double> out;
    if (auto* list = node->as_array())
      for (const auto& item : *list)
        out.push_back(number(item, at(path, item)));
    else
      out.push_back(number(*node, at(path, *node)));
    if (out.size() != specs.size())
      fail(at(path, *node),
           std::string(name) + " needs one number per key (" + std::to_string(specs.size()) + ")");
    return out;
  };
  const auto start = ends("start"), stop = ends("stop");
  const toml::node* count_node = axis.get("count");
  const auto* count = count_node ? count_node->as_integer() : nullptr;
  if (!count || count->get() < 1 || count->get() > 100000)
    fail(count_node ? at(path, *count_node) : where, "count must be an integer in [1, 100000]");
  const std::string spacing = text_or(axis, "spacing", "linear", path);
  if (spacing != "linear" && spacing != "log")
    fail(at(path, *axis.get("spacing")),
         "spacing = \"" + spacing + "\": allowed: \"linear\" or \"log\"");
  const auto n = static_cast<std::size_t>(count->get());
  std::vector<std::vector<std::string>> points(n, std::vector<std::string>(specs.size()));
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (spacing == "log" && !(start[k] > 0.0 && stop[k] > 0.0))
      fail(where, "spacing = \"log\" needs start and stop > 0");
    for (std::size_t i = 0; i < n; ++i) {
      const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      double v = spacing == "log" ? start[k] * std::pow(stop[k] / start[k], f)
                                  : start[k] + (stop[k] - start[k]) * f;
      if (i + 1 == n && n > 1)
        v = stop[k]; // the end exactly, whatever the rounding
      if (specs[k]->kind == Kind::integer) {
        if (std::abs(v - std::round(v)) > 1e-9 * std::max(1.0, std::abs(v)))
          fail(where, specs[k]->name() + " is an integer but point " + std::to_string(i + 1) +
                          " of the range is " + format_value(v));
        points[i][k] = std::to_string(std::lround(v));
      } else {
        points[i][k] = format_value(v);
      }
    }
  }
  return points;
}

// `check(assignment, where)` refuses a bad value at its place in the file.
template <class Check>
Axis parse_axis(const toml::table& table, const std::string& path, const std::string& where,
                const Check& check) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (k != "key" && k != "keys" && k != "values" && k != "start" && k != "stop" && k != "count" &&
        k != "spacing")
      fail(at(path, node), "[[axis]] unknown key '" + k + "'; allowed: " + axis_keys);
  }
  Axis axis;
  axis.line = static_cast<long>(table.source().begin.line);
  std::vector<const ParamSpec*> specs;
  const bool one = table.contains("key");
  if (one == table.contains("keys"))
    fail(where, "[[axis]] needs exactly one of key = \"section.key\" or keys = [...]");
  auto add_key = [&](const toml::node& node) {
    auto* s = node.as_string();
    if (!s)
      fail(at(path, node), "a key must be a string \"section.key\"");
    specs.push_back(&swept_parameter(s->get(), at(path, node)));
    axis.keys.push_back(s->get());
    axis.numeric.push_back(specs.back()->kind == Kind::integer || specs.back()->kind == Kind::real);
  };
  if (one) {
    add_key(*table.get("key"));
  } else if (auto* list = table.get("keys")->as_array(); list && !list->empty()) {
    for (const auto& item : *list)
      add_key(item);
  } else {
    fail(at(path, *table.get("keys")), "keys must be a non-empty array of \"section.key\"");
  }

  if (const toml::node* values = table.get("values")) {
    if (table.contains("start") || table.contains("stop") || table.contains("count"))
      fail(at(path, *values), "give either values or start/stop/count, not both");
    auto* list = values->as_array();
    if (!list || list->empty())
      fail(at(path, *values), "values must be a non-empty array");
    for (const auto& item : *list) {
      std::vector<std::string> point;
      if (one) {
        point.push_back(written(item, at(path, item)));
        check(axis.keys[0] + "=" + point[0], at(path, item));
      } else {
        auto* tuple = item.as_array();
        if (!tuple || tuple->size() != axis.keys.size())
          fail(at(path, item), "each value of a keys axis is an array of " +
                                   std::to_string(axis.keys.size()) + " values, one per key");
        for (const auto& v : *tuple) {
          point.push_back(written(v, at(path, v)));
          check(axis.keys[point.size() - 1] + "=" + point.back(), at(path, v));
        }
      }
      axis.values.push_back(point);
    }
  } else {
    axis.values = range_points(table, specs, path, where);
    for (const auto& point : axis.values)
      for (std::size_t k = 0; k < axis.keys.size(); ++k)
        check(axis.keys[k] + "=" + point[k], where + "[[axis]] range of " + axis.keys[k] + ": ");
  }
  return axis;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw SceneError(path + ": cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

} // namespace

Spec parse_sweep(const std::string& text, const std::string& path) {
  toml::table table;
  try {
    table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source().begin;
    fail(path + ":" + std::to_string(s.line) + ":" + std::to_string(s.column) + ": ",
         "TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (k != "scene" && k != "output_dir" && k != "combine" && k != "set" && k != "axis")
      fail(at(path, node), "unknown key '" + k + "'; allowed: " + top_keys);
  }

  Spec spec;
  spec.path = path;
  const std::string scene = text_or(table, "scene", "", path);
  if (scene.empty())
    fail(path + ": ", "scene = \"PATH\" (the base scene, relative to the sweep file) is missing");
  spec.scene_path = (std::filesystem::path(path).parent_path() / scene).lexically_normal();
  const std::string scene_text = read_file(spec.scene_path);
  parse_scene(scene_text, spec.scene_path); // the base scene itself must be sound

  spec.output_dir = text_or(table, "output_dir",
                            "out/sweeps/" + std::filesystem::path(path).stem().string(), path);
  const std::string combine = text_or(table, "combine", "product", path);
  if (combine != "product" && combine != "zip")
    fail(at(path, *table.get("combine")),
         "combine = \"" + combine + "\": allowed: \"product\" or \"zip\"");
  spec.combine = combine == "zip" ? Combine::zip : Combine::product;
  if (auto* set = table.get("set")) {
    auto* list = set->as_array();
    if (!list)
      fail(at(path, *set), "set must be an array of \"section.key=value\" strings");
    for (const auto& item : *list) {
      auto* s = item.as_string();
      const std::string written_set = s ? std::string(s->get()) : "";
      const auto eq = written_set.find('=');
      if (eq == std::string::npos)
        fail(at(path, item), "set: expected \"section.key=value\"");
      auto trimmed = [](std::string t) {
        t.erase(0, t.find_first_not_of(' '));
        return t.erase(t.find_last_not_of(' ') + 1);
      };
      const std::string key = trimmed(written_set.substr(0, eq));
      const std::string assignment = key + "=" + trimmed(written_set.substr(eq + 1));
      swept_parameter(key, at(path, item));
      check_value(scene_text, spec.scene_path, assignment, at(path, item));
      spec.fixed.push_back(assignment);
    }
  }
  auto* axes = table.get("axis");
  if (!axes || !axes->is_array_of_tables() || axes->as_array()->empty())
    fail(axes ? at(path, *axes) : path + ": ",
         "a sweep needs at least one [[axis]] table with its key and values");
  for (const auto& item : *axes->as_array()) {
    spec.axes.push_back(parse_axis(*item.as_table(), path, at(path, item),
                                   [&](const std::string& assignment, const std::string& where) {
                                     check_value(scene_text, spec.scene_path, assignment, where);
                                   }));
  }
  if (spec.combine == Combine::zip)
    for (const auto& axis : spec.axes)
      if (axis.values.size() != spec.axes.front().values.size())
        fail(path + ":" + std::to_string(axis.line) + ": ",
             "combine = \"zip\" needs axes of equal length: " + axis.keys.front() + " has " +
                 std::to_string(axis.values.size()) + " points, " + spec.axes.front().keys.front() +
                 " has " + std::to_string(spec.axes.front().values.size()));
  return spec;
}

Spec load_sweep(const std::string& path) {
  return parse_sweep(read_file(path), path);
}

std::vector<Member> expand(const Spec& spec) {
  std::size_t n = spec.combine == Combine::zip ? spec.axes.front().values.size() : 1;
  if (spec.combine == Combine::product)
    for (const auto& axis : spec.axes)
      n *= axis.values.size();
  std::vector<Member> members(n);
  for (std::size_t m = 0; m < n; ++m) {
    Member& member = members[m];
    member.index = m;
    member.overrides = spec.fixed;
    member.overrides.insert(member.overrides.end(), spec.command_sets.begin(),
                            spec.command_sets.end());
    // Point of each axis: the mixed-radix digits of m, the last axis the fastest.
    std::vector<std::size_t> point(spec.axes.size(), m);
    if (spec.combine == Combine::product) {
      std::size_t rest = m;
      for (std::size_t a = spec.axes.size(); a-- > 0;) {
        point[a] = rest % spec.axes[a].values.size();
        rest /= spec.axes[a].values.size();
      }
    }
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      for (std::size_t k = 0; k < spec.axes[a].keys.size(); ++k) {
        const auto& key = spec.axes[a].keys[k];
        const auto& value = spec.axes[a].values[point[a]][k];
        member.values.emplace_back(key, value);
        member.overrides.push_back(key + "=" + value);
      }
  }
  return members;
}

std::string member_values_text(const Member& member) {
  std::string text;
  for (const auto& [key, value] : member.values)
    text += (text.empty() ? "" : ", ") + key + " = " + value;
  return text;
}

void check_members(const Spec& spec, const std::vector<Member>& members) {
  for (const auto& member : members) {
    try {
      load_scene(spec.scene_path, member.overrides);
    } catch (const SceneError& e) {
      throw SceneError(spec.path + ": member " + std::to_string(member.index) + " (" +
                       member_values_text(member) + ") is not a valid scene: " + e.what());
    }
  }
}

} // namespace dunes::sweep
