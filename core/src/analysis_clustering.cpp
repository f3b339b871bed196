// Grip clustering in region space (thesis 5.6, Table 5.1 bottom, figure 5.7).
#include <algorithm>
#include <cstdlib>
#include <numeric>

#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

namespace {

// Squared norm of the wrapped difference of two triplets in a given order of b.
int wrappedNorm2(const std::array<int, 3>& a, const std::array<int, 3>& b, int n) {
  int sum = 0;
  for (int k = 0; k < 3; ++k) {
    int d = std::abs(a[k] - b[k]);
    if (n > 0) d = std::min(d, n - d);  // the contour is closed: region n-1 touches region 0
    sum += d * d;
  }
  return sum;
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

bool regionNeighbours(const std::array<int, 3>& a, const std::array<int, 3>& b, int num_regions,
                      bool permute) {
  // Integer triplets: norm <= sqrt(2) <=> squared norm <= 2 (the 3x3x3 cube minus its corners).
  if (!permute) return wrappedNorm2(a, b, num_regions) <= 2;
  std::array<int, 3> q = b;
  std::sort(q.begin(), q.end());
  do {
    if (wrappedNorm2(a, q, num_regions) <= 2) return true;
  } while (std::next_permutation(q.begin(), q.end()));
  return false;
}

ClusterResult clusterTriplets(const std::vector<std::array<int, 3>>& triplets,
                              const std::vector<double>& quality, int num_regions, bool permute) {
  GRIPSIM_DEMAND(triplets.size() == quality.size());
  const int n = int(triplets.size());
  ClusterResult out;
  out.local_minimum.assign(n, true);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!regionNeighbours(triplets[i], triplets[j], num_regions, permute)) continue;
      parent[findRoot(parent, i)] = findRoot(parent, j);
      // The better of two neighbours (lower quality, then earlier) is not beaten by the other.
      if (quality[j] < quality[i]) out.local_minimum[i] = false;
      else out.local_minimum[j] = false;
    }
  }
  out.cluster.assign(n, -1);
  std::vector<int> index_of_root(n, -1);
  for (int i = 0; i < n; ++i) {
    const int root = findRoot(parent, i);
    if (index_of_root[root] < 0) index_of_root[root] = out.num_clusters++;
    out.cluster[i] = index_of_root[root];
  }
  out.num_minima = int(std::count(out.local_minimum.begin(), out.local_minimum.end(), true));
  out.minima_percent = n > 0 ? 100.0 * out.num_minima / n : 0.0;
  return out;
}

ClusterResult clusterGrasps(const Ranking& r) {
  std::vector<std::array<int, 3>> triplets;
  std::vector<double> quality;
  std::vector<int> ids;
  for (int id : r.grasp_order) {
    if (r.grasps[id].config_ids.empty()) continue;  // never executed, not ranked in the thesis
    triplets.push_back(r.grasps[id].grasp.regions);
    quality.push_back(r.grasps[id].quality);
    ids.push_back(id);
  }
  ClusterResult c = clusterTriplets(triplets, quality, int(r.regions.size()), true);
  c.ids = std::move(ids);
  return c;
}

ClusterResult clusterConfigurations(const Ranking& r) {
  std::vector<std::array<int, 3>> triplets;
  std::vector<double> quality;
  for (int id : r.config_order) {
    triplets.push_back(r.configs[id].config.regions);
    quality.push_back(r.configs[id].quality);
  }
  ClusterResult c = clusterTriplets(triplets, quality, int(r.regions.size()), false);
  c.ids = r.config_order;
  return c;
}

}  // namespace gripsim
