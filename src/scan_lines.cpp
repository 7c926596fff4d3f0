#include "vsonar/scan_lines.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "vsonar/angles.hpp"
#include "vsonar/labels.hpp"

namespace vsonar {
namespace {}  // namespace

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
  // 10 km at most: beyond, no camera resolves the floor, and products of the
  // range overflow (the model picture's rings, the ground points).
  if (!(min_range_m >= 0.0) || !(max_range_m > min_range_m) || !(max_range_m <= 1e4)) {
    return Error{"scan: need 0 <= min_range_m < max_range_m <= 10000 m, got " +
                 std::to_string(min_range_m) + " and " + std::to_string(max_range_m)};
  }
  if (!(smooth_px >= 0 && smooth_px <= 3)) {
    return Error{"scan.smooth_px must lie in [0, 3], got " + std::to_string(smooth_px)};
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

double ScanOptions::angleIncrementRad() const { return degToRad(angle_increment_deg); }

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
  cos_.reserve(static_cast<std::size_t>(num_angles));
  sin_.reserve(static_cast<std::size_t>(num_angles));
  capacity_ = static_cast<std::size_t>(num_angles) * (static_cast<std::size_t>(width) + height + 4);
  pixels_.resize(capacity_);  // written in place; used_ says how many hold pixels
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
      if (ray.has_dirs) {
        // PlacedCamera::pixelToGround along the segment, its direction linear in t.
        const std::optional<Eigen::Vector3d> g =
            camera_.groundAlong(ray.dir_near + t * ray.dir_step);
        return g ? g->x() * ray.cos + g->y() * ray.sin : ray.far_m;
      }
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

// The byte offset a ScanPixel holds: the 4-byte pixel pair for YUYV/UYVY,
// the Y sample for NV12, the Y, U, V triple for YUV 4:4:4 (rasterise).
struct Pt {
  double u, v;
};

// Appends the pixels of segment a -> b at out[n...]: one pixel per integer step
// of the major axis (so no pixel twice), the minor axis rounded; a first pixel
// equal to the last one appended (a polyline joint) is skipped. Both ends lie
// in the image; a pixel outside it is skipped all the same (no read may leave
// the frame, whatever the geometry computed).
void rasterise(Pt a, Pt b, int width, int height, ScanPixel* out, std::size_t& n, std::size_t cap,
               const ImageLayout& layout, std::size_t ray_start, const std::uint8_t* prefetch) {
  const double du = b.u - a.u, dv = b.v - a.v;
  const bool u_major = std::abs(du) >= std::abs(dv);
  const double a_major = u_major ? a.u : a.v, b_major = u_major ? b.u : b.v;
  const double a_minor = u_major ? a.v : a.u;
  const double slope = u_major ? (du != 0 ? dv / du : 0.0) : (dv != 0 ? du / dv : 0.0);
  const int m0 = static_cast<int>(std::lround(a_major)),
            m1 = static_cast<int>(std::lround(b_major));
  const int step = m1 >= m0 ? 1 : -1;
  const int minor_max = (u_major ? height : width) - 1;
  const int major_max = (u_major ? width : height) - 1;
  const int count = std::abs(m1 - m0) + 1;
  if (n + static_cast<std::size_t>(count) > cap) return;  // cannot happen with reserve()
  // The steps whose major coordinate m0 + i · step lies in the image: i_lo..i_hi.
  const int i_lo = std::max(0, step > 0 ? -m0 : m0 - major_max);
  const int i_hi = std::min(count - 1, step > 0 ? major_max - m0 : m0);
  double minor = a_minor + (m0 - a_major) * slope;
  const double dminor = slope * step;
  int i = 0;
  // The same sums as a step at a time (none past the segment's end).
  for (const int skip = std::min(i_lo, count); i < skip; ++i) minor += dminor;
  const std::ptrdiff_t stride = layout.stride_bytes;
  // A pixel's byte column: (u & u_mask) · u_bytes (a pair's 4 bytes for packed 4:2:2).
  const bool pairs = layout.format == PixelFormat::kYuyv || layout.format == PixelFormat::kUyvy;
  const bool triples = layout.format == PixelFormat::kYuv444 || layout.format == PixelFormat::kRgb;
  const int u_mask = pairs ? ~1 : ~0, u_bytes = pairs ? 2 : (triples ? 3 : 1);
  const auto emit = [&](auto is_u_major) {
    constexpr bool kUMajor = decltype(is_u_major)::value;
    std::size_t used = n;  // in a register, not through the reference
    int m = m0 + i * step;
    for (; i <= i_hi; ++i, m += step, minor += dminor) {
      const int q = std::clamp(static_cast<int>(minor + 0.5), 0, minor_max);
      const int u = kUMajor ? m : q, v = kUMajor ? q : m;
      // A polyline's joint: its first pixel is the last one appended.
      if (i == 0 && used > ray_start && out[used - 1].u == u && out[used - 1].v == v) continue;
      const auto offset = static_cast<std::uint32_t>(stride * v + (u & u_mask) * u_bytes);
      if (prefetch != nullptr) __builtin_prefetch(prefetch + offset);
      out[used++] = {offset, static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)};
    }
    n = used;
  };
  if (u_major) {
    emit(std::true_type{});
  } else {
    emit(std::false_type{});
  }
}

// Pinhole: the visible interval of s in closed form. The homogeneous pixel of
// P(s) is A + s B with A = K O (the robot origin in the optical frame) and
// B = K R^T (cos, sin, 0) = cos M0 + sin M1; each image bound is a linear
// inequality in s where the depth is positive. A and M are per pose.
struct PinholeSetup {
  Eigen::Vector3d a;
  Eigen::Vector3d m0, m1;
};

PinholeSetup pinholeSetup(const PlacedCamera& cam) {
  const CameraIntrinsics& k = cam.model().intrinsics();
  Eigen::Matrix3d kk;
  kk << k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1;
  const Eigen::Matrix3d m = kk * cam.opticalTRobot().linear();
  return {kk * cam.opticalTRobot().translation(), m.col(0), m.col(1)};
}

bool pinholeInterval(const PinholeSetup& p, double c, double s, double lo, double hi, int width,
                     int height, double& s0, double& s1) {
  const Eigen::Vector3d& a = p.a;
  const Eigen::Vector3d b = c * p.m0 + s * p.m1;
  auto constrain = [&](double alpha, double beta) {  // alpha + s beta >= 0
    if (std::abs(beta) < 1e-15) {
      if (alpha < 0) hi = lo - 1;  // never
      return;
    }
    const double root = -alpha / beta;
    if (!std::isfinite(root)) {  // NaN or overflow (an absurd camera): take it as not visible
      hi = lo - 1;
      return;
    }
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

// Within half a pixel of the image (a projected border point).
bool nearImage(const std::optional<Eigen::Vector2d>& p, int width, int height) {
  return p && p->x() >= -0.5 && p->x() <= width - 0.5 && p->y() >= -0.5 && p->y() <= height - 0.5;
}

// The options are valid and the layout is the camera's image.
Status checkScanInputs(const PlacedCamera& camera, const ScanOptions& options,
                       const ImageLayout& layout) {
  if (Status s = options.validate(); !s) return s;
  const int w = camera.model().width(), h = camera.model().height();
  if (layout.width != w || layout.height != h) {
    return Error{"image is " + std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                 " but the camera_info is for " + std::to_string(w) + "x" + std::to_string(h)};
  }
  return okStatus();
}

// Each ray's cosine and sine, computed again only for a new angle set.
void cacheAngles(const ScanOptions& options, int n, std::vector<double>& cosines,
                 std::vector<double>& sines, double& increment_deg) {
  if (cosines.size() == static_cast<std::size_t>(n) && increment_deg == options.angle_increment_deg)
    return;
  cosines.resize(static_cast<std::size_t>(n));  // once per angle set
  sines.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    cosines[static_cast<std::size_t>(k)] = std::cos(options.angleRad(k));
    sines[static_cast<std::size_t>(k)] = std::sin(options.angleRad(k));
  }
  increment_deg = options.angle_increment_deg;
}

// Where one ray's pixels go (rasterise()'s buffer arguments): the geometry's
// pixels from `start`, the ray's first.
struct RayPixels {
  ScanPixel* pixels;
  std::size_t& used;
  std::size_t capacity;
  const ImageLayout& layout;
  std::size_t start;
  const std::uint8_t* prefetch;
};

// The floor point at range s along the ray.
Eigen::Vector3d groundAt(const ScanRay& ray, double s) {
  return Eigen::Vector3d(s * ray.cos, s * ray.sin, 0.0);
}

// Pinhole: the visible interval [near, far] in closed form, its exact image
// segment into the ray, and the segment's pixels. False when no part is in view.
bool tracePinhole(const PlacedCamera& camera, const PinholeSetup& setup, double lo, double hi,
                  int w, int h, ScanRay& ray, RayPixels& out, double& s_near, double& s_far) {
  double s0 = 0, s1 = 0;
  if (!pinholeInterval(setup, ray.cos, ray.sin, lo, hi, w, h, s0, s1)) return false;
  s_near = s0;
  s_far = s1;
  std::optional<Eigen::Vector2d> p0 = camera.pointToPixel(groundAt(ray, s0));
  std::optional<Eigen::Vector2d> p1 = camera.pointToPixel(groundAt(ray, s1));
  // The interval's ends project onto the image's border up to rounding; where
  // they do not (the closed form and the projection disagree, as they can for
  // a camera matrix near the limits validate() allows), the ray is not used.
  if (!nearImage(p0, w, h) || !nearImage(p1, w, h)) return false;
  for (std::optional<Eigen::Vector2d>* p : {&p0, &p1}) {
    (*p)->x() = std::clamp((*p)->x(), 0.0, w - 1.0);
    (*p)->y() = std::clamp((*p)->y(), 0.0, h - 1.0);
  }
  ray.u_near = p0->x();
  ray.v_near = p0->y();
  ray.u_far = p1->x();
  ray.v_far = p1->y();
  // A pinhole's ray through a pixel, (xd, yd, 1), is linear in the pixel.
  const std::optional<Eigen::Vector3d> r0 = camera.model().pixelToRay(*p0);
  const std::optional<Eigen::Vector3d> r1 = camera.model().pixelToRay(*p1);
  ray.has_dirs = r0.has_value() && r1.has_value();
  if (ray.has_dirs) {
    ray.dir_near = camera.robotTOptical().linear() * *r0;
    ray.dir_step = camera.robotTOptical().linear() * (*r1 - *r0);
  }
  rasterise({p0->x(), p0->y()}, {p1->x(), p1->y()}, w, h, out.pixels, out.used, out.capacity,
            out.layout, out.start, out.prefetch);
  return true;
}

// Any other camera: sample s geometrically, find the first visible stretch,
// refine its ends by bisection. False when no stretch is visible.
bool sampledInterval(const PlacedCamera& camera, const ScanRay& ray, double lo, double hi, int w,
                     int h, double& s_near, double& s_far) {
  constexpr int kSamples = 64;
  auto visible = [&](double s) { return inImage(camera.pointToPixel(groundAt(ray, s)), w, h); };
  const double ratio = std::pow(hi / lo, 1.0 / (kSamples - 1));
  double prev = lo, s0 = -1, s1 = -1;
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
  }
  if (s0 < 0 || s1 < s0) return false;
  s_near = s0;
  s_far = s1;
  return true;
}

// The pixels of the curve s0..s1 (any camera): a polyline through it, split
// until each chord's midpoint is within 0.15 px of the chord.
void rasteriseCurve(const PlacedCamera& camera, const ScanRay& ray, double s0, double s1, int w,
                    int h, RayPixels& out) {
  struct Node {
    double s;
    Eigen::Vector2d p;
  };
  Node stack[64];
  int top = 0;
  auto proj = [&](double s) { return *camera.pointToPixel(groundAt(ray, s)); };
  Node a{s0, proj(s0)};
  stack[top++] = {s1, proj(s1)};
  while (top > 0) {
    const Node b = stack[top - 1];
    const double sm = std::sqrt(a.s * b.s);  // geometric midpoint: even in the image
    const Eigen::Vector2d pm = proj(sm);
    const Eigen::Vector2d chord = b.p - a.p;
    const double len = chord.norm();
    const double dev =
        len > 0 ? std::abs(chord.x() * (pm.y() - a.p.y()) - chord.y() * (pm.x() - a.p.x())) / len
                : (pm - a.p).norm();
    if ((dev > 0.15 || len > 8.0) && len > 1.0 && top < 63) {  // short chords: no S-bends
      stack[top++] = {sm, pm};
      continue;
    }
    rasterise({a.p.x(), a.p.y()}, {b.p.x(), b.p.y()}, w, h, out.pixels, out.used, out.capacity,
              out.layout, out.start, out.prefetch);
    a = b;
    --top;
  }
}

// The robot's body: the ray's pixels from `start` lose those on the body
// before the floor and end where the ray enters it.
void trimBodyMask(const BodyMask& mask, std::vector<ScanPixel>& pixels, std::size_t start,
                  std::size_t& used) {
  if (mask.empty()) return;
  std::size_t first = start;
  while (first < used && mask.contains(pixels[first].u, pixels[first].v)) {
    ++first;
  }
  std::size_t last = first;
  while (last < used && !mask.contains(pixels[last].u, pixels[last].v)) {
    ++last;
  }
  std::copy(pixels.begin() + static_cast<std::ptrdiff_t>(first),
            pixels.begin() + static_cast<std::ptrdiff_t>(last),
            pixels.begin() + static_cast<std::ptrdiff_t>(start));
  used = start + (last - first);
}

// Whether the s pixels either side across the line (along u when across_u,
// else along v) lie in the image for each of the ray's n pixels. Those of a
// straight line (`straight`: one rasterised segment, or part of it) are
// monotone in u and in v, so its ends bound them.
bool acrossInside(const ScanPixel* px, std::size_t n, bool across_u, int s, int w, int h,
                  bool straight) {
  const int hi = (across_u ? w : h) - 1 - s;
  const auto inside = [&](const ScanPixel& p) {
    const int c = across_u ? p.u : p.v;
    return c >= s && c <= hi;
  };
  if (straight) return inside(px[0]) && inside(px[n - 1]);
  return std::all_of(px, px + n, inside);
}

}  // namespace

