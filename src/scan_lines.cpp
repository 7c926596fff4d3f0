#include "vsonar/scan_lines.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vsonar/labels.hpp"

namespace vsonar {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Status ScanOptions::validate() const {
  if (!(angle_increment_deg > 0.0) || !(angle_increment_deg <= 90.0)) {
    return Error{"scan.angle_increment_deg must lie in (0, 90], got " +
                 std::to_string(angle_increment_deg)};
  }
  const double n = 360.0 / angle_increment_deg;
  if (std::abs(n - std::round(n)) > 1e-6 || std::round(n) > 3600) {
    return Error{"scan.angle_increment_deg must divide 360 into at most 3600 rays, got " +
                 std::to_string(angle_increment_deg)};
  }
  if (!(min_range_m >= 0.0) || !(max_range_m > min_range_m) || !std::isfinite(max_range_m)) {
    return Error{"scan: need 0 <= min_range_m < max_range_m < inf, got " +
                 std::to_string(min_range_m) + " and " + std::to_string(max_range_m)};
  }
  if (!body_mask.empty() && body_mask.size() < 3) {
    return Error{"scan.body_mask: a polygon needs at least 3 vertices"};
  }
  for (const auto& p : body_mask) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      return Error{"scan.body_mask: vertices must be finite"};
    }
  }
  return okStatus();
}

int ScanOptions::numAngles() const {
  return static_cast<int>(std::lround(360.0 / angle_increment_deg));
}

double ScanOptions::angleIncrementRad() const { return angle_increment_deg * kPi / 180.0; }

double ScanOptions::angleRad(int k) const {
  double a = k * angleIncrementRad();
  if (a > kPi + 1e-12) a -= 2.0 * kPi;
  return a;
}

ImageLayout ImageLayout::of(const ImageView& image) {
  ImageLayout l;
  l.width = image.width;
  l.height = image.height;
  l.stride_bytes = image.stride_bytes;
  l.format = image.format;
  if (image.format == PixelFormat::kNv12) {
    l.chroma_offset =
        image.chroma != nullptr ? image.chroma - image.data : image.stride_bytes * image.height;
    l.chroma_stride_bytes =
        image.chroma_stride_bytes != 0 ? image.chroma_stride_bytes : image.stride_bytes;
  }
  return l;
}

bool ImageLayout::operator==(const ImageLayout& o) const {
  return width == o.width && height == o.height && stride_bytes == o.stride_bytes &&
         format == o.format && chroma_offset == o.chroma_offset &&
         chroma_stride_bytes == o.chroma_stride_bytes;
}

BodyMask::BodyMask(const std::vector<std::array<double, 2>>& polygon, int width, int height)
    : width_(width) {
  if (polygon.size() < 3) return;
  LabelImage l;
  l.width = width;
  l.height = height;
  l.ids.assign(static_cast<std::size_t>(width) * height, 0);
  std::vector<Point2> pts;
  // fillPolygon tests pixel centres at (x + 0.5, y + 0.5); our centres are at integers.
  for (const auto& p : polygon) pts.push_back({p[0] + 0.5, p[1] + 0.5});
  fillPolygon(l, pts, 1);
  inside_ = std::move(l.ids);
}

void ScanGeometry::reserve(int num_angles, int width, int height) {
  rays_.reserve(static_cast<std::size_t>(num_angles));
  capacity_ = static_cast<std::size_t>(num_angles) * (static_cast<std::size_t>(width) + height + 4);
  pixels_.reserve(capacity_);
}

int ScanGeometry::raysInView() const {
  return static_cast<int>(
      std::count_if(rays_.begin(), rays_.end(), [](const ScanRay& r) { return r.in_view; }));
}

