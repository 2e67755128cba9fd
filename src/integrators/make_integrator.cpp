#include <radiant/error.h>
#include <radiant/integrator.h>

#include "integrators/analytic.h"
#include "integrators/classic.h"
#include "integrators/direct.h"

namespace radiant {

std::unique_ptr<Integrator> make_integrator(const Scene& scene, const RenderOptions& options) {
  // The classic local models (flat, gouraud, phong, toon) know only delta
  // lights and the ambient term, so the estimator does not matter to them.
  if (options.shading != ShadingMode::Reference) return std::make_unique<ClassicIntegrator>(scene, options);
  if (options.estimator == Estimator::Analytic) {
    return std::make_unique<AnalyticIntegrator>(scene, options);
  }
  return std::make_unique<DirectIntegrator>(scene, options);
}

}  // namespace radiant