Status computeScanGeometry(const PlacedCamera& camera, const ScanOptions& options,
                           const ImageLayout& layout, const BodyMask& mask, ScanGeometry& out,
                           const std::uint8_t* prefetch) {
  if (Status s = checkScanInputs(camera, options, layout); !s) return s;
  const int w = camera.model().width(), h = camera.model().height();
  const int n = options.numAngles();
  if (out.capacity_ < static_cast<std::size_t>(n) * (static_cast<std::size_t>(w) + h + 4) ||
      out.rays_.capacity() < static_cast<std::size_t>(n)) {
    out.reserve(n, w, h);  // first use only; callers reserve up front
  }
  out.layout_ = layout;
  out.camera_ = camera;
  out.smooth_px_ = options.smooth_px;
  out.rays_.resize(static_cast<std::size_t>(n));
  out.used_ = 0;
  const double lo = std::max(options.min_range_m, 1e-4), hi = options.max_range_m;
  const bool pinhole = camera.model().isPinhole();
  const PinholeSetup setup = pinhole ? pinholeSetup(camera) : PinholeSetup{};
  cacheAngles(options, n, out.cos_, out.sin_, out.increment_deg_);

  for (int k = 0; k < n; ++k) {
    ScanRay& ray = out.rays_[static_cast<std::size_t>(k)];
    ray = ScanRay{};
    ray.angle_rad = options.angleRad(k);
    ray.cos = out.cos_[static_cast<std::size_t>(k)];
    ray.sin = out.sin_[static_cast<std::size_t>(k)];
    ray.first_pixel = static_cast<std::uint32_t>(out.used_);
    const std::size_t start = out.used_;
    RayPixels pixels{out.pixels_.data(), out.used_, out.capacity_, layout, start, prefetch};

    double exact_near = -1, exact_far = -1;  // the visible interval's ends
    if (pinhole) {
      if (!tracePinhole(camera, setup, lo, hi, w, h, ray, pixels, exact_near, exact_far)) continue;
    } else {
      if (!sampledInterval(camera, ray, lo, hi, w, h, exact_near, exact_far)) continue;
      rasteriseCurve(camera, ray, exact_near, exact_far, w, h, pixels);
    }

    trimBodyMask(mask, out.pixels_, start, out.used_);
    ray.num_pixels = static_cast<std::uint32_t>(out.used_ - start);
    if (ray.num_pixels == 0) continue;
    ray.in_view = true;
    const ScanPixel& p0 = out.pixels_[start];
    const ScanPixel& p1 = out.pixels_[out.used_ - 1];
    const bool steep = std::abs(p1.v - p0.v) >= std::abs(p1.u - p0.u);
    ray.across_u = steep ? 1 : 0;
    ray.across_v = steep ? 0 : 1;
    ray.across_inside = acrossInside(&p0, ray.num_pixels, steep, options.smooth_px, w, h, pinhole);
    const bool masked = !mask.empty();
    ray.near_m = exact_near >= 0 && !masked ? exact_near : out.rangeAt(ray, 0);
    ray.far_m = exact_far >= 0 && !masked ? exact_far : out.rangeAt(ray, ray.num_pixels - 1);
  }
  return okStatus();
}

