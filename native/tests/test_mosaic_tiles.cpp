#include "livecanvas/mosaic_tiles.h"

#include "livecanvas/deterministic_random.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace livecanvas;

namespace {

using Rgba = std::array<float, 4>;

constexpr int kSize = 256;
constexpr double kCx = 128.0, kCy = 128.0, kRadius = 80.0;
// Luminances 0.78 and 0.11: the disc's outline is a clear edge at the default threshold.
constexpr Rgba kDisc = {0.9f, 0.8f, 0.2f, 1.0f};
constexpr Rgba kBackground = {0.05f, 0.1f, 0.4f, 1.0f};

// #H by #W by 4 row-major, row 0 at the bottom: a disc of kDisc on kBackground, decided at
// pixel centres (a hard step, so any mixed cell colour comes from a cell straddling it).
std::vector<float> disc_image(int w = kSize, int h = kSize) {
  std::vector<float> rgba(static_cast<std::size_t>(w) * h * 4);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const bool inside = std::hypot(i + 0.5 - kCx, j + 0.5 - kCy) < kRadius;
      const Rgba& c = inside ? kDisc : kBackground;
      std::copy(c.begin(), c.end(), rgba.begin() + 4 * (static_cast<std::size_t>(j) * w + i));
    }
  }
  return rgba;
}

std::vector<float> flat_image(int w, int h, const Rgba& c) {
  std::vector<float> rgba(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t p = 0; p < rgba.size(); p += 4) std::copy(c.begin(), c.end(), rgba.begin() + p);
  return rgba;
}

MosaicTiles disc_mosaic(const MosaicSettings& s = {}) {
  const std::vector<float> img = disc_image();
  return mosaic_tiles(img.data(), kSize, kSize, nullptr, s);
}

// |a − b| for square tiles: the difference of two angles modulo 90°, in [0, 45°], in degrees.
double square_angle_difference(double a, double b) {
  const double quarter = M_PI / 2.0;
  double d = std::fmod(a - b, quarter);
  if (d < 0.0) d += quarter;
  return std::min(d, quarter - d) * 180.0 / M_PI;
}

// The boundary tangent of the disc at the direction of point k.
double tangent_angle(const MosaicTiles& t, Eigen::Index k) {
  return std::atan2(t.centers(k, 1) - kCy, t.centers(k, 0) - kCx) + M_PI / 2.0;
}

double distance_to_boundary(const MosaicTiles& t, Eigen::Index k) {
  return std::abs(std::hypot(t.centers(k, 0) - kCx, t.centers(k, 1) - kCy) - kRadius);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<double> nearest_neighbour_distances(const Points2& p) {
  std::vector<double> d(static_cast<std::size_t>(p.rows()), std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (Eigen::Index j = 0; j < p.rows(); ++j)
      if (i != j) d[static_cast<std::size_t>(i)] = std::min(d[static_cast<std::size_t>(i)], (p.row(i) - p.row(j)).norm());
  return d;
}

double colour_distance(const MosaicTiles& t, Eigen::Index k, const Rgba& c) {
  double d = 0.0;
  for (int ch = 0; ch < 4; ++ch) d = std::max(d, std::abs(static_cast<double>(t.colors(k, ch)) - c[ch]));
  return d;
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(*a.data()) * a.size()) == 0;
}

using livecanvas::test::invalid_argument_message;

}  // namespace

TEST(MosaicTiles, TilesNearTheOutlineFollowIt) {
  const MosaicSettings s;
  const MosaicTiles t = disc_mosaic(s);
  double sum = 0.0, random_sum = 0.0;
  int near = 0;
  DeterministicRandom rng(7);
  for (Eigen::Index k = 0; k < t.centers.rows(); ++k) {
    if (distance_to_boundary(t, k) > 1.5 * s.tile_size) continue;
    ++near;
    sum += square_angle_difference(t.angles(k), tangent_angle(t, k));
    random_sum += square_angle_difference(2.0 * M_PI * rng.uniform(), tangent_angle(t, k));
  }
  // Both sides of a circumference of about 500 px, at most 3 tile sizes wide.
  ASSERT_GT(near, 60);
  const double mean = sum / near, random_mean = random_sum / near;
  EXPECT_LT(mean, 10.0);
  // The check means something: random angles are off by 22.5° on average.
  EXPECT_GT(random_mean, 15.0);
}

