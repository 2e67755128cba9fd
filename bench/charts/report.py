#!/usr/bin/python3
"""Writes one static HTML page, docs/charts/report.html (images in
docs/charts/report/): for each report scene the reference, every estimator
at equal spp and the local approximations, each with its error heatmap on a
common scale, an image-comparison slider (reference against any of them),
and the charts from the other bench scripts.

  usage: report.py [--quick OUT_DIR]
--quick renders a small version (few spp, one scene) into OUT_DIR; the
headless-Chromium test uses it. Opening the page with #selftest runs a
check in the page itself (images loaded, slider moves) and writes the
result into <pre id="selftest">."""
import html
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/: common.py
from common import CHARTS, ROOT, compare, load_scene, render, work_dir, write_scene

ESTIMATORS = ["uniform", "cosine", "bsdf", "light", "mis", "auto"]


def to_png(exr, png, scene, spp):
    """A preview of an EXR: oiiotool when present, else a fresh render."""
    if shutil.which("oiiotool"):
        p = subprocess.run(["oiiotool", exr, "--ch", "R,G,B", "--colorconvert", "linear", "sRGB", "-o", png],
                           capture_output=True)
        if p.returncode == 0:
            return
    render(scene, png, "--spp", spp)


def scene_entries(name, scene, out, img_dir, spp, ref_spp, quick):
    ref = os.path.join(out, f"report_ref_{name}.exr")
    if not os.path.exists(ref):
        render(scene, ref, "--spp", ref_spp, "--estimator", "mis", "--sampler", "sobol", "--seed", 1234)
    to_png(ref, os.path.join(img_dir, f"{name}_reference.png"), scene, ref_spp)
    items = []
    methods = [(f"{e} {spp} spp", ["--estimator", e, "--spp", spp]) for e in ESTIMATORS]
    if not quick:
        # The classic modes light the scene with their built-in stand-ins for
        # extended lights (docs/shading_modes.md).
        methods += [(f"local model ({m} shading)", ["--shading", m, "--spp", 16]) for m in ("gouraud", "phong")]
    exrs = []
    for method in methods:
        label, flags = method[0], method[1]
        target = method[2] if len(method) > 2 else scene
        tag = label.replace(" ", "_").replace("(", "").replace(")", "")
        exr = os.path.join(out, f"report_{name}_{tag}.exr")
        png = os.path.join(img_dir, f"{name}_{tag}.png")
        t = render(target, exr, "--preview", png, *flags)
        exrs.append((label, tag, exr, png, t))
    # A common heatmap scale: the largest per-method 99th-ish error is not
    # available, so use the RMSE of the worst method times 3.
    errs = {tag: compare(exr, ref) for _, tag, exr, _, _ in exrs}
    scale = 3 * max(e["errors"]["overall"]["rmse"] for e in errs.values())
    for label, tag, exr, png, t in exrs:
        heat = os.path.join(img_dir, f"{name}_{tag}_heat.png")
        compare(exr, ref, "--heatmap", heat, "--heatmap-max", f"{scale:.6g}")
        e = errs[tag]["errors"]["overall"]
        items.append({"label": label, "img": os.path.basename(png), "heat": os.path.basename(heat), "time": t,
                      "rmse": e["rmse"], "rel_mse": e["rel_mse"]})
    return {"name": name, "reference": f"{name}_reference.png", "ref_spp": ref_spp, "items": items}


PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>radiant report</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; background: #fafafa; color: #222; }}
.grid {{ display: flex; flex-wrap: wrap; gap: 12px; }}
figure {{ margin: 0; background: white; padding: 6px; border: 1px solid #ddd; }}
figure img {{ width: 200px; image-rendering: pixelated; display: block; }}
figure img.heat {{ width: auto; height: 200px; }}
figcaption {{ font-size: 12px; max-width: 200px; }}
.slider {{ position: relative; width: 400px; height: 400px; }}
.slider img {{ position: absolute; top: 0; left: 0; width: 400px; height: 400px; image-rendering: pixelated; }}
.charts img {{ max-width: 100%; }}
</style></head><body>
<h1>radiant: references, estimators, approximations</h1>
<p>Each image is compared with the reference (RMSE, relative MSE; heatmaps share one scale per scene:
mean |a - b| over R, G, B). Time is rendering only. Regenerate with <code>bench/run_charts.sh</code>.</p>
{scenes}
<h2>Charts</h2>
<div class="charts">{charts}</div>
<pre id="selftest"></pre>
<script>
function setSlider(id, v) {{
  const s = document.getElementById(id + '-range');
  s.value = v;
  s.dispatchEvent(new Event('input'));
}}
document.querySelectorAll('.slider-block').forEach(function (block) {{
  const id = block.dataset.id;
  const range = document.getElementById(id + '-range');
  const top = document.getElementById(id + '-top');
  const pick = document.getElementById(id + '-pick');
  range.addEventListener('input', function () {{
    top.style.clipPath = 'inset(0 ' + (100 - range.value) + '% 0 0)';
  }});
  pick.addEventListener('change', function () {{ top.src = pick.value; }});
  range.dispatchEvent(new Event('input'));
}});
window.addEventListener('load', function () {{
  if (location.hash !== '#selftest') return;
  const imgs = Array.from(document.images);
  const ok = imgs.filter(function (i) {{ return i.complete && i.naturalWidth > 0; }}).length;
  const block = document.querySelector('.slider-block');
  const id = block.dataset.id;
  setSlider(id, 25);
  const clip = document.getElementById(id + '-top').style.clipPath;
  const moved = clip.indexOf('75%') >= 0;
  document.getElementById('selftest').textContent =
      'images ' + ok + '/' + imgs.length + (ok === imgs.length ? ' images-ok' : ' images-missing') +
      (moved ? ' slider-ok' : ' slider-stuck') + ' clip=' + clip;
}});
</script>
</body></html>
"""


def scene_html(s, img_prefix):
    e = html.escape
    first = s["items"][0]
    options = "".join(f'<option value="{img_prefix}{e(i["img"])}">{e(i["label"])}</option>' for i in s["items"])
    sid = "s-" + s["name"]
    figs = [f'<figure><img src="{img_prefix}{e(s["reference"])}" alt="reference">'
            f'<figcaption>reference (MIS, Sobol, {s["ref_spp"]} spp)</figcaption></figure>']
    for i in s["items"]:
        figs.append(f'<figure><img src="{img_prefix}{e(i["img"])}" alt="{e(i["label"])}">'
                    f'<img class="heat" src="{img_prefix}{e(i["heat"])}" alt="error of {e(i["label"])}">'
                    f'<figcaption>{e(i["label"])}: {i["time"]:.3f} s, RMSE {i["rmse"]:.4g}, '
                    f'rel. MSE {i["rel_mse"]:.3g}</figcaption></figure>')
    return (f'<h2>{e(s["name"])}</h2>'
            f'<div class="slider-block" data-id="{sid}"><p>Slider: left of the line '
            f'<select id="{sid}-pick">{options}</select>, right of it the reference.</p>'
            f'<div class="slider"><img src="{img_prefix}{e(s["reference"])}" alt="reference">'
            f'<img id="{sid}-top" src="{img_prefix}{e(first["img"])}" alt="compared image"></div>'
            f'<input id="{sid}-range" type="range" min="0" max="100" value="50" style="width:400px"></div>'
            f'<div class="grid">{"".join(figs)}</div>')


def main():
    quick = len(sys.argv) > 2 and sys.argv[1] == "--quick"
    if quick:
        page_dir = sys.argv[2]
        out = page_dir
    else:
        page_dir = CHARTS
        out = work_dir()
    img_dir = os.path.join(page_dir, "report")
    shutil.rmtree(img_dir, ignore_errors=True)  # only this script writes there
    os.makedirs(img_dir, exist_ok=True)
    scenes = []
    names = ["quad_occlusion"] if quick else ["quad_occlusion", "hdr_environment", "glossy_phong"]
    for name in names:
        path = os.path.join(ROOT, "scenes", "bench", name + ".json")
        if quick:
            s = load_scene(path)
            s["camera"]["resolution"] = [24, 24]
            s["shapes"] = [sh for sh in s["shapes"] if sh.get("file") is None]
            path = os.path.join(out, name + "_quick.json")
            write_scene(path, s)
        scenes.append(scene_entries(name, path, out, img_dir, 4 if quick else 16, 64 if quick else 1024, quick))
    charts = ""
    if not quick:
        for c in sorted(os.listdir(CHARTS)):
            if c.endswith(".png"):
                charts += f'<figure><img src="{html.escape(c)}" alt="{html.escape(c)}" style="width:auto;max-width:100%"><figcaption>{html.escape(c)}</figcaption></figure>'
    page = PAGE.format(scenes="".join(scene_html(s, "report/") for s in scenes), charts=charts)
    path = os.path.join(page_dir, "report.html")
    with open(path, "w") as f:
        f.write(page)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