void ScanRuns::prepare(const ScanGeometry& geometry, bool keep_luma, bool keep_boxes) {
  if (runs_.capacity() < geometry.numPixels()) runs_.reserve(geometry.numPixels());
  runs_.clear();
  has_luma_ = keep_luma;
  has_boxes_ = keep_boxes;
  if (keep_luma) luma_.resize(geometry.numPixels());  // within the reserve: no allocation
  if (keep_boxes) boxes_.resize(geometry.numPixels());
  first_.resize(geometry.rays().size());
  count_.resize(geometry.rays().size());
}

void ScanRuns::reserve(const ScanGeometry& geometry) {
  runs_.reserve(geometry.pixelCapacity());
  luma_.reserve(geometry.pixelCapacity());
  boxes_.reserve(geometry.pixelCapacity());
  first_.reserve(geometry.rays().capacity());
  count_.reserve(geometry.rays().capacity());
}

namespace {

// Pixel (u, v) of a frame of layout `l`, as pixelAt reads it, the format known
// at compile time.
template <PixelFormat kFormat>
inline Yuv yuvAt(const std::uint8_t* data, const ImageLayout& l, int u, int v) {
  const std::uint8_t* uv_row = nullptr;
  if constexpr (kFormat == PixelFormat::kNv12) {
    uv_row = data + l.chroma_offset + l.chroma_stride_bytes * (v >> 1);
  }
  return pixelIn<kFormat>(data + l.stride_bytes * v, uv_row, u);
}

// sum / n rounded, for a sum of n bytes: a multiply by ceil(2^16 / n) instead
// of a division, exact for n up to 7 (sums up to 7 * 255).
constexpr std::uint8_t roundedMean(std::uint32_t sum, std::uint32_t n) {
  return static_cast<std::uint8_t>(((sum + n / 2) * ((65536u + n - 1) / n)) >> 16);
}

// The colour-table box of the mean of the 2 s + 1 pixels across (across_u,
// across_v) centred on (u, v), clamped to the image, rounded; its Y in `luma`.
// The one smoothing of the scan and of PixelClasses.
template <PixelFormat kFormat>
std::uint16_t smoothedBox(const std::uint8_t* data, const ImageLayout& l, int s, int u, int v,
                          int across_u, int across_v, std::uint8_t& luma) {
  const std::uint32_t n = 2 * static_cast<std::uint32_t>(s) + 1;
  std::uint32_t sy = 0, su = 0, sv = 0;
  for (int t = -s; t <= s; ++t) {
    const Yuv p = yuvAt<kFormat>(data, l, std::clamp(u + t * across_u, 0, l.width - 1),
                                 std::clamp(v + t * across_v, 0, l.height - 1));
    sy += p.y;
    su += p.u;
    sv += p.v;
  }
  luma = roundedMean(sy, n);
  return ColorTable::index(luma, roundedMean(su, n), roundedMean(sv, n));
}

// Class of pixel `p` of the frame at `data` (ScanPixel::offset semantics).
template <PixelFormat kFormat>
inline std::uint8_t classifyAt(const std::uint8_t* lut, const std::uint8_t* data,
                               const ImageLayout& l, const ScanPixel& p, std::uint8_t& luma,
                               std::uint16_t& box) {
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
    luma = static_cast<std::uint8_t>(y);
    box = static_cast<std::uint16_t>(((y >> 4) << 12) | ((u >> 2) << 6) | (v >> 2));
    return lut[box];
  } else if constexpr (kFormat == PixelFormat::kNv12) {
    const std::uint8_t* uv =
        data + l.chroma_offset + l.chroma_stride_bytes * (p.v >> 1) + (p.u & ~1);
    luma = data[p.offset];
    box = ColorTable::index(data[p.offset], uv[0], uv[1]);
    return lut[box];
  } else if constexpr (kFormat == PixelFormat::kRgb) {
    const std::uint8_t* q = data + p.offset;
    const Yuv c = rgbToYuv(q[0], q[1], q[2]);
    luma = c.y;
    box = ColorTable::index(c.y, c.u, c.v);
    return lut[box];
  } else {
    const std::uint8_t* q = data + p.offset;
    luma = q[0];
    box = ColorTable::index(q[0], q[1], q[2]);
    return lut[box];
  }
}

