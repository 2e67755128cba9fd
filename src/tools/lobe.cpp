// radiant lobe --material JSON_OR_NAME [--scene SCENE.json] --theta DEG -o OUT.svg|OUT.png
//               [--size PX] [--log]
// The reflectance lobe of a material, f(wo, wi) cos(theta_i), for the fixed
// incoming direction wi at theta_i = DEG from the normal, as a polar plot of
// wo over the plane of incidence (the lecture's BRDF picture). The SVG is
// written directly; the PNG is rasterised by radiant itself (tools/raster.h),
// so neither needs Python.
#include "tools/commands.h"
#include "tools/raster.h"
#include "tools/cli.h"
#include "io/output_file.h"
#include "io/scene_inputs.h"

#include <radiant/image_io.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <cstdio>
#include <sstream>

namespace radiant {

namespace {

const char* kLobeUsage =
    "usage: radiant lobe --material JSON_OR_NAME [--scene SCENE.json] --theta DEG -o OUT.svg|OUT.png\n"
    "                    [--size PX] [--log]\n"
    "  JSON_OR_NAME: a material object ('{\"type\": \"phong\", \"exponent\": 20, ...}'), a type name\n"
    "  (lambert, phong, blinn_phong with their default parameters), or with --scene a material name\n"
    "  of that scene.";

// The material as a built Bsdf: a JSON object, a bare type name, or a name
// in a scene file. The Scene keeps it alive.
Scene material_scene(const CommandLine& args, const std::string& material, const std::string& scene_path,
                     int* index) {
  if (!scene_path.empty()) {
    Scene scene = load_scene(scene_path);
    for (size_t i = 0; i < scene.bsdf_names.size(); ++i)
      if (scene.bsdf_names[i] == material) {
        *index = int(i);
        return scene;
      }
    args.fail("--material: no material \"" + material + "\" in " + scene_path);
  }
  std::string object = material;
  if (material.find('{') == std::string::npos) object = "{\"type\": \"" + material + "\"}";
  const std::string text = "{\"camera\": {}, \"materials\": {\"m\": " + object + "}}";
  *index = 0;
  Scene scene = build_scene(parse_scene_text(text, "--material", "."));
  print_warnings(scene);  // the energy rule's, for instance
  return scene;
}

struct LobeCurve {
  std::vector<Vec2> points;  // (x right, y up), unit = the largest value
  float max_value = 0.0f;
  Vec2 incident, mirror;     // unit directions in the same plane
};

// Samples f(wo, wi) cos(theta_i) (luminance) for wo over the plane of
// incidence, wi on the left at theta_i.
LobeCurve sample_lobe(const Bsdf& bsdf, float theta_deg, bool log_scale) {
  const float ti = radians(theta_deg);
  const Vec3 wi(-std::sin(ti), 0.0f, std::cos(ti));
  const int n = 721;
  std::vector<float> values(n);
  std::vector<float> angles(n);
  LobeCurve c;
  for (int k = 0; k < n; ++k) {
    const float a = radians(-90.0f + 180.0f * float(k) / float(n - 1));  // from the normal, + to the right
    const Vec3 wo(std::sin(a), 0.0f, std::max(0.0f, std::cos(a)));
    angles[k] = a;
    values[k] = luminance(bsdf.eval(wo, wi)) * wi.z;
    if (!std::isfinite(values[k])) values[k] = 0.0f;
    c.max_value = std::max(c.max_value, values[k]);
  }
  const float top = c.max_value > 0.0f ? c.max_value : 1.0f;
  for (int k = 0; k < n; ++k) {
    float r = values[k] / top;
    if (log_scale) r = values[k] > 0.0f ? std::max(0.0f, 1.0f + std::log10(values[k] / top) / 3.0f) : 0.0f;
    c.points.emplace_back(r * std::sin(angles[k]), r * std::cos(angles[k]));
  }
  c.incident = Vec2(wi.x, wi.z);
  c.mirror = Vec2(-wi.x, wi.z);
  return c;
}

std::string svg_of(const LobeCurve& c, const std::string& title, int size, bool log_scale) {
  const float cx = size * 0.5f, cy = size * 0.78f, R = size * 0.42f;
  const auto X = [&](float x) { return cx + R * x; };
  const auto Y = [&](float y) { return cy - R * y; };
  std::ostringstream s;
  s.precision(5);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << int(size * 0.9f)
    << "\" viewBox=\"0 0 " << size << " " << int(size * 0.9f) << "\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // Reference circles at 1/4, 1/2, 3/4, 1 of the maximum (upper half).
  for (int k = 1; k <= 4; ++k) {
    const float r = R * k / 4.0f;
    s << "<path d=\"M " << cx - r << " " << cy << " A " << r << " " << r << " 0 0 1 " << cx + r << " " << cy
      << "\" fill=\"none\" stroke=\"#ccc\" stroke-width=\"1\"/>\n";
  }
  s << "<line x1=\"" << X(-1.1f) << "\" y1=\"" << cy << "\" x2=\"" << X(1.1f) << "\" y2=\"" << cy
    << "\" stroke=\"black\" stroke-width=\"2\"/>\n";
  s << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << cx << "\" y2=\"" << Y(1.05f)
    << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n";
  s << "<line x1=\"" << X(c.incident.x) << "\" y1=\"" << Y(c.incident.y) << "\" x2=\"" << cx << "\" y2=\"" << cy
    << "\" stroke=\"#d62728\" stroke-width=\"2\"/>\n";
  s << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << X(c.mirror.x) << "\" y2=\"" << Y(c.mirror.y)
    << "\" stroke=\"#d62728\" stroke-dasharray=\"5 4\"/>\n";
  s << "<polyline fill=\"rgba(31,119,180,0.15)\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
  for (const Vec2& p : c.points) s << X(p.x) << "," << Y(p.y) << " ";
  s << "\"/>\n";
  s << "<text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\">" << title << "</text>\n";
  s << "<text x=\"10\" y=\"" << int(size * 0.9f) - 28 << "\" font-family=\"sans-serif\" font-size=\"12\">"
    << "f(wo, wi) cos(theta_i) over wo in the plane of incidence</text>\n";
  s << "<text x=\"10\" y=\"" << int(size * 0.9f) - 12 << "\" font-family=\"sans-serif\" font-size=\"12\">"
    << "outer circle " << short_number(c.max_value) << (log_scale ? " sr^-1 (log scale, 3 decades)" : " sr^-1")
    << "; red: wi and its mirror direction</text>\n";
  s << "</svg>\n";
  return s.str();
}

Image png_of(const LobeCurve& c, const std::string& title, int size) {
  const int h = int(size * 0.9f);
  Canvas canvas(size, h, Rgb(1.0f));
  const float cx = size * 0.5f, cy = size * 0.78f, R = size * 0.42f;
  const auto X = [&](float x) { return cx + R * x; };
  const auto Y = [&](float y) { return cy - R * y; };
  for (int k = 1; k <= 4; ++k)
    for (int i = 0; i < 180; ++i) {
      const float a0 = kPi * i / 180.0f, a1 = kPi * (i + 1) / 180.0f, r = k / 4.0f;
      canvas.line(X(r * std::cos(a0)), Y(r * std::sin(a0)), X(r * std::cos(a1)), Y(r * std::sin(a1)), Rgb(0.8f));
    }
  canvas.line(X(-1.1f), cy, X(1.1f), cy, Rgb(0.0f), 2);
  canvas.line(cx, cy, cx, Y(1.05f), Rgb(0.55f));
  canvas.line(X(c.incident.x), Y(c.incident.y), cx, cy, Rgb(0.84f, 0.15f, 0.16f), 2);
  canvas.line(cx, cy, X(c.mirror.x), Y(c.mirror.y), Rgb(0.95f, 0.6f, 0.6f));
  for (size_t i = 1; i < c.points.size(); ++i)
    canvas.line(X(c.points[i - 1].x), Y(c.points[i - 1].y), X(c.points[i].x), Y(c.points[i].y),
                Rgb(0.12f, 0.47f, 0.71f), 2);
  canvas.text(8, 8, title, Rgb(0.0f), 2);
  canvas.text(8, h - 16, "max " + short_number(c.max_value), Rgb(0.0f), 2);
  return canvas.to_image();
}

}  // namespace

int run_lobe(const std::vector<std::string>& argv) {
  CommandLine args("lobe", "lobe: ", kLobeUsage);
  std::string material, scene_path, out;
  float theta = 45.0f;
  int size = 480;
  bool log_scale = false;
  args.text("--material", material, "JSON_OR_NAME", "The material (required; see above)");
  args.text("--scene", scene_path, "SCENE.json", "Looks --material up by name in this scene");
  args.number<double>("--theta", theta, "The incidence angle theta_i in degrees (required)",
                      [](double t) { return float(t) >= 0.0f && float(t) < 90.0f ? "" : "must lie in [0, 90)"; })
      ->type_name("DEG in [0, 90)");
  args.text("-o,--output", out, "OUT.svg|OUT.png", "The plot (required)");
  args.integer("--size", size, 64, 4096, "The image's width and height in pixels")->default_str("480");
  args.flag("--log", log_scale, "A logarithmic radius");
  if (!args.parse(argv)) return 0;
  const bool theta_given = args.given("--theta");
  if (material.empty()) args.fail("--material: missing (see radiant lobe --help)");
  if (out.empty()) args.fail("-o: missing output file (.svg or .png)");
  if (!theta_given) args.fail("--theta: missing incidence angle in degrees");
  const std::string ext = out.size() >= 4 ? out.substr(out.size() - 4) : "";
  if (ext != ".svg" && ext != ".png") args.fail("-o: the output must end in .svg or .png");

  // The output, checked before the scene's warnings are printed.
  std::vector<NamedPath> inputs;
  if (!scene_path.empty()) {
    inputs.push_back({"--scene", scene_path});
    for (const std::string& file : scene_input_files(parse_scene_file(scene_path)))
      inputs.push_back({"a file the scene reads", file});
  }
  const OutputFile target = prepare_outputs({{"-o", out}}, inputs).front();
  int index = 0;
  const Scene scene = material_scene(args, material, scene_path, &index);
  const Bsdf& bsdf = *scene.bsdfs[index];
  const std::string title = bsdf.name() + " theta_i " + short_number(theta);
  const LobeCurve curve = sample_lobe(bsdf, theta, log_scale);
  if (ext == ".svg") {
    write_text_output(target, svg_of(curve, title, size, log_scale));
  } else {
    write_image(png_of(curve, title, size), out);
  }
  std::printf("wrote %s (%s, theta_i %g deg, max f cos %.4g sr^-1)\n", out.c_str(), bsdf.name().c_str(), theta,
              curve.max_value);
  return 0;
}

}  // namespace radiant