double ScanGeometry::groundRange(const ScanRay& ray, double u, double v) const {
  if (camera_.placed() && camera_.model().isPinhole()) {
    // Onto the exact image segment of the ray first: the pixels are its rounding.
    const double du = ray.u_far - ray.u_near, dv = ray.v_far - ray.v_near;
    const double len2 = du * du + dv * dv;
    if (len2 > 0.0) {
      const double t = ((u - ray.u_near) * du + (v - ray.v_near) * dv) / len2;
      u = ray.u_near + t * du;
      v = ray.v_near + t * dv;
    }
  }
  const std::optional<Eigen::Vector3d> g = camera_.pixelToGround({u, v});
  if (!g) return ray.far_m;
  return g->x() * ray.cos + g->y() * ray.sin;
}

double ScanGeometry::rangeAt(const ScanRay& ray, std::uint32_t i) const {
  const ScanPixel& p = pixels_[ray.first_pixel + i];
  return groundRange(ray, p.u, p.v);
}

double ScanGeometry::rangeBefore(const ScanRay& ray, std::uint32_t i) const {
  if (i == 0) return ray.near_m;
  const ScanPixel& a = pixels_[ray.first_pixel + i - 1];
  const ScanPixel& b = pixels_[ray.first_pixel + i];
  return groundRange(ray, 0.5 * (a.u + b.u), 0.5 * (a.v + b.v));
}

namespace {

// Offset of the bytes the classifier loads for pixel (u, v).
std::uint32_t pixelOffset(const ImageLayout& l, int u, int v) {
  switch (l.format) {
    case PixelFormat::kYuyv:
    case PixelFormat::kUyvy:
      return static_cast<std::uint32_t>(l.stride_bytes * v + 4 * (u >> 1));
    case PixelFormat::kNv12:
      return static_cast<std::uint32_t>(l.stride_bytes * v + u);
    case PixelFormat::kYuv444:
      return static_cast<std::uint32_t>(l.stride_bytes * v + 3 * u);
  }
  return 0;
}

struct Pt {
  double u, v;
};

// Appends the pixels of segment a → b (one step per pixel of the major axis),
// skipping a pixel equal to the last one appended.
void rasterise(Pt a, Pt b, int width, int height, std::vector<ScanPixel>& out, std::size_t cap,
               const ImageLayout& layout, std::size_t ray_start) {
  const double du = b.u - a.u, dv = b.v - a.v;
  const int n = static_cast<int>(std::ceil(std::max(std::abs(du), std::abs(dv)) - 1e-9));
  for (int i = 0; i <= n && out.size() < cap; ++i) {
    const double t = n == 0 ? 0.0 : static_cast<double>(i) / n;
    const int u = std::clamp(static_cast<int>(std::lround(a.u + t * du)), 0, width - 1);
    const int v = std::clamp(static_cast<int>(std::lround(a.v + t * dv)), 0, height - 1);
    if (out.size() > ray_start && out.back().u == u && out.back().v == v) continue;
    out.push_back(
        {pixelOffset(layout, u, v), static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)});
  }
}

// Pinhole: the visible interval of s in closed form. Pixel of P(s) is
// (A + s B)_xy / (A + s B)_z with A = K O, B = K D (optical frame); each image
// bound is a linear inequality in s where the depth is positive.
bool pinholeInterval(const PlacedCamera& cam, double c, double s, double lo, double hi, int width,
                     int height, double& s0, double& s1) {
  const CameraIntrinsics& k = cam.model().intrinsics();
  const Eigen::Matrix3d r_t = cam.opticalTRobot().linear();
  const Eigen::Vector3d o = cam.opticalTRobot().translation();  // robot origin in the optical frame
  const Eigen::Vector3d d = r_t * Eigen::Vector3d(c, s, 0.0);
  Eigen::Matrix3d kk;
  kk << k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1;
  const Eigen::Vector3d a = kk * o, b = kk * d;
  auto constrain = [&](double alpha, double beta) {  // alpha + s beta >= 0
    if (std::abs(beta) < 1e-15) {
      if (alpha < 0) hi = lo - 1;  // never
      return;
    }
    const double root = -alpha / beta;
    if (beta > 0) {
      lo = std::max(lo, root);
    } else {
      hi = std::min(hi, root);
    }
  };
  // In front of the camera, with a margin that keeps pixels finite.
  const double kMinDepth = 1e-3;
  constrain(a.z() - kMinDepth, b.z());
  constrain(a.x(), b.x());                                                // u >= 0
  constrain((width - 1) * a.z() - a.x(), (width - 1) * b.z() - b.x());    // u <= W - 1
  constrain(a.y(), b.y());                                                // v >= 0
  constrain((height - 1) * a.z() - a.y(), (height - 1) * b.z() - b.y());  // v <= H - 1
  if (!(lo <= hi)) return false;
  s0 = lo;
  s1 = hi;
  return true;
}