// f(std::integral_constant<PixelFormat, F>{}) for format F: a loop compiled
// per pixel format, chosen once per frame.
template <class F>
void withFormat(PixelFormat format, F f) {
  switch (format) {
    case PixelFormat::kYuyv:
      return f(std::integral_constant<PixelFormat, PixelFormat::kYuyv>{});
    case PixelFormat::kUyvy:
      return f(std::integral_constant<PixelFormat, PixelFormat::kUyvy>{});
    case PixelFormat::kNv12:
      return f(std::integral_constant<PixelFormat, PixelFormat::kNv12>{});
    case PixelFormat::kYuv444:
      return f(std::integral_constant<PixelFormat, PixelFormat::kYuv444>{});
    case PixelFormat::kRgb:
      return f(std::integral_constant<PixelFormat, PixelFormat::kRgb>{});
  }
}

// f(std::true_type{}) or f(std::false_type{}): a flag made a compile-time one.
template <class F>
void withFlag(bool flag, F f) {
  if (flag) {
    f(std::true_type{});
  } else {
    f(std::false_type{});
  }
}

// For a sum of three bytes (0..765): its rounded mean (roundedMean(sum, 3)),
// and that mean's bits of a colour-table box as Y, as U and as V
// (ColorTable::index is their or): table lookups in place of multiplies.
struct Mean3Table {
  std::array<std::uint8_t, 766> mean{};
  std::array<std::uint16_t, 766> y_bits{}, u_bits{}, v_bits{};
};
constexpr Mean3Table makeMean3Table() {
  Mean3Table t;
  for (std::uint32_t sum = 0; sum < 766; ++sum) {
    const std::uint8_t m = roundedMean(sum, 3);
    t.mean[sum] = m;
    t.y_bits[sum] = ColorTable::index(m, 0, 0);
    t.u_bits[sum] = ColorTable::index(0, m, 0);
    t.v_bits[sum] = ColorTable::index(0, 0, m);
  }
  return t;
}
constexpr Mean3Table kMean3 = makeMean3Table();

