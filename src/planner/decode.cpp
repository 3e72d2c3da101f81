#include "planner/decode.h"

#include <map>

namespace cdas {

ActionDecoder::ActionDecoder(const ActionTable& actions) : actions_(actions) {
  const int n = actions.grid().cells(), A = actions.size();
  std::map<std::vector<float>, int> index;
  std::vector<std::vector<float>> unique;
  action_masks_ = torch::empty({A, n});
  for (int a = 0; a < A; ++a) {
    auto m = actions.mask(a);
    for (float& x : m) x = 2.0f * x - 1.0f;
    std::copy(m.begin(), m.end(), action_masks_[a].data_ptr<float>());
    auto it = index.find(m);
    if (it == index.end()) {
      it = index.emplace(m, static_cast<int>(unique.size())).first;
      unique.push_back(m);
      members_.emplace_back();
    }
    members_[static_cast<size_t>(it->second)].push_back(a);
  }
  unique_masks_ = torch::empty({static_cast<int64_t>(unique.size()), n});
  for (size_t g = 0; g < unique.size(); ++g) std::copy(unique[g].begin(), unique[g].end(), unique_masks_[int64_t(g)].data_ptr<float>());
}

void ActionDecoder::decode(const torch::Tensor& frames, int position, std::vector<int>& out,
                           std::vector<double>& travel) const {
  const int64_t N = frames.size(0), H = frames.size(1), n = actions_.grid().cells();
  auto f = frames.to(torch::kCPU, torch::kFloat32).reshape({N * H, n});
  auto best = torch::matmul(f, unique_masks_.t()).argmax(1).contiguous();  // [N*H]
  const int64_t* g = best.data_ptr<int64_t>();
  out.resize(static_cast<size_t>(N * H));
  travel.assign(static_cast<size_t>(N), 0.0);
  const Grid& grid = actions_.grid();
  for (int64_t p = 0; p < N; ++p) {
    int pos = position;
    for (int64_t h = 0; h < H; ++h) {
      const auto& cand = members_[static_cast<size_t>(g[p * H + h])];
      int pick = cand[0];
      double best_d = grid.distance(pos, actions_.action(pick).cell);
      for (size_t k = 1; k < cand.size(); ++k) {
        const double d = grid.distance(pos, actions_.action(cand[k]).cell);
        if (d < best_d) {
          best_d = d;
          pick = cand[k];
        }
      }
      out[static_cast<size_t>(p * H + h)] = pick;
      travel[static_cast<size_t>(p)] += best_d;
      pos = actions_.action(pick).cell;
    }
  }
}

torch::Tensor ActionDecoder::frames_of(const std::vector<int>& actions, int n_plans, int horizon) const {
  std::vector<int64_t> ids(actions.begin(), actions.end());
  auto idx = torch::tensor(ids, torch::kInt64);
  return action_masks_.index_select(0, idx).view({n_plans, horizon, actions_.grid().rows, actions_.grid().cols});
}

}  // namespace cdas