bool inImage(const std::optional<Eigen::Vector2d>& p, int width, int height) {
  return p && p->x() >= 0.0 && p->x() <= width - 1 && p->y() >= 0.0 && p->y() <= height - 1;
}

}  // namespace

Status computeScanGeometry(const PlacedCamera& camera, const ScanOptions& options,
                           const ImageLayout& layout, const BodyMask& mask, ScanGeometry& out) {
  if (Status s = options.validate(); !s) return s;
  const int w = camera.model().width(), h = camera.model().height();
  if (layout.width != w || layout.height != h) {
    return Error{"image is " + std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                 " but the camera_info is for " + std::to_string(w) + "x" + std::to_string(h)};
  }
  const int n = options.numAngles();
  if (out.capacity_ < static_cast<std::size_t>(n) * (static_cast<std::size_t>(w) + h + 4) ||
      out.rays_.capacity() < static_cast<std::size_t>(n)) {
    out.reserve(n, w, h);  // first use only; callers reserve up front
  }
  out.layout_ = layout;
  out.camera_ = camera;
  out.rays_.resize(static_cast<std::size_t>(n));
  out.pixels_.clear();
  const double lo = std::max(options.min_range_m, 1e-4), hi = options.max_range_m;

  for (int k = 0; k < n; ++k) {
    ScanRay& ray = out.rays_[static_cast<std::size_t>(k)];
    ray = ScanRay{};
    ray.angle_rad = options.angleRad(k);
    ray.cos = std::cos(ray.angle_rad);
    ray.sin = std::sin(ray.angle_rad);
    ray.first_pixel = static_cast<std::uint32_t>(out.pixels_.size());
    const std::size_t start = out.pixels_.size();
    auto ground = [&](double s) { return Eigen::Vector3d(s * ray.cos, s * ray.sin, 0.0); };

    if (camera.model().isPinhole()) {
      double s0 = 0, s1 = 0;
      if (!pinholeInterval(camera, ray.cos, ray.sin, lo, hi, w, h, s0, s1)) continue;
      const std::optional<Eigen::Vector2d> p0 = camera.pointToPixel(ground(s0));
      const std::optional<Eigen::Vector2d> p1 = camera.pointToPixel(ground(s1));
      if (!p0 || !p1) continue;
      ray.u_near = p0->x();
      ray.v_near = p0->y();
      ray.u_far = p1->x();
      ray.v_far = p1->y();
      rasterise({p0->x(), p0->y()}, {p1->x(), p1->y()}, w, h, out.pixels_, out.capacity_, layout,
                start);
    } else {
      // Sample s geometrically, find the first visible stretch, refine its ends
      // by bisection, then follow the curve with a subdivided polyline.
      constexpr int kSamples = 64;
      auto visible = [&](double s) { return inImage(camera.pointToPixel(ground(s)), w, h); };
      const double ratio = std::pow(hi / lo, 1.0 / (kSamples - 1));
      double prev = lo, s0 = -1, s1 = -1;
      bool prev_visible = false;
      for (int i = 0; i < kSamples; ++i) {
        const double s = i == kSamples - 1 ? hi : lo * std::pow(ratio, i);
        const bool vis = visible(s);
        if (vis && s0 < 0) {
          double a = prev, b = s;
          if (i > 0) {
            for (int it = 0; it < 40; ++it) (visible(0.5 * (a + b)) ? b : a) = 0.5 * (a + b);
          }
          s0 = i == 0 ? s : b;
        } else if (!vis && s0 >= 0) {
          double a = prev, b = s;
          for (int it = 0; it < 40; ++it) (visible(0.5 * (a + b)) ? a : b) = 0.5 * (a + b);
          s1 = a;
          break;
        }
        if (vis && i == kSamples - 1) s1 = s;
        prev = s;
        prev_visible = vis;
      }
      (void)prev_visible;
      if (s0 < 0 || s1 < s0) continue;
      // Polyline through the curve: split until the midpoint is within 0.15 px of the chord.
      struct Node {
        double s;
        Eigen::Vector2d p;
      };
      Node stack[64];
      int top = 0;
      auto proj = [&](double s) { return *camera.pointToPixel(ground(s)); };
      Node a{s0, proj(s0)};
      stack[top++] = {s1, proj(s1)};
      while (top > 0) {
        const Node b = stack[top - 1];
        const double sm = std::sqrt(a.s * b.s);  // geometric midpoint: even in the image
        const Eigen::Vector2d pm = proj(sm);
        const Eigen::Vector2d chord = b.p - a.p;
        const double len = chord.norm();
        const double dev =
            len > 0
                ? std::abs(chord.x() * (pm.y() - a.p.y()) - chord.y() * (pm.x() - a.p.x())) / len
                : (pm - a.p).norm();
        if ((dev > 0.15 || len > 8.0) && len > 1.0 && top < 63) {  // short chords: no S-bends
          stack[top++] = {sm, pm};
          continue;
        }
        rasterise({a.p.x(), a.p.y()}, {b.p.x(), b.p.y()}, w, h, out.pixels_, out.capacity_, layout,
                  start);
        a = b;
        --top;
      }
    }

    // The robot's body: skip it before the floor, stop where the ray enters it.
    if (!mask.empty()) {
      std::size_t first = start;
      while (first < out.pixels_.size() &&
             mask.contains(out.pixels_[first].u, out.pixels_[first].v)) {
        ++first;
      }
      std::size_t last = first;
      while (last < out.pixels_.size() &&
             !mask.contains(out.pixels_[last].u, out.pixels_[last].v)) {
        ++last;
      }
      std::copy(out.pixels_.begin() + static_cast<std::ptrdiff_t>(first),
                out.pixels_.begin() + static_cast<std::ptrdiff_t>(last),
                out.pixels_.begin() + static_cast<std::ptrdiff_t>(start));
      out.pixels_.resize(start + (last - first));
    }
    ray.num_pixels = static_cast<std::uint32_t>(out.pixels_.size() - start);
    if (ray.num_pixels == 0) continue;
    ray.in_view = true;
    ray.near_m = out.rangeAt(ray, 0);
    ray.far_m = out.rangeAt(ray, ray.num_pixels - 1);
  }
  return okStatus();
}