// Run-length encodes the n pixels of one ray (pixels px) onto `runs`;
// classOf(i, luma, box) gives the class of pixel i, and its luminance and
// colour-table box, kept in lumas[i] and boxes[i] when kKeepLuma / kKeepBoxes.
template <bool kKeepLuma, bool kKeepBoxes, class ClassOf>
inline void encodeRay(const ScanPixel* px, std::uint32_t n, ClassOf classOf, std::vector<Run>& runs,
                      std::uint8_t* lumas, std::uint16_t* boxes) {
  Run run;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint8_t luma = 0;
    std::uint16_t box = 0;
    const std::uint8_t c = classOf(i, luma, box);
    if constexpr (kKeepLuma) lumas[i] = luma;
    if constexpr (kKeepBoxes) boxes[i] = box;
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
  run.u1 = px[n - 1].u;
  run.v1 = px[n - 1].v;
  runs.push_back(run);
}

// smoothedBox for s = 1 in packed 4:2:2 (the preset's smoothing of a camera's
// YUYV or UYVY frame), away from the image's border: the three pixels read
// straight from their pair(s), as smoothedBox reads them (false at the border:
// smoothedBox clamps). Across a steep line (kAcrossU), left and right of pixel
// u: pairs u - 1, u, u + 1 share chroma two to one; across a flat one, above
// and below: three rows of the same pair.
// kChecked false: the ray's across_inside says the test cannot fail.
template <PixelFormat kFormat, bool kAcrossU, bool kChecked>
inline bool packedMean3(const std::uint8_t* data, const ImageLayout& l, const ScanPixel& p,
                        std::uint8_t& luma, std::uint16_t& box) {
  // Byte offsets of Y0, U, V in a pair; Y1 = Y0 + 2.
  constexpr int kY = kFormat == PixelFormat::kYuyv ? 0 : 1;
  constexpr int kU = kFormat == PixelFormat::kYuyv ? 1 : 0;
  constexpr int kV = kFormat == PixelFormat::kYuyv ? 3 : 2;
  const std::uint8_t* a = data + p.offset;  // the pixel's pair
  std::uint32_t sy, su, sv;
  if constexpr (kAcrossU) {
    // 1 <= u <= width - 2, in one comparison.
    if (kChecked && static_cast<unsigned>(p.u) - 1u >= static_cast<unsigned>(l.width - 2)) {
      return false;
    }
    // Even u: Y1 of the pair before, Y0 and Y1 of its own; odd u: Y0 and Y1
    // of its own, Y0 of the pair after. Without a branch (the parity of the
    // pixels along a line is not predictable): the other pair is 4 bytes
    // before or after, the three Y samples 2 bytes apart from 2 before or 0.
    const int odd = p.u & 1;
    // (Offsets summed first: no pointer before the frame is ever formed.)
    const std::uint8_t* y3 = a + (kY - 2 + 2 * odd);
    const std::uint8_t* other = a + (8 * odd - 4);
    sy = y3[0] + y3[2] + y3[4];
    su = 2u * a[kU] + other[kU];
    sv = 2u * a[kV] + other[kV];
  } else {
    if (kChecked && static_cast<unsigned>(p.v) - 1u >= static_cast<unsigned>(l.height - 2)) {
      return false;
    }
    const std::uint8_t* b = a - l.stride_bytes;
    const std::uint8_t* c = a + l.stride_bytes;
    const int y = kY + ((p.u & 1) << 1);
    sy = b[y] + a[y] + c[y];
    su = b[kU] + a[kU] + c[kU];
    sv = b[kV] + a[kV] + c[kV];
  }
  luma = kMean3.mean[sy];
  box = static_cast<std::uint16_t>(kMean3.y_bits[sy] | kMean3.u_bits[su] | kMean3.v_bits[sv]);
  return true;
}

