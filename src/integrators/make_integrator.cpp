#include <radiant/error.h>
#include <radiant/integrator.h>

#include "integrators/analytic.h"
#include "integrators/direct.h"

namespace radiant {

std::unique_ptr<Integrator> make_integrator(const Scene& scene, const RenderOptions& options) {
  if (options.estimator == Estimator::Analytic) {
    return std::make_unique<AnalyticIntegrator>(scene, options);
  }
  if (options.shading != ShadingMode::Reference) {
    throw InputError("shading mode '" + to_string(options.shading) + "' is not available yet");
  }
  return std::make_unique<DirectIntegrator>(scene, options);
}

}  // namespace radiant
