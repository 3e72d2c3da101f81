// Small model specs shared by the LibTorch tests.
#pragma once

#include <string>

#include "models/factory.h"

namespace cdas::test_util {

inline ModelSpec tiny_spec(const std::string& family, const std::string& arch, int rows, int cols, int H,
                           int gat_layers = 2) {
  ModelSpec s;
  s.family = family;
  s.arch = arch;
  s.rows = rows;
  s.cols = cols;
  s.horizon = H;
  s.unet.width = 8;
  s.unet.multipliers = {1, 2};
  s.unet.time_dim = 8;
  s.unet.state_dim = 8;
  s.unet.groups = 4;
  s.gat.dim = 8;
  s.gat.heads = 2;
  s.gat.layers = gat_layers;
  s.diffusion_steps = 16;
  return s;
}

}  // namespace cdas::test_util