// Classifies and encodes every scan line of a frame of format kFormat: each
// pixel by one table lookup of its colour or, with ScanOptions::smooth_px, of
// its mean across the line (the same smoothedBox as PixelClasses). What is the
// same for a whole ray (smoothing, its direction across, whether the rows
// above and below are prefetched) is decided once per ray, so that the
// per-pixel loop does not branch on it.
template <PixelFormat kFormat, bool kKeepLuma, bool kKeepBoxes>
void scanAll(const ScanGeometry& g, const std::uint8_t* lut, const std::uint8_t* data,
             std::vector<Run>& runs, std::vector<std::uint32_t>& first,
             std::vector<std::uint32_t>& count, bool prefetch, std::uint8_t* lumas,
             std::uint16_t* boxes) {
  // Scan pixels are mostly a row apart, so each is a new cache line that the
  // hardware prefetcher cannot guess; their addresses are known in advance. A
  // flat line's neighbours across lie on the rows above and below: their own.
  constexpr std::uint32_t kAhead = 12;
  constexpr bool kPacked = kFormat == PixelFormat::kYuyv || kFormat == PixelFormat::kUyvy;
  const ImageLayout& l = g.layout();
  const int s = g.smoothPx();
  const std::size_t prefetch_end = prefetch ? g.numPixels() : 0;
  const ScanPixel* all = g.allPixels();
  const std::ptrdiff_t rows = l.stride_bytes * s;
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const ScanRay& ray = g.rays()[k];
    first[k] = static_cast<std::uint32_t>(runs.size());
    count[k] = 0;
    if (!ray.in_view) continue;
    const ScanPixel* px = g.pixels(ray);
    const std::size_t base = ray.first_pixel;
    // Prefetches the pixel kAhead further (and, when rows_too is true, the
    // rows above and below it).
    const auto ahead = [&](std::uint32_t i, auto rows_too) {
      const std::size_t next = base + i + kAhead;
      if (next >= prefetch_end) return;
      const std::uint8_t* q = data + all[next].offset;
      __builtin_prefetch(q);
      if constexpr (decltype(rows_too)::value) {
        if (all[next].v >= s) __builtin_prefetch(q - rows);
        if (all[next].v + s < l.height) __builtin_prefetch(q + rows);
      }
    };
    using NoRows = std::false_type;
    using Rows = std::true_type;
    std::uint8_t* ray_lumas = kKeepLuma ? lumas + base : nullptr;
    std::uint16_t* ray_boxes = kKeepBoxes ? boxes + base : nullptr;
    const auto encode = [&](auto classOf) {
      encodeRay<kKeepLuma, kKeepBoxes>(px, ray.num_pixels, classOf, runs, ray_lumas, ray_boxes);
    };
    // The general mean, which also takes the image's border (clamped).
    const auto mean = [&](const ScanPixel& p, std::uint8_t& luma) {
      return smoothedBox<kFormat>(data, l, s, p.u, p.v, ray.across_u, ray.across_v, luma);
    };
    if (s == 0) {
      encode([&](std::uint32_t i, std::uint8_t& luma, std::uint16_t& box) {
        ahead(i, NoRows{});
        return classifyAt<kFormat>(lut, data, l, px[i], luma, box);
      });
    } else if (kPacked && s == 1) {
      // Steep (left and right) or flat (above and below); checked at the
      // image's border unless the ray lies inside it.
      const auto packed = [&](auto across_u, auto checked) {
        constexpr bool kAcrossU = decltype(across_u)::value, kChecked = decltype(checked)::value;
        encode([&](std::uint32_t i, std::uint8_t& luma, std::uint16_t& box) {
          ahead(i, std::integral_constant<bool, !kAcrossU>{});
          if (!packedMean3<kFormat, kAcrossU, kChecked>(data, l, px[i], luma, box)) {
            box = mean(px[i], luma);
          }
          return lut[box];
        });
      };
      withFlag(ray.across_u != 0, [&](auto across_u) {
        withFlag(!ray.across_inside, [&](auto checked) { packed(across_u, checked); });
      });
    } else if (ray.across_v != 0) {
      encode([&](std::uint32_t i, std::uint8_t& luma, std::uint16_t& box) {
        ahead(i, Rows{});
        box = mean(px[i], luma);
        return lut[box];
      });
    } else {
      encode([&](std::uint32_t i, std::uint8_t& luma, std::uint16_t& box) {
        ahead(i, NoRows{});
        box = mean(px[i], luma);
        return lut[box];
      });
    }
    count[k] = static_cast<std::uint32_t>(runs.size()) - first[k];
  }
}