TEST(MosaicTiles, BackgroundWithoutEdgesIsAnAxisAlignedGrid) {
  const Rgba grey = {0.5f, 0.5f, 0.5f, 1.0f};
  const std::vector<float> img = flat_image(128, 96, grey);
  const MosaicTiles t = mosaic_tiles(img.data(), 128, 96, nullptr, {});
  ASSERT_GT(t.centers.rows(), 0);
  for (Eigen::Index k = 0; k < t.centers.rows(); ++k) {
    EXPECT_EQ(t.angles(k), 0.0);
    EXPECT_LT(colour_distance(t, k, grey), 1e-6);
  }
}

TEST(MosaicTiles, CentresAndCellsStayOffTheOutline) {
  const MosaicSettings s;
  const std::vector<float> img = disc_image();
  const std::vector<std::uint8_t> edges = mosaic_edge_pixels(img.data(), kSize, kSize, nullptr, s.edge_threshold);
  std::vector<Eigen::Vector2d> edge_centres;
  for (int j = 0; j < kSize; ++j) {
    for (int i = 0; i < kSize; ++i) {
      if (!edges[static_cast<std::size_t>(j) * kSize + i]) continue;
      edge_centres.emplace_back(i + 0.5, j + 0.5);
      // The edges are the outline, not noise: within the blur and Sobel support of it.
      EXPECT_LT(std::abs(std::hypot(i + 0.5 - kCx, j + 0.5 - kCy) - kRadius), 3.5) << i << ", " << j;
    }
  }
  // A closed band around the whole circumference.
  ASSERT_GT(edge_centres.size(), 2u * 500u);

  const MosaicTiles t = mosaic_tiles(img.data(), kSize, kSize, nullptr, s);
  ASSERT_GT(t.centers.rows(), 0);
  for (Eigen::Index k = 0; k < t.centers.rows(); ++k) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& e : edge_centres) nearest = std::min(nearest, (t.centers.row(k).transpose() - e).norm());
    EXPECT_GE(nearest, s.tile_size / 2.0 - 0.5) << "tile " << k << " at " << t.centers.row(k);
    // A cell straddling the outline would mix the two colours.
    EXPECT_LT(std::min(colour_distance(t, k, kDisc), colour_distance(t, k, kBackground)), 0.05)
        << "tile " << k << " at " << t.centers.row(k) << " has colour " << t.colors.row(k);
  }
}

TEST(MosaicTiles, CellsDoNotReachAcrossAThinLine) {
  // A dark open line, 6 px wide, thinner than a tile: the background tiles on either side are
  // nearer its pixels than any tile could be inside it, yet must not take them.
  const int w = 256, h = 160;
  const Rgba line = {0.02f, 0.02f, 0.05f, 1.0f}, paper = {0.9f, 0.85f, 0.7f, 1.0f};
  std::vector<float> img(static_cast<std::size_t>(w) * h * 4);
  const Eigen::Vector2d a(40.0, 30.0), b(216.0, 120.0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const Eigen::Vector2d p(i + 0.5, j + 0.5);
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const Rgba& c = (p - (a + t * (b - a))).norm() < 3.0 ? line : paper;
      std::copy(c.begin(), c.end(), img.begin() + 4 * (static_cast<std::size_t>(j) * w + i));
    }
  }
  const MosaicTiles t = mosaic_tiles(img.data(), w, h, nullptr, {});
  ASSERT_GT(t.centers.rows(), 0);
  for (Eigen::Index k = 0; k < t.centers.rows(); ++k) {
    EXPECT_LT(std::min(colour_distance(t, k, line), colour_distance(t, k, paper)), 0.05)
        << "tile " << k << " at " << t.centers.row(k) << " has colour " << t.colors.row(k);
  }
}

