#include <radiant/error.h>
#include <radiant/sampler.h>

#include <algorithm>

#include "samplers/independent.h"
#include "samplers/sobol.h"
#include "samplers/stratified.h"

namespace radiant {

int effective_replicates(SamplerType type, int replicates) {
  return type == SamplerType::Independent ? 1 : std::max(1, replicates);
}

std::unique_ptr<Sampler> make_sampler(SamplerType type, int spp, uint64_t seed, int replicates) {
  replicates = effective_replicates(type, replicates);
  switch (type) {
    case SamplerType::Independent: return std::make_unique<IndependentSampler>(seed);
    case SamplerType::Stratified: return std::make_unique<StratifiedSampler>(spp, seed, replicates);
    case SamplerType::Sobol: return std::make_unique<SobolSampler>(seed, replicates);
  }
  return nullptr;
}

SamplerType parse_sampler_type(const std::string& name) {
  if (name == "independent") return SamplerType::Independent;
  if (name == "stratified") return SamplerType::Stratified;
  if (name == "sobol") return SamplerType::Sobol;
  throw InputError("unknown sampler '" + name + "' (expected independent, stratified or sobol)");
}

std::vector<std::string> sampler_type_names() { return {"independent", "stratified", "sobol"}; }

std::string to_string(SamplerType type) {
  switch (type) {
    case SamplerType::Independent: return "independent";
    case SamplerType::Stratified: return "stratified";
    case SamplerType::Sobol: return "sobol";
  }
  return "?";
}

}  // namespace radiant