// smoothedBox, by packedMean3 where that applies (packed 4:2:2, s = 1, one
// step across, away from the border): PixelClasses' mean at a pixel off the
// scan lines, the same as the scan's.
template <PixelFormat kFormat>
std::uint16_t anyMeanBox(const std::uint8_t* data, const ImageLayout& l, int s, int u, int v,
                         int across_u, int across_v, std::uint8_t& luma) {
  if constexpr (kFormat == PixelFormat::kYuyv || kFormat == PixelFormat::kUyvy) {
    const bool steep = std::abs(across_u) == 1 && across_v == 0;
    if (s == 1 && (steep || (across_u == 0 && std::abs(across_v) == 1))) {
      const ScanPixel p{static_cast<std::uint32_t>(l.stride_bytes * v + (u & ~1) * 2),
                        static_cast<std::uint16_t>(u), static_cast<std::uint16_t>(v)};
      std::uint16_t box = 0;
      if (steep ? packedMean3<kFormat, true, true>(data, l, p, luma, box)
                : packedMean3<kFormat, false, true>(data, l, p, luma, box)) {
        return box;
      }
    }
  }
  return smoothedBox<kFormat>(data, l, s, u, v, across_u, across_v, luma);
}

}  // namespace

PixelClasses::PixelClasses(const ScanGeometry& geometry, const ColorTable& table,
                           const ImageView& image)
    : data_(image.data),
      layout_(ImageLayout::of(image)),
      lut_(table.data()),
      smooth_px_(geometry.smoothPx()) {
  // The format's mean, chosen once.
  withFormat(layout_.format,
             [&](auto format) { mean_box_ = &anyMeanBox<decltype(format)::value>; });
}