TEST(MosaicTiles, TilesAreSpacedByTheTileSize) {
  for (double size : {8.0, 12.0}) {
    MosaicSettings s;
    s.tile_size = size;
    const MosaicTiles t = disc_mosaic(s);
    const double expected_count = kSize * kSize / (size * size);
    EXPECT_NEAR(static_cast<double>(t.centers.rows()), expected_count, 0.25 * expected_count) << size;
    EXPECT_NEAR(median(nearest_neighbour_distances(t.centers)), size, 0.2 * size) << size;
  }
}

TEST(MosaicTiles, MaskKeepsTilesInside) {
  const std::vector<float> img = disc_image();
  std::vector<float> mask(static_cast<std::size_t>(kSize) * kSize, 0.0f);
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize / 2; ++i) mask[static_cast<std::size_t>(j) * kSize + i] = 1.0f;
  const MosaicSettings s;
  const MosaicTiles t = mosaic_tiles(img.data(), kSize, kSize, mask.data(), s);
  ASSERT_GT(t.centers.rows(), 0);
  for (Eigen::Index k = 0; k < t.centers.rows(); ++k) EXPECT_LT(t.centers(k, 0), kSize / 2.0) << k;
  const double expected_count = kSize * kSize / 2.0 / (s.tile_size * s.tile_size);
  EXPECT_NEAR(static_cast<double>(t.centers.rows()), expected_count, 0.25 * expected_count);

  // A mask that allows nothing gives no tiles, not an error.
  const std::vector<float> none(mask.size(), 0.0f);
  EXPECT_EQ(mosaic_tiles(img.data(), kSize, kSize, none.data(), s).centers.rows(), 0);
}

TEST(MosaicTiles, SameInputsSameBitsOtherSeedOtherTiles) {
  MosaicSettings s;
  const MosaicTiles a = disc_mosaic(s), b = disc_mosaic(s);
  EXPECT_TRUE(same_bits(a.centers, b.centers));
  EXPECT_TRUE(same_bits(a.angles, b.angles));
  EXPECT_TRUE(same_bits(a.colors, b.colors));
  EXPECT_TRUE(same_bits(a.energy, b.energy));
  s.seed = 2;
  const MosaicTiles c = disc_mosaic(s);
  EXPECT_FALSE(same_bits(a.centers, c.centers));
}

TEST(MosaicTiles, RelaxationLowersTheEnergy) {
  MosaicSettings s;
  s.iterations = 20;
  const MosaicTiles t = disc_mosaic(s);
  ASSERT_EQ(t.energy.size(), 21u);
  EXPECT_LT(t.energy.back(), 0.8 * t.energy.front());
  for (double e : t.energy) EXPECT_GT(e, 0.0);
}

