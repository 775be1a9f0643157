#include <algorithm>
#include <filesystem>
#include <sstream>

#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"
#include "dunes/io/param_table.hpp"

namespace dunes {

namespace {
// "  # UNITS" after a key's value, for a key with units ("" for a number of units 1).
std::string units_comment(const ParamSpec* spec) {
  return spec && !spec->units.empty() && spec->units != "1" ? "  # " + std::string(spec->units)
                                                            : "";
}
} // namespace

std::string describe_scene(const Scene& scene) {
  const auto& m = scene.params.model;
  std::ostringstream out;
  out << "# " << scene.source << ": effective parameters\n";
  std::string section;
  for (const auto& [name, value] : scene.effective()) {
    const auto dot = name.rfind('.');
    const std::string sec = name.substr(0, dot), key = name.substr(dot + 1);
    if (sec != section) {
      section = sec;
      out << "\n[" << section << "]\n";
    }
    out << key << " = " << value;
    const auto bracket = sec.find('[');
    out << units_comment(find_parameter(sec.substr(0, bracket), key)) << "\n";
  }
  const Scales s = derive_scales(m);
  const SaturatedFlux law(m);
  const Grid1D grid(m.grid.nx, m.grid.length, m.grid.boundary);
  const double q0 = law(s.tau0, 0.0);
  out << "\n# derived scales\n";
  out << "L_drag = " << s.drag_length << " m  (s d)\n";
  out << "L_sat = " << s.saturation_length << " m  (" << s.saturation_length / s.drag_length
      << " L_drag, " << s.saturation_length / grid.dx << " cells)\n";
  out << "dx = " << grid.dx << " m\n";
  if (m.slices.ny > 1 && m.slices.full_shear && m.shear.full_kernel == FullShearKernel::weng)
    out << "z0 = " << s.roughness_length << " m  (Weng kernel roughness length)\n";
  if (m.slices.ny > 1)
    out << "dy = " << m.slices.width / static_cast<double>(m.slices.ny) << " m (" << m.slices.ny
        << " slices)\n";
  out << "shields_number = " << s.shields << "  (threshold " << m.transport.threshold_shields
      << ", u*/u_t = " << (s.u_threshold > 0 ? m.flow.u_star / s.u_threshold : 0.0) << ")\n";
  out << "Re_star = " << m.flow.u_star * m.grains.diameter / m.flow.viscosity << "\n";
  out << "tau0 = " << s.tau0 << " Pa, tau_threshold = " << s.tau_threshold << " Pa\n";
  out << "q_sat_flat = " << q0 << " m2/s (bulk volume per unit width)\n";
  // What a run of one thread needs, before anything of its size is built here.
  const MemoryBudget budget = memory_budget(m, 1);
  out << "memory = " << megabytes_text(budget.resident) << " MB  (at most, one thread; "
      << (budget.physical.limit
              ? budget.physical.limit_source + " " + megabytes_text(*budget.physical.limit) + " MB"
              : std::string("the machine's memory is not known"))
      << ")\n";
  try {
    require_memory(budget);
  } catch (const MemoryError& e) {
    out << "# a run would be refused: " << e.what() << "\n";
    return out.str(); // the stability step needs the model, which would not fit either
  }
  // The stability step on a flat bed, from the linearised scheme.
  SlicedModel model(m, std::vector<double>(grid.nx * m.slices.ny, 0.0));
  std::vector<double> flat(model.cells(), 1.0), q(model.flux_size());
  model.face_fluxes(flat, 0.0, q);
  out << "stability_step_flat_bed = " << model.stable_step(1.0) << " s  (SSP-RK3 limit; runs use "
      << scene.params.time.cfl << " of it)\n";
  out << "neutral_wavelength = " << neutral_wavelength(model.linear_bed())
      << " m  (flat-bed waves shorter than this decay, physics.md §6.1)\n";
  return out.str();
}

} // namespace dunes

