#include "trainers/model_spec.h"

#include "sim/actions.h"
#include "trainers/train_config.h"

namespace cdas {

ModelSpec spec_from_config(const TrainLayerConfig& c, int rows, int cols, double sigma) {
  ModelSpec s;
  s.family = c.train.model;
  s.arch = c.train.model == "distance" ? "gat"
           : c.train.model == "iql"    ? "mlp"
           : c.train.model == "return" ? c.model.return_arch
                                       : "unet";  // trajectory, diffuser, diffuser_value
  s.horizon = c.windows.horizon;
  s.rows = rows;
  s.cols = cols;
  s.fov_depth = c.sensing.fov_depth;
  s.sigma = sigma;
  s.diffusion_steps = c.diffusion.steps;
  s.schedule = c.diffusion.schedule;
  s.clip = c.diffusion.clip;
  if (c.train.model == "trajectory") {
    s.prediction = c.diffusion.prediction;
    s.state = c.model.state;
  } else if (c.train.model == "return" && c.model.state == "belief_position_gain") {
    if (s.arch != "gat")
      throw ConfigError(c.source + ": key 'model.state': belief_position_gain trains a return model with model.return_arch gat, not " +
                        s.arch);
    s.state = c.model.state;
  } else if (c.model.state != "belief") {
    throw ConfigError(c.source + ": key 'model.state': " + c.model.state + " is for train.model trajectory" +
                      (c.model.state == "belief_position_gain" ? std::string(" or return") : std::string()) +
                      ", this trains " + c.train.model + " (use belief)");
  }
  if (c.train.model == "diffuser" || c.train.model == "diffuser_value") s.frame_channels = 3;
  if (c.train.model == "iql") {
    s.actions = ActionTable(Grid{rows, cols}, c.sensing.fov_depth).size();
    s.mlp = c.iql.hidden;
  }
  s.unet = c.model.unet;
  s.gat = c.model.gat;
  return s;
}

}  // namespace cdas