TEST(MosaicTiles, RejectsBadInput) {
  const std::vector<float> img = disc_image(16, 16);
  MosaicSettings s;
  auto run = [&](const float* ref, int w, int h, const float* mask, const MosaicSettings& settings) {
    return invalid_argument_message([&] { mosaic_tiles(ref, w, h, mask, settings); });
  };
  std::vector<float> nan_pixel = img;
  nan_pixel[4 * 37 + 1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(run(nan_pixel.data(), 16, 16, nullptr, s).find("finite"), std::string::npos);
  std::vector<float> bad_alpha = img;
  bad_alpha[4 * 5 + 3] = 2.0f;
  EXPECT_NE(run(bad_alpha.data(), 16, 16, nullptr, s).find("alpha"), std::string::npos);
  std::vector<float> nan_mask(16 * 16, 1.0f);
  nan_mask[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(run(img.data(), 16, 16, nan_mask.data(), s).find("mask"), std::string::npos);
  EXPECT_NE(run(img.data(), 0, 16, nullptr, s).find("at least 1 by 1"), std::string::npos);
  EXPECT_NE(run(nullptr, 16, 16, nullptr, s).find("null"), std::string::npos);
  for (double size : {0.0, -3.0, std::numeric_limits<double>::quiet_NaN()}) {
    MosaicSettings bad = s;
    bad.tile_size = size;
    EXPECT_NE(run(img.data(), 16, 16, nullptr, bad).find("tile_size"), std::string::npos) << size;
  }
  MosaicSettings too_big = s;
  too_big.tile_size = 17.0;
  EXPECT_NE(run(img.data(), 16, 16, nullptr, too_big).find("larger than"), std::string::npos);
  MosaicSettings bad_iterations = s;
  bad_iterations.iterations = -1;
  EXPECT_NE(run(img.data(), 16, 16, nullptr, bad_iterations).find("iterations"), std::string::npos);
  MosaicSettings bad_threshold = s;
  bad_threshold.edge_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(run(img.data(), 16, 16, nullptr, bad_threshold).find("edge_threshold"), std::string::npos);
  // A tile as large as the image is fine.
  MosaicSettings whole = s;
  whole.tile_size = 16.0;
  EXPECT_NO_THROW(mosaic_tiles(img.data(), 16, 16, nullptr, whole));
}

namespace {

// Wavy bands and a ring: edges that curl, so that labels must spread around their ends and the
// sweeps take more than one round to settle.
std::vector<float> wavy_image(int w, int h) {
  std::vector<float> rgba(static_cast<std::size_t>(w) * h * 4);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) / w, y = (j + 0.5) / h;
      const bool band = std::sin(17.0 * x) + std::cos(13.0 * y) > 0.3;
      const bool ring = std::abs(std::hypot(x - 0.5, y - 0.5) - 0.3) < 0.02;
      float* px = rgba.data() + 4 * (static_cast<std::size_t>(j) * w + i);
      px[0] = band ? 1.0f : 0.0f;
      px[1] = ring ? 1.0f : 0.0f;
      px[2] = 0.3f;
      px[3] = 1.0f;
    }
  }
  return rgba;
}

// FNV-1a over the bits of every output.
std::uint64_t bits_hash(const MosaicTiles& t) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](const void* data, std::size_t bytes) {
    for (std::size_t b = 0; b < bytes; ++b) h = (h ^ static_cast<const unsigned char*>(data)[b]) * 1099511628211ull;
  };
  add(t.centers.data(), sizeof(double) * t.centers.size());
  add(t.angles.data(), sizeof(double) * t.angles.size());
  add(t.colors.data(), sizeof(float) * t.colors.size());
  add(t.energy.data(), sizeof(double) * t.energy.size());
  return h;
}

}  // namespace

TEST(MosaicTiles, SameBitsOnAnyThreadCountAndAsTheSweepsRunInFull) {
  constexpr int kW = 256, kH = 256;
  const std::vector<float> img = wavy_image(kW, kH);
  MosaicSettings s;
  // Tiles as wide as the bands: here a second round of sweeps changes cells (one round is seen
  // to give other tiles).
  s.tile_size = 20.0;
  s.iterations = 8;
  s.threads = 1;
  const MosaicTiles one = mosaic_tiles(img.data(), kW, kH, nullptr, s);
  // Recorded from the build that ran every round of sweeps until one changed nothing (before
  // the read-only check that skips that last round): the tiles, angles, colours and energies.
  EXPECT_EQ(bits_hash(one), 0x3c1ae5629f805b45ull) << std::hex << bits_hash(one);
  for (int threads : {2, 3, 7, 0}) {
    s.threads = threads;
    const MosaicTiles t = mosaic_tiles(img.data(), kW, kH, nullptr, s);
    EXPECT_EQ(bits_hash(t), bits_hash(one)) << threads;
  }
  MosaicSettings bad = s;
  bad.threads = -1;
  EXPECT_NE(invalid_argument_message([&] { mosaic_tiles(img.data(), kW, kH, nullptr, bad); }).find("threads must be >= 0"),
            std::string::npos);
}