void ScanRuns::reserve(const ScanGeometry& geometry) {
  runs_.reserve(geometry.pixelCapacity());
  first_.reserve(geometry.rays().capacity());
  count_.reserve(geometry.rays().capacity());
}

namespace {

// Class of pixel `p` of the frame at `data` (ScanPixel::offset semantics).
template <PixelFormat kFormat>
inline std::uint8_t classifyAt(const std::uint8_t* lut, const std::uint8_t* data,
                               const ImageLayout& l, const ScanPixel& p) {
  if constexpr (kFormat == PixelFormat::kYuyv || kFormat == PixelFormat::kUyvy) {
    std::uint32_t w;
    std::memcpy(&w, data + p.offset, 4);
    const int odd = p.u & 1;
    std::uint32_t y, u, v;
    if constexpr (kFormat == PixelFormat::kYuyv) {
      y = (w >> (16 * odd)) & 0xFFu;
      u = (w >> 8) & 0xFFu;
      v = w >> 24;
    } else {
      y = (w >> (8 + 16 * odd)) & 0xFFu;
      u = w & 0xFFu;
      v = (w >> 16) & 0xFFu;
    }
    return lut[((y >> 4) << 12) | ((u >> 2) << 6) | (v >> 2)];
  } else if constexpr (kFormat == PixelFormat::kNv12) {
    const std::uint8_t* uv =
        data + l.chroma_offset + l.chroma_stride_bytes * (p.v >> 1) + (p.u & ~1);
    return lut[ColorTable::index(data[p.offset], uv[0], uv[1])];
  } else {
    const std::uint8_t* q = data + p.offset;
    return lut[ColorTable::index(q[0], q[1], q[2])];
  }
}

template <PixelFormat kFormat>
void scanAll(const ScanGeometry& g, const std::uint8_t* lut, const std::uint8_t* data,
             std::vector<Run>& runs, std::vector<std::uint32_t>& first,
             std::vector<std::uint32_t>& count, bool prefetch) {
  constexpr std::uint32_t kAhead = 12;  // pixels; a row apart each, so cache lines
  const ImageLayout& l = g.layout();
  const ScanPixel* all = g.allPixels();
  const std::size_t total = g.numPixels();
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const ScanRay& ray = g.rays()[k];
    first[k] = static_cast<std::uint32_t>(runs.size());
    count[k] = 0;
    if (!ray.in_view) continue;
    const ScanPixel* px = all + ray.first_pixel;
    Run run;
    for (std::uint32_t i = 0; i < ray.num_pixels; ++i) {
      if (prefetch && ray.first_pixel + i + kAhead < total) {
        __builtin_prefetch(data + px[i + kAhead].offset);
      }
      const std::uint8_t c = classifyAt<kFormat>(lut, data, l, px[i]);
      if (i == 0 || c != run.class_id) {
        if (i != 0) {
          run.u1 = px[i - 1].u;
          run.v1 = px[i - 1].v;
          runs.push_back(run);
        }
        run.class_id = c;
        run.first = static_cast<std::uint16_t>(i);
        run.count = 0;
        run.u0 = px[i].u;
        run.v0 = px[i].v;
      }
      ++run.count;
    }
    run.u1 = px[ray.num_pixels - 1].u;
    run.v1 = px[ray.num_pixels - 1].v;
    runs.push_back(run);
    count[k] = static_cast<std::uint32_t>(runs.size()) - first[k];
  }
}

}  // namespace

