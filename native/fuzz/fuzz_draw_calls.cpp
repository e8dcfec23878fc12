// Every draw call on a small frame with arbitrary primitives: dots, lines, stamps, strokes,
// filled faces and compositing — extreme sizes, zero and many primitives, off-frame and
// non-finite coordinates, odd colours and thread counts.
#include "fuzz_input.h"
#include "livecanvas/composite_faces.h"
#include "livecanvas/composite_over.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/draw_lines.h"
#include "livecanvas/draw_stamps.h"
#include "livecanvas/draw_strokes.h"

#include <vector>

using namespace livecanvas;

namespace {

using Colors = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

Colors colours(fuzz::Input& in, int n) {
  Colors c(n, 4);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) c(i, k) = in.byte() < 250 ? in.unit() : static_cast<float>(in.number(1e3));
  return c;
}

Eigen::VectorXd sizes(fuzz::Input& in, int n, double scale) {
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s(i) = in.number(scale);
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const int w = in.range(0, 48), h = in.range(0, 48);
  std::vector<float> pixels(static_cast<std::size_t>(w) * h * 4 + 4, 0.25f);
  Frame frame{w, h, pixels.data()};
  DrawSettings settings;
  settings.threads = in.range(-1, 3);
  const int n = in.range(0, 24);
  const double reach = in.flag() ? 64.0 : 1e4;  // on the frame, or far off and huge
  switch (in.range(0, 5)) {
    case 0: {
      const bool blank = in.flag();
      fuzz::expect_clean([&] { draw_dots(in.points(n, reach), sizes(in, n, 40.0), colours(in, n), settings, frame, blank); });
      break;
    }
    case 1: {
      const Points2 a = in.points(n, reach), b = in.points(n, reach);
      const bool blank = in.flag();
      fuzz::expect_clean([&] { draw_lines(a, b, sizes(in, n, 20.0), colours(in, n), settings, frame, blank); });
      break;
    }
    case 2: {
      const int side = in.range(0, 9);
      std::vector<float> texels(static_cast<std::size_t>(side) * side * 4);
      for (auto& t : texels) t = in.unit();
      std::vector<MipTexture> textures;
      fuzz::expect_clean([&] { textures.push_back(build_mipmaps(texture_from_pixels(texels.data(), side, side, in.flag()))); });
      const Points2 centres = in.points(n, reach);
      Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> axes(n, 4);
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k) axes(i, k) = in.number(in.flag() ? 40.0 : 1e8);
      Eigen::VectorXi index(n);
      for (int i = 0; i < n; ++i) index(i) = in.range(-1, 1);
      const bool blank = in.flag();
      fuzz::expect_clean([&] { draw_stamps(centres, axes, colours(in, n), index, textures, settings, frame, blank); });
      break;
    }
    case 3: {
      Strokes s;
      s.points = in.points(n, reach);
      s.widths = sizes(in, n, 20.0);
      const int strokes = in.range(0, 4);
      s.first.push_back(0);
      for (int k = 0; k < strokes; ++k) s.first.push_back(in.range(-1, n + 1));
      if (strokes == 0 && in.flag()) s.first.clear();
      s.colors = colours(in, strokes);
      const bool blank = in.flag();
      fuzz::expect_clean([&] { draw_strokes(s, settings, frame, blank); });
      break;
    }
    case 4: {
      const Points2 v = in.points(n, reach);
      const int faces = in.range(0, 16);
      Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> f(faces, 3);
      for (int i = 0; i < faces; ++i)
        for (int k = 0; k < 3; ++k) f(i, k) = in.range(-1, n);
      const int samples = in.range(0, 9);
      fuzz::expect_clean([&] { composite_faces(v, f, colours(in, faces), samples, frame, settings.threads); });
      break;
    }
    default: {
      std::vector<float> other(static_cast<std::size_t>(w) * h * 4 + 4);
      for (auto& p : other) p = in.byte() < 250 ? in.unit() : static_cast<float>(in.number(1e3));
      Frame src{in.flag() ? w : in.range(0, 48), h, other.data()};
      fuzz::expect_clean([&] { composite_over(frame, src, settings.threads); });
      // Into a frame of its own: below apart, below the frame itself, or overlapping it.
      std::vector<float> below_pixels(static_cast<std::size_t>(w) * h * 4 + 8, 0.5f);
      const int shift = in.range(0, 2);
      Frame below{w, in.flag() ? h : in.range(0, 48), shift == 2 ? pixels.data() + 4 : below_pixels.data()};
      if (shift == 1) below = frame;
      fuzz::expect_clean([&] { composite_over(below, src, settings.threads, frame); });
      break;
    }
  }
  return 0;
}
