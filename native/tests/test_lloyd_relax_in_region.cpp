#include "livecanvas/lloyd_relax_in_region.h"
#include "livecanvas/deterministic_random.h"
#include "livecanvas/resample_loop.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

// Smallest distance between two sites: Lloyd relaxation spreads clustered sites apart.
double closest_pair(const Loop& s) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < s.rows(); ++i)
    for (Eigen::Index j = i + 1; j < s.rows(); ++j) best = std::min(best, (s.row(i) - s.row(j)).norm());
  return best;
}

}  // namespace

TEST(LloydRelaxInRegion, BoundaryDisksAreForbidden) {
  LloydData data;
  lloyd_precompute({resample_loop(rectangle(0, 0, 10, 10), 1.0)}, 1000, data);
  EXPECT_EQ(data.boundary.rows(), 40);
  EXPECT_EQ(data.segments.rows(), 40);
  EXPECT_EQ(data.unprotected_segments, 0);
  EXPECT_TRUE(lloyd_point_forbidden(data, 0.5, 0.1));   // in the disk of segment (0,0)–(1,0)
  EXPECT_FALSE(lloyd_point_forbidden(data, 0.5, 0.6));  // just outside it (radius 0.5)
  EXPECT_FALSE(lloyd_point_forbidden(data, 5.0, 5.0));
}

TEST(LloydRelaxInRegion, RelaxationLowersTheEnergyAndKeepsSitesInside) {
  LloydData data;
  lloyd_precompute({resample_loop(rectangle(0, 0, 10, 10), 1.0)}, 1000, data);
  // 60 sites crowded into the square's lower-left quarter.
  DeterministicRandom r(2);
  Loop sites(60, 2);
  for (Eigen::Index i = 0; i < sites.rows(); ++i) sites.row(i) << r.uniform(1.0, 5.0), r.uniform(1.0, 5.0);
  const double crowded = closest_pair(sites);
  const LloydReport report = lloyd_solve(data, 50, sites);
  ASSERT_GE(report.energy.size(), 2u);
  EXPECT_EQ(static_cast<int>(report.energy.size()), report.iterations);
  EXPECT_LT(report.energy.back(), 0.5 * report.energy.front());
  for (std::size_t k = 1; k < report.energy.size(); ++k) EXPECT_LE(report.energy[k], report.energy[k - 1] * (1 + 1e-9)) << k;
  for (Eigen::Index i = 0; i < sites.rows(); ++i) {
    EXPECT_TRUE(sites(i, 0) > 0 && sites(i, 0) < 10 && sites(i, 1) > 0 && sites(i, 1) < 10) << i;
    EXPECT_FALSE(lloyd_point_forbidden(data, sites(i, 0), sites(i, 1))) << i;
  }
  // Spread over the whole square: 100 area units for 60 + 40 sites, about 1 apart.
  EXPECT_GT(closest_pair(sites), 2 * crowded);
  EXPECT_GT(sites.col(0).maxCoeff(), 8.0);
  EXPECT_GT(sites.col(1).maxCoeff(), 8.0);
}

TEST(LloydRelaxInRegion, ZeroIterationsMoveNothingAndNegativeThrows) {
  LloydData data;
  lloyd_precompute({resample_loop(rectangle(0, 0, 4, 4), 1.0)}, 100, data);
  Loop sites(2, 2);
  sites << 1.5, 1.5, 2.5, 2.5;
  const Loop before = sites;
  lloyd_solve(data, 0, sites);
  EXPECT_EQ(sites, before);
  EXPECT_THROW(lloyd_solve(data, -1, sites), std::invalid_argument);
}