Status classifyScanLines(const ScanGeometry& geometry, const ColorTable& table,
                         const ImageView& image, ScanRuns& out, bool prefetch) {
  if (Status s = validate(image); !s) return s;
  if (!(ImageLayout::of(image) == geometry.layout())) {
    return Error{"image layout (size, stride or format) differs from the scan geometry's"};
  }
  std::size_t total = 0;
  for (const ScanRay& r : geometry.rays()) total += r.num_pixels;
  if (out.runs_.capacity() < total) out.runs_.reserve(total);  // only before warm-up
  out.runs_.clear();
  out.first_.resize(geometry.rays().size());
  out.count_.resize(geometry.rays().size());
  const std::uint8_t* lut = table.data();
  switch (image.format) {
    case PixelFormat::kYuyv:
      scanAll<PixelFormat::kYuyv>(geometry, lut, image.data, out.runs_, out.first_, out.count_,
                                  prefetch);
      break;
    case PixelFormat::kUyvy:
      scanAll<PixelFormat::kUyvy>(geometry, lut, image.data, out.runs_, out.first_, out.count_,
                                  prefetch);
      break;
    case PixelFormat::kNv12:
      scanAll<PixelFormat::kNv12>(geometry, lut, image.data, out.runs_, out.first_, out.count_,
                                  prefetch);
      break;
    case PixelFormat::kYuv444:
      scanAll<PixelFormat::kYuv444>(geometry, lut, image.data, out.runs_, out.first_, out.count_,
                                    prefetch);
      break;
  }
  return okStatus();
}

}  // namespace vsonar
