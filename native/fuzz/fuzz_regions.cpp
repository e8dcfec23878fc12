// Region validation, repair, meshing, Boolean operations and lassos (filled_region) on
// arbitrary loops: 1–3 loops of 0–40 points each, then each operation with bytes' settings.
#include "fuzz_input.h"
#include "livecanvas/filled_region.h"
#include "livecanvas/mesh_region.h"
#include "livecanvas/region_boolean.h"
#include "livecanvas/validate_region.h"

using namespace livecanvas;

namespace {

Region region(fuzz::Input& in) {
  Region r(static_cast<std::size_t>(in.range(0, 3)));
  for (auto& loop : r) loop = in.points(in.range(0, 40));
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const int what = in.range(0, 4);
  const Region a = region(in);
  switch (what) {
    case 0:
      fuzz::expect_clean([&] { validate_region(a); });
      fuzz::expect_clean([&] { validate_region(repair_region(a)); });
      break;
    case 1: {
      MeshRegionSettings s;
      s.vertex_budget = in.range(-2, 400);
      s.density = in.number(4.0);
      s.lloyd_iterations = in.range(-1, 4);
      s.seed = in.byte();
      s.edge_length = in.flag() ? in.number(1.0) : 0.0;
      s.repair = in.flag();
      s.boundary = in.flag() ? BoundaryMode::Uniform : BoundaryMode::Exact;
      fuzz::expect_clean([&] { mesh_region(a, s); });
      break;
    }
    case 2: {
      const Region b = region(in);
      const BooleanOperation op = static_cast<BooleanOperation>(in.range(0, 2));
      fuzz::expect_clean([&] { region_boolean(a, b, op); });
      break;
    }
    default: {
      const FillRule rule = in.flag() ? FillRule::EvenOdd : FillRule::NonZero;
      const double tolerance = in.flag() ? in.number(1.0) : 0.0;
      fuzz::expect_clean([&] { filled_region(a, rule, tolerance); });
      break;
    }
  }
  return 0;
}