namespace dunes {

namespace {

// A key of the printed scene: written, or a comment when its value is derived from others (or
// does not apply) and writing it would contradict them or change nothing the scene means.
struct TomlLine {
  std::string section, key, value;
  bool written = false;
  const char* why = "";
};

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s)
    out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

// Whether a phase's key is written for a phase of end `end`: its flow and the one end it has.
bool phase_key_applies(const std::string& key, PhaseEnd end) {
  const std::pair<const char*, PhaseEnd> ends[] = {{"duration", PhaseEnd::duration},
                                                   {"end_time", PhaseEnd::end_time},
                                                   {"duration_tc", PhaseEnd::duration_tc},
                                                   {"steady", PhaseEnd::steady},
                                                   {"max_duration", PhaseEnd::steady}};
  for (const auto& [name, its_end] : ends)
    if (key == name)
      return end == its_end;
  return true; // direction, u_star
}

// The phases of the schedule as [[flow.phase]] tables, from the effective "flow.phase[K].key".
std::string phase_tables(const SceneParams& p,
                         const std::vector<std::pair<std::string, std::string>>& effective) {
  std::ostringstream out;
  for (std::size_t k = 0; k < p.schedule.size(); ++k) {
    out << "\n[[flow.phase]]\n";
    const std::string prefix = "flow.phase[" + std::to_string(k + 1) + "].";
    for (const auto& [name, value] : effective) {
      if (!name.starts_with(prefix))
        continue;
      const std::string key = name.substr(prefix.size());
      if (!phase_key_applies(key, p.schedule[k].end))
        continue;
      out << key << " = " << value << units_comment(find_parameter("flow.phase", key)) << "\n";
    }
  }
  return out.str();
}

std::string toml_text(const std::vector<TomlLine>& lines, const SceneParams& p,
                      const std::vector<std::pair<std::string, std::string>>& effective,
                      bool comments) {
  std::ostringstream out;
  std::string section;
  for (const auto& l : lines) {
    if (!l.written && !comments)
      continue;
    if (l.section != section) {
      section = l.section;
      out << "\n[" << section << "]\n";
    }
    out << (l.written ? "" : "# ") << l.key << " = " << l.value;
    if (comments)
      out << units_comment(find_parameter(l.section, l.key));
    if (comments && !l.written)
      out << "  (" << l.why << ")";
    out << "\n";
  }
  return out.str() + phase_tables(p, effective);
}

// The effective parameters of `scene` with initial.file absolute.
std::vector<std::pair<std::string, std::string>> placed(const Scene& scene) {
  auto effective = scene.effective();
  for (auto& [name, value] : effective)
    if (name == "initial.file" && !scene.params.initial.file.empty())
      value = quoted(std::filesystem::absolute(scene.params.initial.file).string());
  return effective;
}

bool reads_back(const std::string& text,
                const std::vector<std::pair<std::string, std::string>>& effective) {
  try {
    return placed(parse_scene(text, "<dunes check --toml>")) == effective;
  } catch (const SceneError&) {
    return false;
  }
}

} // namespace

std::string scene_toml(const Scene& scene) {
  const auto effective = placed(scene);
  const bool scheduled = !scene.params.schedule.empty();
  std::vector<TomlLine> lines;
  for (const auto& [name, value] : effective) {
    if (name.starts_with("flow.phase["))
      continue; // the phases' tables are written whole
    const auto dot = name.rfind('.');
    TomlLine l{name.substr(0, dot), name.substr(dot + 1), value};
    l.written = std::find(scene.explicit_keys.begin(), scene.explicit_keys.end(), name) !=
                scene.explicit_keys.end();
    lines.push_back(l);
  }
  // The keys the scene gave are written; every other one where the scene with it reads back
  // to the same parameters (not, e.g., a length derived from another, or an unused key).
  for (auto& l : lines) {
    const std::string name = l.section + "." + l.key;
    if (l.written)
      continue;
    if (scheduled && (name == "time.duration" || name == "flow.direction")) {
      l.why = "not used: the [[flow.phase]] schedule sets the phases";
      continue;
    }
    l.written = true;
    if (!reads_back(toml_text(lines, scene.params, effective, false), effective)) {
      l.written = false;
      l.why = "derived from the others, or not used with them";
    }
  }
  const std::string body = toml_text(lines, scene.params, effective, true);
  if (!reads_back(toml_text(lines, scene.params, effective, false), effective))
    throw SceneError(scene.source + ": the effective scene cannot be written as a scene that "
                                    "reads back to it");
  return "# " + scene.source +
         ": the effective scene (dunes check --toml); it reads back to the same parameters.\n"
         "# Commented keys are derived from the others or not used.\n" +
         body;
}

std::vector<std::string> scene_warnings(const Scene& scene) {
  const auto& m = scene.params.model;
  std::vector<std::string> warnings;
  const Scales s = derive_scales(m);
  const double dx = m.grid.length / static_cast<double>(m.grid.nx);
  const double cells = s.saturation_length / dx;
  if (cells < 2.0) {
    std::ostringstream w;
    w << "the grid under-resolves the saturation length: L_sat = " << s.saturation_length
      << " m is " << cells << " cells of dx = " << dx
      << " m (fewer than 2; grid.accuracy = \"fast\" gives 2, \"balanced\" 4)";
    warnings.push_back(w.str());
  }
  auto below = [&](double u_star, const std::string& what) {
    if (u_star < s.u_threshold) {
      std::ostringstream w;
      w << what << " u* = " << u_star
        << " m/s is below the transport threshold u_t = " << s.u_threshold << " m/s: no sand moves";
      warnings.push_back(w.str());
    }
  };
  if (scene.params.schedule.empty()) {
    if (m.flow.direction != 0)
      below(m.flow.u_star, "the flow's");
  } else {
    for (std::size_t k = 0; k < scene.params.schedule.size(); ++k)
      if (scene.params.schedule[k].direction != 0)
        below(scene.params.schedule[k].u_star, "phase " + std::to_string(k + 1) + "'s");
  }
  return warnings;
}

} // namespace dunes
