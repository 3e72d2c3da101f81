// Inference bundles (`cdas export`): a folder that holds everything a consumer needs to run one
// trained model without LibTorch's archive format:
//   model.json            format, architecture (ModelSpec), output normalisation, source checkpoint
//   model.safetensors     the EMA weights and buffers, named as the module names them
//   tables.safetensors    the action table of the grid and the training noise schedule
//   reference.safetensors a seeded reference input (state, plan, step) and the model's output on it
// `load_model` accepts a bundle folder wherever it accepts a checkpoint.
#pragma once

#include <cstdint>
#include <string>

#include "models/factory.h"

namespace cdas {

constexpr const char* kBundleFormat = "cdas.bundle/1";

struct BundleSource {
  std::string checkpoint;  // where the weights came from ("" = untrained)
  std::int64_t step = 0;
  std::string dataset_json = "{}";
};

// Writes the bundle folder atomically (built beside it, then renamed into place).
void write_bundle(const std::string& dir, const PlanModel& model, const BundleSource& source,
                  std::uint64_t reference_seed = 0);

bool is_bundle(const std::string& path);

// For a spec read from a file (a bundle's model.json, a checkpoint): refuses it before its model is
// built when `weights_file` is too small to hold the weights it describes, and builds the model,
// a size the architecture cannot take becoming an InputError. `what` begins each message
// ("bundle 'dir': model.json's spec"), `holder` names the file ("model.safetensors").
void check_spec_fits(const ModelSpec& spec, const std::string& weights_file, const std::string& what,
                     const std::string& holder);
PlanModel make_model_from(const ModelSpec& spec, const std::string& where);
// Refuses an export target that is a file or a non-empty folder that is not a bundle (throws
// naming it); a missing folder, an empty one or an earlier bundle is fine.
void check_bundle_target(const std::string& dir);

// Rebuilds the model from model.json and loads model.safetensors, frozen for inference. Throws
// std::runtime_error naming the bundle for a corrupt file, another family, or a tensor whose
// name or shape the architecture does not have.
PlanModel load_bundle(const std::string& dir, const std::string& expected_family);

// Runs the bundle's model on its reference input; returns the largest absolute difference from
// the stored output.
double bundle_reference_error(const std::string& dir);

}  // namespace cdas
