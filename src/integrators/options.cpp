// Names of estimators, shading modes and light selections, and the scene's
// "render" block.
#include <radiant/error.h>
#include <radiant/integrator.h>
#include <radiant/params.h>

#include <array>
#include <utility>
#include <vector>

namespace radiant {

namespace {
constexpr std::array<std::pair<const char*, Estimator>, 9> kEstimators = {{
    {"uniform", Estimator::Uniform},
    {"cosine", Estimator::Cosine},
    {"bsdf", Estimator::Bsdf},
    {"light", Estimator::Light},
    {"light-area", Estimator::LightArea},
    {"mis", Estimator::Mis},
    {"analytic", Estimator::Analytic},
    {"cv", Estimator::Cv},
    {"auto", Estimator::Auto},
}};
constexpr std::array<std::pair<const char*, ShadingMode>, 5> kShadingModes = {{
    {"reference", ShadingMode::Reference},
    {"flat", ShadingMode::Flat},
    {"gouraud", ShadingMode::Gouraud},
    {"phong", ShadingMode::Phong},
    {"toon", ShadingMode::Toon},
}};
constexpr std::array<std::pair<const char*, LightSelection>, 3> kSelections = {{
    {"all", LightSelection::All},
    {"uniform", LightSelection::Uniform},
    {"power", LightSelection::Power},
}};

template <typename T, size_t N>
T parse_name(const std::array<std::pair<const char*, T>, N>& table, const std::string& name, const char* what) {
  std::string known;
  for (const auto& [n, v] : table) {
    if (name == n) return v;
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError("unknown " + std::string(what) + " '" + name + "' (expected " + known + ")");
}

template <typename T, size_t N>
std::vector<std::string> names_of(const std::array<std::pair<const char*, T>, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.push_back(entry.first);
  return out;
}

template <typename T, size_t N>
std::string name_of(const std::array<std::pair<const char*, T>, N>& table, T value) {
  for (const auto& [n, v] : table)
    if (v == value) return n;
  return "?";
}
}  // namespace

Estimator parse_estimator(const std::string& name) { return parse_name(kEstimators, name, "estimator"); }
CvSamples parse_cv_samples(const std::string& name) {
  if (name == "fixed") return CvSamples::Fixed;
  if (name == "adaptive") return CvSamples::Adaptive;
  if (name == "auto") return CvSamples::Auto;
  throw InputError("unknown control-variate sample rule '" + name + "' (expected fixed, adaptive, auto)");
}
std::string to_string(CvSamples c) {
  return c == CvSamples::Fixed ? "fixed" : c == CvSamples::Adaptive ? "adaptive" : "auto";
}
ShadingMode parse_shading_mode(const std::string& name) { return parse_name(kShadingModes, name, "shading mode"); }
LightSelection parse_light_selection(const std::string& name) {
  return parse_name(kSelections, name, "light selection");
}
std::vector<std::string> estimator_names() { return names_of(kEstimators); }
std::vector<std::string> shading_mode_names() { return names_of(kShadingModes); }
std::vector<std::string> light_selection_names() { return names_of(kSelections); }
std::string to_string(Estimator e) { return name_of(kEstimators, e); }
std::string to_string(ShadingMode m) { return name_of(kShadingModes, m); }
std::string to_string(LightSelection s) { return name_of(kSelections, s); }

void apply_render_block(const ParamSet& r, RenderOptions& o) {
  // Re-throws a name error with the field's place in the file.
  const auto named = [&r](const char* key, auto parse) {
    try {
      return parse(r.get_string(key));
    } catch (const InputError& e) {
      r.fail(key, e.what());
    }
  };
  if (r.has("spp")) {
    o.spp = r.get_int("spp", o.spp);
    if (o.spp < 1 || o.spp > (1 << 24)) r.fail("spp", "must lie in [1, 16777216]");
  }
  if (r.has("estimator")) o.estimator = named("estimator", parse_estimator);
  if (r.has("sampler")) o.sampler = named("sampler", parse_sampler_type);
  if (r.has("replicates")) {
    o.replicates = r.get_int("replicates", o.replicates);
    if (o.replicates < 1 || o.replicates > kMaxReplicates) r.fail("replicates", "must lie in [1, 64]");
  }
  if (r.has("shading")) o.shading = named("shading", parse_shading_mode);
  if (r.has("light_selection")) o.light_selection = named("light_selection", parse_light_selection);
  if (r.has("seed")) {
    const int seed = r.get_int("seed", 0);
    if (seed < 0) r.fail("seed", "must not be negative");
    o.seed = static_cast<uint64_t>(seed);
  }
  o.shadows = r.get_bool("shadows", o.shadows);
  if (r.has("light_samples")) {
    o.light_samples = r.get_int("light_samples", 1);
    if (o.light_samples < 0 || o.light_samples > 4096) r.fail("light_samples", "must lie in [0, 4096]");
  }
  if (r.has("bsdf_samples")) {
    o.bsdf_samples = r.get_int("bsdf_samples", 1);
    if (o.bsdf_samples < 0 || o.bsdf_samples > 4096) r.fail("bsdf_samples", "must lie in [0, 4096]");
  }
  o.exposure = r.get_float("exposure", o.exposure);
  r.check_unused();
}

}  // namespace radiant