std::uint8_t PixelClasses::classOf(int u, int v, int across_u, int across_v) const {
  std::uint8_t luma = 0;
  std::uint16_t box = 0;
  return classOf(u, v, across_u, across_v, luma, box);
}

std::uint8_t PixelClasses::classOf(int u, int v, int across_u, int across_v, std::uint8_t& luma,
                                   std::uint16_t& box) const {
  if (labels_ != nullptr) return labels_[labels_stride_ * v + u];
  if (lut_ == nullptr) return 0;
  box = meanBox(u, v, across_u, across_v, luma);
  return lut_[box];
}

std::uint16_t PixelClasses::meanBox(int u, int v, int across_u, int across_v,
                                    std::uint8_t& luma) const {
  return mean_box_(data_, layout_, smooth_px_, u, v, across_u, across_v, luma);
}

Status runLengthEncodeLabels(const ScanGeometry& geometry, const std::uint8_t* labels,
                             std::ptrdiff_t labels_stride, ScanRuns& out) {
  if (labels == nullptr || labels_stride < geometry.layout().width) {
    return Error{"label image is missing or its stride is below the width"};
  }
  out.prepare(geometry, false, false);
  for (std::size_t k = 0; k < geometry.rays().size(); ++k) {
    const ScanRay& ray = geometry.rays()[k];
    out.first_[k] = static_cast<std::uint32_t>(out.runs_.size());
    out.count_[k] = 0;
    if (!ray.in_view) continue;
    const ScanPixel* px = geometry.pixels(ray);
    encodeRay<false, false>(
        px, ray.num_pixels,
        [&](std::uint32_t i, std::uint8_t&, std::uint16_t&) {
          return labels[labels_stride * px[i].v + px[i].u];
        },
        out.runs_, nullptr, nullptr);
    out.count_[k] = static_cast<std::uint32_t>(out.runs_.size()) - out.first_[k];
  }
  return okStatus();
}

Status classifyScanLines(const ScanGeometry& geometry, const ColorTable& table,
                         const ImageView& image, ScanRuns& out, bool prefetch, bool keep_luma,
                         bool keep_boxes) {
  if (Status s = validate(image); !s) return s;
  if (!(ImageLayout::of(image) == geometry.layout())) {
    return Error{"image layout (size, stride or format) differs from the scan geometry's"};
  }
  out.prepare(geometry, keep_luma, keep_boxes);
  const std::uint8_t* lut = table.data();
  std::uint8_t* lumas = keep_luma ? out.luma_.data() : nullptr;
  std::uint16_t* boxes = keep_boxes ? out.boxes_.data() : nullptr;
  withFormat(image.format, [&](auto format) {
    withFlag(keep_luma, [&](auto luma) {
      withFlag(keep_boxes, [&](auto box) {
        scanAll<decltype(format)::value, decltype(luma)::value, decltype(box)::value>(
            geometry, lut, image.data, out.runs_, out.first_, out.count_, prefetch, lumas, boxes);
      });
    });
  });
  return okStatus();
}

}  // namespace vsonar
