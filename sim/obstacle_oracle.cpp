#include "sim/obstacle_oracle.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::sim {

OracleCloud oracle_cloud(const WorldSnapshot& world, const std::vector<Eigen::Vector2d>& region, double spacing_m) {
  OracleCloud cloud;
  cloud.observed_region_m = region;
  if (region.size() < 3) return cloud;
  Eigen::AlignedBox2d view;
  for (const auto& v : region) view.extend(v);
  for (const auto& prism : world.prisms()) {
    if (!view.intersects(prism.bounds)) continue;
    const Eigen::AlignedBox2d box = view.intersection(prism.bounds);
    // Samples on a world-fixed lattice, so consecutive clouds agree.
    const double x0 = std::ceil(box.min().x() / spacing_m) * spacing_m;
    const double y0 = std::ceil(box.min().y() / spacing_m) * spacing_m;
    for (double x = x0; x <= box.max().x(); x += spacing_m) {
      for (double y = y0; y <= box.max().y(); y += spacing_m) {
        const Eigen::Vector2d p(x, y);
        if (!point_in_polygon(prism.vertices_m, p) || !point_in_polygon(region, p)) continue;
        cloud.points_m.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(-prism.height_m));
        cloud.cluster_ids.push_back(static_cast<std::uint32_t>(prism.obstacle));
      }
    }
  }
  return cloud;
}

}  // namespace tandem::sim
