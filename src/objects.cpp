#include "vsonar/objects.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "vsonar/config.hpp"

namespace vsonar {

void VisionFrame::reset(int num_rays, int num_types) {
  rays_.resize(static_cast<std::size_t>(num_rays));
  detections_.resize(static_cast<std::size_t>(num_rays) * num_types);
  num_types_ = num_types;
}

Result<ObjectIdentifier> ObjectIdentifier::create(const ColorOptions& colors,
                                                  const ObjectOptions& objects) {
  Config probe;  // validate() checks every reference
  probe.colors = colors;
  probe.objects = objects;
  if (Status s = validate(probe); !s) return Error{s.error()};
  ObjectIdentifier id;
  for (const std::string& f : objects.floor_classes) id.floor_[classId(colors, f)] = true;
  if (!objects.darker_type.empty()) {
    id.shade_type_ = objectTypeId(objects, objects.darker_type);
    id.shade_ = {objects.darker_min_width_rel, objects.darker_max_range_m, objects.darker_min_px,
                 objects.darker_ref_px,
                 static_cast<int>(std::lround(objects.darker_ratio * 256.0))};
  }
  for (const std::string& c : objects.near_ground_classes) id.ground_[classId(colors, c)] = true;
  id.near_ground_m_ = objects.near_ground_m;
  id.near_ground_share_ = objects.near_ground_share;
  id.near_ground_floor_px_ = objects.near_ground_floor_px;
  id.near_ground_gap_m_ = objects.near_ground_gap_m;
  for (const std::string& c : objects.near_ground_learn) id.learn_[classId(colors, c)] = true;
  id.learns_ = !objects.near_ground_learn.empty();
  if (!objects.floor_classes.empty())
    id.floor_id_ = static_cast<std::uint8_t>(classId(colors, objects.floor_classes.front()));
  for (const ObjectRule& r : objects.types) {
    Rule rule;
    for (const std::string& c : r.ok) rule.ok[classId(colors, c)] = true;
    rule.best = classId(colors, r.best);
    rule.several_ok = r.ok.size() > 1;
    rule.best_only[rule.best] = true;
    rule.k = r.k;
    rule.min_width_m = r.min_width_m;
    rule.min_width_rel = r.min_width_rel;
    rule.min_across_m = r.min_across_m;
    rule.max_floor_after = r.max_floor_after;
    rule.floor_after_px = r.floor_after_px;
    rule.min_best_to_floor_after = r.min_best_to_floor_after;
    for (const std::string& c : r.edge_of) rule.edge_of[classId(colors, c)] = true;
    rule.edge_px = r.edge_px;
    rule.bridge_px = r.bridge_px;
    rule.bridges.fill(r.bridge_over.empty());
    for (const std::string& c : r.bridge_over) rule.bridges[classId(colors, c)] = true;
    rule.unless = r.unless.empty() ? -1 : objectTypeId(objects, r.unless);
    rule.occludes = r.occludes;
    for (const std::string& p : r.peek_types) rule.peek.push_back(objectTypeId(objects, p));
    rule.peek_px = r.peek_px;
    rule.peek_m = r.peek_m;
    id.rules_.push_back(rule);
    id.names_.push_back(r.name);
  }
  return id;
}

namespace {

// Where a walk across the line starts on the set of runs a..b: its middle
// pixel, or, when that lies in a bridged run of another class, the last pixel
// of the ok run before it (a band across the ray must not close the walk).
// The last run of the maximal set of consecutive ok runs that starts at the ok
// run j, across bridged short runs of other classes (identify() forms these).
template <class Rule>
std::uint32_t setEnd(const Rule& rule, const Run* runs, std::uint32_t n, std::uint32_t j) {
  std::uint32_t last = j;
  for (;;) {
    if (last + 1 < n && rule.ok[runs[last + 1].class_id]) {
      ++last;
    } else if (rule.bridge_px > 0 && last + 2 < n && runs[last + 1].count <= rule.bridge_px &&
               rule.bridges[runs[last + 1].class_id] && rule.ok[runs[last + 2].class_id]) {
      last += 2;
    } else {
      break;
    }
  }
  if (!rule.several_ok) return last;
  // Of several ok classes, a set that fails the count may have a part that
  // passes: a white wall under a room the table calls unknown. The set is
  // then its prefix that ends on a run of `best` with the most `best` pixels
  // more than others (the nearest such prefix), when that reaches k.
  int diff = 0, most = 0;
  std::uint32_t end = last;
  for (std::uint32_t q = j; q <= last; ++q) {
    const bool best = runs[q].class_id == rule.best;
    diff += best ? static_cast<int>(runs[q].count) : -static_cast<int>(runs[q].count);
    if (best && diff > most) {
      most = diff;
      end = q;
    }
  }
  return diff >= rule.k || most < rule.k ? last : end;
}

// The detection of the set of pixels first..last of `ray`: at the boundary
// before its first pixel.
Detection setDetection(const ScanGeometry& g, const ScanRay& ray, std::uint32_t first,
                       std::uint32_t last) {
  Detection d;
  d.valid = true;
  d.first_pixel = first;
  d.last_pixel = last;
  d.at_near_edge = first == 0;
  d.range_m = g.rangeBefore(ray, first);
  d.x_m = d.range_m * ray.cos;
  d.y_m = d.range_m * ray.sin;
  d.u = g.pixels(ray)[first].u;
  d.v = g.pixels(ray)[first].v;
  return d;
}

template <class Rule>
std::uint32_t walkStartPixel(const Rule& rule, const Run* runs, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t mid = (runs[a].first + runs[b].first + runs[b].count - 1) / 2;
  std::uint32_t j = a;
  while (j < b && runs[j].first + runs[j].count <= mid) ++j;
  if (rule.ok[runs[j].class_id] || j == a) return mid;
  return runs[j].first - 1;  // runs[j - 1] is ok: bridged runs lie between ok runs
}

// The last run of the lead of the set of runs a..b: its runs before the first
// run of another class than `best` longer than kLeadNoisePx (noise).
constexpr std::uint32_t kLeadNoisePx = 2;
template <class Rule>
std::uint32_t leadEnd(const Rule& rule, const Run* runs, std::uint32_t a, std::uint32_t b) {
  std::uint32_t lead = a;
  while (lead < b &&
         (runs[lead + 1].class_id == rule.best || runs[lead + 1].count <= kLeadNoisePx)) {
    ++lead;
  }
  return lead;
}

// The second pixel a walk across starts from: the middle of the set's lead,
// when the lead is a thing of its own (at least k, and 3, pixels) and not the
// whole set; else the set's middle pixel. A line seen end-on that runs into a
// box is a set of white, then unknown: wide across in the box, thin in its lead.
template <class Rule>
std::uint32_t baseWalkPixel(const Rule& rule, const Run* runs, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lead = leadEnd(rule, runs, a, b);
  const std::uint32_t size = runs[lead].first + runs[lead].count - runs[a].first;
  if (lead == b || size < static_cast<std::uint32_t>(std::max(rule.k, 3)))
    return walkStartPixel(rule, runs, a, b);
  return walkStartPixel(rule, runs, a, lead);
}

}  // namespace

bool ObjectIdentifier::passes(const Rule& rule, Frame f, const ScanRay& ray, RayRuns r,
                              Candidate c, int floor_after, int bridge_px) const {
  const ScanGeometry& g = f.g;
  const Run* runs = r.runs;
  int best = 0, other = 0;
  for (std::uint32_t j = c.first_run; j <= c.last_run; ++j) {
    // Inside a set only runs it was formed across (bridge_px: the bridging of
    // the rule that formed it, also for the `unless` rule checked on it) may be
    // not ok.
    if (!rule.ok[runs[j].class_id] &&
        (j == c.first_run || j == c.last_run || runs[j].count > bridge_px)) {
      return false;
    }
    (runs[j].class_id == rule.best ? best : other) += runs[j].count;
  }
  if (best - other < rule.k) return false;
  const std::uint32_t first = runs[c.first_run].first;
  const std::uint32_t end = runs[c.last_run].first + runs[c.last_run].count;  // one past
  const int size = static_cast<int>(end - first);
  if (rule.edge_px > 0 && size <= rule.edge_px) {
    // Mixed pixels at the blurred edge of a run of another class.
    const bool before = c.first_run > 0 && rule.edge_of[runs[c.first_run - 1].class_id];
    const bool after = c.last_run + 1 < r.n && rule.edge_of[runs[c.last_run + 1].class_id];
    if (before || after) return false;
  }
  if (rule.min_width_m > 0.0 || rule.min_width_rel > 0.0) {
    // A set that runs to the end of the view may rise beyond it: only the
    // absolute width applies to it.
    const bool to_end = end >= ray.num_pixels;
    const double near = g.rangeBefore(ray, first);
    const double far = to_end ? ray.far_m : g.rangeBefore(ray, end);
    if (far - near < std::max(rule.min_width_m, to_end ? 0.0 : rule.min_width_rel * near)) {
      return false;
    }
  }
  if (rule.max_floor_after < 1.0) {
    // The pixels right after the set: as many as it has (at least k); those
    // beyond the end of the view are not floor.
    const int as_set = rule.floor_after_px > 0 ? std::min(size, rule.floor_after_px) : size;
    const int window = std::max(as_set, std::max(rule.k, 1));
    int seen = 0, floor = 0;
    for (std::uint32_t j = c.last_run + 1; j < r.n && seen < window; ++j) {
      const int take = std::min<int>(runs[j].count, window - seen);
      seen += take;
      if (floor_[runs[j].class_id]) floor += take;
    }
    if (floor > rule.max_floor_after * window) return false;
  }
  if (rule.min_best_to_floor_after > 0.0 && best < rule.min_best_to_floor_after * floor_after) {
    return false;
  }
  if (rule.min_across_m > 0.0 && f.pixels.known()) {
    // Wide across at its middle and at its lead: a line seen end-on that runs
    // into something of another ok class is wide only beyond its lead. (Last
    // of the tests on the set itself: the walks read pixels, the rest runs.)
    const std::uint32_t mid = walkStartPixel(rule, runs, c.first_run, c.last_run);
    const std::uint32_t base = baseWalkPixel(rule, runs, c.first_run, c.last_run);
    if (!wideAcross(rule, f, ray, mid)) return false;
    if (base != mid && !wideAcross(rule, f, ray, base)) return false;
  }
  if (rule.unless >= 0 &&
      passes(rules_[static_cast<std::size_t>(rule.unless)], f, ray, r, c, floor_after, bridge_px)) {
    return false;
  }
  return true;
}

namespace {

constexpr int kMaxGap = 2;  // other pixels (noise) a walk across steps over

// How many pixels a walk across may take from scan pixel p to cover `metres`
// of floor at the floor's scale there (the ground step of one pixel across,
// with a margin of half), gaps included; -1 when the step leaves the floor
// (the horizon): wide.
int reachPx(const PlacedCamera& camera, const ScanRay& ray, const ScanPixel& p, double metres) {
  const std::optional<Eigen::Vector3d> a = camera.pixelToGround(Eigen::Vector2d(p.u, p.v));
  const std::optional<Eigen::Vector3d> b =
      camera.pixelToGround(Eigen::Vector2d(p.u + ray.across_u, p.v + ray.across_v));
  if (!a || !b) return -1;
  const double step = (*b - *a).norm();
  // 1.5x: the step grows or shrinks along the walk (roll, distortion).
  const double n = step > 0.0 ? std::ceil(1.5 * metres / step) : 1e9;
  return static_cast<int>(std::min(n, 4096.0)) + kMaxGap;
}

}  // namespace

void ObjectIdentifier::walkStarts(const ScanGeometry& g, const ScanRuns& scan,
                                  std::vector<WalkStart>& out) const {
  out.clear();
  double metres = 0.0;
  for (const Rule& r : rules_) metres = std::max(metres, r.min_across_m);
  // A rule's sets are walked if it or a rule in its `unless` chain walks
  // (validate() keeps the chains free of cycles).
  auto walks = [&](const Rule& r) {
    for (const Rule* x = &r;; x = &rules_[static_cast<std::size_t>(x->unless)]) {
      if (x->min_across_m > 0.0) return true;
      if (x->unless < 0) return false;
    }
  };
  for (const Rule& rule : rules_) {
    if (!walks(rule)) continue;
    for (std::size_t k = 0; k < g.rays().size(); ++k) {
      const Run* runs = scan.runs(static_cast<int>(k));
      const std::uint32_t n = scan.numRuns(static_cast<int>(k));
      const ScanRay& ray = g.rays()[k];
      auto start = [&](std::uint32_t i) {
        out.push_back({static_cast<int>(k), i, reachPx(g.camera(), ray, g.pixels(ray)[i], metres)});
      };
      auto middle = [&](std::uint32_t a, std::uint32_t b) {  // as passes() walks
        const std::uint32_t mid = walkStartPixel(rule, runs, a, b);
        const std::uint32_t base = baseWalkPixel(rule, runs, a, b);
        start(mid);
        if (base != mid) start(base);
      };
      // The sets identify() forms: maximal across bridged runs, and the
      // unbridged pieces within them (tried only where the rule bridges).
      for (std::uint32_t j = 0; j < n; ++j) {
        if (!rule.ok[runs[j].class_id]) continue;
        if (rule.several_ok && runs[j].class_id != rule.best) continue;
        const std::uint32_t last = setEnd(rule, runs, n, j);
        middle(j, last);
        // Learned ground colours (near_ground_learn) may cut the set
        // anywhere: a walk may start at any of its pixels.
        bool learnable = false;
        for (std::uint32_t q = j; learns_ && q <= last; ++q)
          learnable = learnable || learn_[runs[q].class_id];
        if (learnable) {
          for (std::uint32_t i = runs[j].first; i < runs[last].first + runs[last].count; ++i)
            start(i);
        }
        for (std::uint32_t q = j; rule.bridge_px > 0 && q <= last; ++q) {
          if (!rule.ok[runs[q].class_id]) continue;
          const std::uint32_t first = q;
          while (q + 1 <= last && rule.ok[runs[q + 1].class_id]) ++q;
          middle(first, q);
        }
        // Several ok classes: identify() may try a set from any later run of
        // `best` (after a set's lead); every such set is walked.
        if (!rule.several_ok) j = last;
      }
    }
  }
}

bool ObjectIdentifier::wideAcross(const Rule& rule, Frame f, const ScanRay& ray,
                                  std::uint32_t i) {
  const ScanPixel& p = f.g.pixels(ray)[i];
  const PlacedCamera& camera = f.g.camera();
  const int reach = reachPx(camera, ray, p, rule.min_across_m);
  if (reach < 0) return true;  // rises above the horizon: not flat
  const int w = f.pixels.width(), h = f.pixels.height();
  const int au = ray.across_u, av = ray.across_v;
  // The two walks' last pixels of the set's classes, and their floor points.
  // Through a pinhole the points lie on one floor line, so the width only
  // grows along a walk: it is measured every kCheckPx steps and at each walk's
  // end (each point costs a ray through the camera), which answers as
  // measuring every step (nearly so through a distorting lens, whose image row
  // is a curve on the floor).
  constexpr int kCheckPx = 4;
  const Eigen::Vector3d centre = *camera.pixelToGround(Eigen::Vector2d(p.u, p.v));
  Eigen::Vector3d ends[2] = {centre, centre};
  for (int side = 0; side < 2; ++side) {
    const int step = side == 0 ? -1 : 1;
    // last: the walk's last pixel of the best class; measured: the one ends[side] is of.
    int gap = 0, last = 0, measured = 0;
    bool closed = false;
    // ends[side] from the last pixel; false when it is at or above the horizon.
    const auto measure = [&]() {
      if (last == measured) return true;
      measured = last;
      const std::optional<Eigen::Vector3d> q =
          camera.pixelToGround(Eigen::Vector2d(p.u + step * last * au, p.v + step * last * av));
      if (!q) return false;
      ends[side] = *q;
      return true;
    };
    for (int t = 1; t <= reach && !closed; ++t) {
      const int u = p.u + step * t * au, v = p.v + step * t * av;
      if (u < 0 || v < 0 || u >= w || v >= h) break;  // runs out of the image: open
      // Over the best class only (other pixels of up to kMaxGap: noise): a
      // line's end that touches a mat the table calls unknown, an ok class
      // of a wall, is not made wide by the mat.
      if (!rule.best_only[f.pixels.classOf(u, v, au, av)]) {
        closed = ++gap > kMaxGap;
        continue;
      }
      gap = 0;
      last = t;
      if (t % kCheckPx != 0) continue;
      if (!measure()) return true;  // rises above the horizon: open
      if ((ends[1] - ends[0]).norm() >= rule.min_across_m) return true;
    }
    if (!measure()) return true;
    if ((ends[1] - ends[0]).norm() >= rule.min_across_m) return true;
    // Open (the image's side, or as far as the floor's scale says is
    // enough): wide.
    if (!closed) return true;
  }
  return false;
}

std::uint32_t ObjectIdentifier::nearGroundEnd(const ScanGeometry& g, const ScanRay& ray,
                                              const Run* runs, std::uint32_t n) const {
  // A strip of floor at the near edge, up to near_ground_gap_m: ground the
  // robot is about to step on.
  std::uint32_t j0 = 0;
  if (n > 1 && floor_[runs[0].class_id] &&
      g.rangeBefore(ray, runs[1].first) - ray.near_m <= near_ground_gap_m_) {
    j0 = 1;
  }
  if (n == 0 || !ground_[runs[j0].class_id]) return 0;
  const double start = g.rangeBefore(ray, runs[j0].first);
  // Ground classes, with noise: runs of other classes of at most this many
  // pixels. Anything else before the floor (an object on or at the mat) ends
  // the test: the ray is left as it is.
  constexpr int kNoisePx = 2;
  for (std::uint32_t j = j0 + 1; j < n; ++j) {
    const Run& r = runs[j];
    if (floor_[r.class_id]) {
      if (r.count < near_ground_floor_px_) continue;  // floor speckle on the stretch
      return g.rangeBefore(ray, r.first) - start >= near_ground_m_ ? j : 0;
    }
    if (!ground_[r.class_id] && r.count > kNoisePx) return 0;
  }
  return 0;  // no floor after it: whatever it is, it is not ground under the robot
}

namespace {

// The darker rule's reference, full: y replaces the oldest of the n values in
// `ring` (ring[oldest]), whose sum is `sum`; returns the new sum.
inline int replaceOldest(std::array<int, kMaxDarkerRefPx>& ring, int& oldest, int& sum, int n,
                         int y) {
  int& slot = ring[static_cast<std::size_t>(oldest)];
  sum += y - slot;
  slot = y;
  if (++oldest == n) oldest = 0;
  return sum;
}

// The darker rule's walk over floor of its own shade takes a stretch whole
// when it can, else in chunks of up to kChunkPx pixels; shorter ones than
// kMinChunkPx (at least kMaxDarkerRefPx, which pushLast needs) are walked
// pixel by pixel.
constexpr std::uint32_t kChunkPx = 32;
constexpr std::uint32_t kMinChunkPx = 16;
static_assert(kMinChunkPx >= static_cast<std::uint32_t>(kMaxDarkerRefPx));

// Whether no pixel of luma[0..n) can be darker than ratio_q8/256 of the mean
// of the reference (the ref_px values of `ring`) as it moves along them: that mean
// never exceeds the brightest value in the ring or the stretch, so the darkest
// pixel at or above ratio · that value is enough. (Min and max over bytes are
// vector instructions: a fraction of the walk they spare.)
inline bool noneDarker(const std::uint8_t* luma, std::uint32_t n,
                       const std::array<int, kMaxDarkerRefPx>& ring, int ref_px, int ratio_q8) {
  std::uint8_t lo = 255, hi = 0;
  for (std::uint32_t q = 0; q < n; ++q) {
    lo = std::min(lo, luma[q]);
    hi = std::max(hi, luma[q]);
  }
  int top = hi;
  for (int q = 0; q < ref_px; ++q) top = std::max(top, ring[static_cast<std::size_t>(q)]);
  return lo * 256 >= ratio_q8 * top;
}

// What pushing luma[0..n) (n >= ref_px) into the full ring one by one with
// replaceOldest would leave, up to a rotation: the ring keeps only the last
// ref_px values, and nothing reads it but in order from the oldest index. So
// those values are written in order from that index, which stays where it is
// (n pushes would rotate the slots by n mod ref_px and move the index with
// them); the sum is theirs.
inline void pushLast(std::array<int, kMaxDarkerRefPx>& ring, int oldest, int& sum, int ref_px,
                     const std::uint8_t* luma, std::uint32_t n) {
  const auto keep = static_cast<std::uint32_t>(ref_px);
  auto at = static_cast<std::uint32_t>(oldest);
  sum = 0;
  for (std::uint32_t q = n - keep; q < n; ++q) {
    ring[at] = luma[q];
    sum += luma[q];
    if (++at == keep) at = 0;
  }
}

}  // namespace

void ObjectIdentifier::floorShade(const ScanGeometry& g, const ScanRay& ray,
                                  const std::uint8_t* luma, const Run* runs, std::uint32_t n,
                                  Detection& d) const {
  const std::uint32_t limit = d.valid ? d.first_pixel : ray.num_pixels;
  // The reference: the last ref_px floor pixels of the floor's own shade (a
  // ring, ring[oldest] the oldest once it is full), so that light changing
  // slowly along the ray moves it along.
  std::array<int, kMaxDarkerRefPx> ring{};
  const int ref_px = shade_.ref_px;
  const int ratio_q8 = shade_.ratio_q8;
  const int y_scale = ref_px * 256;
  // A pixel is darker when y < ratio · (ref_sum / ref_px), in integers:
  // y · ref_px · 256 < ratio_q8 · ref_sum; -1 (no pixel) until the ring is full.
  int filled = 0, oldest = 0, ref_sum = 0, darker_below = -1;
  std::uint32_t set_first = 0, set_last = 0;
  int set_px = 0, gap = 0;
  bool in_set = false;
  // The set as a detection, if it is big enough and rises; a set that runs to
  // the end of the view rises beyond it as far as it is concerned.
  const auto report = [&](bool to_end) {
    if (!in_set || set_px < shade_.min_px) return false;
    const double near = g.rangeBefore(ray, set_first);
    if (near > shade_.max_range_m) return false;
    const double far = to_end ? ray.far_m : g.rangeBefore(ray, set_last + 1);
    if (far - near < shade_.min_width_rel * near) return false;
    d = setDetection(g, ray, set_first, set_last);
    return true;
  };
  // Pixels first..last join the set (begin it, if there is none).
  const auto join = [&](std::uint32_t first, std::uint32_t last) {
    if (!in_set) {
      in_set = true;
      set_first = first;
      set_px = 0;
    }
    set_last = last;
    set_px += static_cast<int>(last - first + 1);
    gap = 0;
  };
  const Rule& own = rules_[static_cast<std::size_t>(shade_type_)];
  constexpr int kNoisePx = 2;  // pixels of another class or shade inside a set
  for (std::uint32_t j = 0; j < n && runs[j].first < limit; ++j) {
    const Run& r = runs[j];
    if (!floor_[r.class_id]) {
      // Pixels of the type's own classes belong to the set whatever their
      // shade: a dark box the table calls partly floor, partly unknown.
      if (own.ok[r.class_id]) {
        join(r.first, std::min<std::uint32_t>(r.first + r.count, limit) - 1);
        continue;
      }
      if (in_set && r.count <= kNoisePx) continue;
      if (report(false)) return;
      in_set = false;
      continue;
    }
    const std::uint32_t end = std::min<std::uint32_t>(r.first + r.count, limit);
    bool whole_tried = false;  // the rest of the run at once: once per run, then chunks
    for (std::uint32_t i = r.first; i < end; ++i) {
      if (!in_set && filled == ref_px) {
        // Floor of its own shade, outside a set (most of a ray's floor): only
        // the reference moves. A chunk in which no pixel can be darker moves
        // it at once; otherwise pixel by pixel, in registers, up to the first
        // darker one. (darker_below is ratio_q8 · ref_sum once the ring is full.)
        while (i < end) {
          const std::uint32_t rest = end - i;
          std::uint32_t chunk = std::min(rest, kChunkPx);
          bool none = false;
          if (!whole_tried && rest > kChunkPx &&
              noneDarker(luma + i, rest, ring, ref_px, ratio_q8)) {
            none = true;
            chunk = rest;
          } else if (chunk >= kMinChunkPx) {
            none = noneDarker(luma + i, chunk, ring, ref_px, ratio_q8);
          }
          whole_tried = true;
          if (none) {
            pushLast(ring, oldest, ref_sum, ref_px, luma + i, chunk);
            i += chunk;
            continue;
          }
          int sum = ref_sum, old = oldest, below = ratio_q8 * ref_sum;
          const std::uint32_t stop = i + chunk;
          for (; i < stop; ++i) {
            const int y = luma[i];
            if (y * y_scale < below) break;
            below = ratio_q8 * replaceOldest(ring, old, sum, ref_px, y);
          }
          ref_sum = sum;
          oldest = old;
          if (i < stop) break;  // luma[i] is darker
        }
        darker_below = ratio_q8 * ref_sum;
        gap = 0;
        if (i == end) break;
      }
      const int y = luma[i];
      if (y * y_scale < darker_below) {
        join(i, i);
        continue;
      }
      if (in_set) {
        if (++gap <= kNoisePx) continue;
        if (report(false)) return;
        in_set = false;
      }
      gap = 0;
      if (filled < ref_px) {
        ring[static_cast<std::size_t>(filled++)] = y;
        ref_sum += y;
        if (filled == ref_px) darker_below = ratio_q8 * ref_sum;
        continue;
      }
      darker_below = ratio_q8 * replaceOldest(ring, oldest, ref_sum, ref_px, y);
    }
  }
  report(limit >= ray.num_pixels && in_set && set_last + 1 + static_cast<std::uint32_t>(gap) >= limit);
}

void ObjectIdentifier::relabelLearned(const ScanGeometry& g, const ScanRay& ray, const Run* runs,
                                      std::uint32_t n, const std::uint16_t* pixel_boxes,
                                      const std::bitset<65536>& learned,
                                      std::vector<Run>& out) const {
  out.clear();
  const ScanPixel* px = g.pixels(ray);
  // Appends pixels first..first+count-1 of class c, merged with the run before
  // when it is of the same class.
  const auto append = [&](std::uint8_t c, std::uint32_t first, std::uint32_t count) {
    const ScanPixel& last = px[first + count - 1];
    if (!out.empty() && out.back().class_id == c) {
      out.back().count = static_cast<std::uint16_t>(out.back().count + count);
    } else {
      const ScanPixel& p = px[first];
      out.push_back({c, static_cast<std::uint16_t>(first), static_cast<std::uint16_t>(count), p.u,
                     p.v, 0, 0});
    }
    out.back().u1 = last.u;
    out.back().v1 = last.v;
  };
  for (std::uint32_t j = 0; j < n; ++j) {
    const Run& r = runs[j];
    if (!learn_[r.class_id]) {
      append(r.class_id, r.first, r.count);
      continue;
    }
    for (std::uint32_t i = r.first; i < r.first + r.count; ++i) {
      append(learned[pixel_boxes[i]] ? floor_id_ : r.class_id, i, 1);
    }
  }
}

void ObjectIdentifier::identify(const ScanGeometry& g, const ScanRuns& scan, VisionFrame& out,
                                const PixelClasses& pixels, bool near_ground) const {
  const Frame frame{g, pixels};
  const int num_types = numTypes();
  out.reset(static_cast<int>(g.rays().size()), num_types);
  // Ground the robot stands on must show on enough of the rays in view: an
  // object near the robot, narrower than the view, leaves the other rays alone.
  std::vector<std::uint32_t>& ground_end = out.identifyScratch();  // per ray; 0: none
  ground_end.resize(g.rays().size());  // allocates when the geometry changes only
  // `under`: what the robot stands on, the rays whose stretch begins at the
  // near edge (not after the gap's strip of floor: ground it is about to step on).
  int in_view = 0, on_ground = 0, under = 0;
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const ScanRay& ray = g.rays()[k];
    ground_end[k] = 0;
    if (!ray.in_view) continue;
    ++in_view;
    const Run* runs = scan.runs(static_cast<int>(k));
    ground_end[k] = nearGroundEnd(g, ray, runs, scan.numRuns(static_cast<int>(k)));
    on_ground += ground_end[k] > 0;
    under += ground_end[k] > 0 && !floor_[runs[0].class_id];  // > 0: the ray has runs
  }
  out.setNearGroundShare(in_view > 0 ? static_cast<double>(under) / in_view
                                     : std::numeric_limits<double>::quiet_NaN());
  const bool standing_on_ground =
      near_ground && on_ground > 0 && on_ground >= near_ground_share_ * in_view;
  // The colours of that ground (near_ground_learn): the boxes of its pixels.
  bool learned = learns_ && standing_on_ground && scan.hasBoxes();
  std::bitset<65536>& boxes = out.learnedBoxes();
  std::vector<Run>& relabelled = out.learnedRuns();
  // Sized in every frame, learning or not: no frame allocates later.
  if (learns_) relabelled.reserve(g.pixelCapacity());  // at most a run per pixel of a ray
  if (learned) {
    boxes.reset();
    bool any = false;
    for (std::size_t k = 0; k < g.rays().size(); ++k) {
      if (ground_end[k] == 0) continue;
      const std::uint16_t* pixel_boxes = scan.boxes(g.rays()[k]);
      const Run* runs = scan.runs(static_cast<int>(k));
      // Only a stretch mostly of learned classes: the few unknown pixels of
      // a mat the table calls white are its noise, of colours between the
      // mat's and the floor's, that a white wall's edges share.
      std::uint32_t learnable = 0, other = 0;  // pixels; the floor's are neither
      for (std::uint32_t j = 0; j < ground_end[k]; ++j) {
        if (learn_[runs[j].class_id]) {
          learnable += runs[j].count;
        } else if (!floor_[runs[j].class_id]) {
          other += runs[j].count;
        }
      }
      if (learnable < other) continue;
      for (std::uint32_t j = 0; j < ground_end[k]; ++j) {
        if (!learn_[runs[j].class_id]) continue;
        for (std::uint32_t i = runs[j].first; i < runs[j].first + runs[j].count; ++i) {
          boxes[pixel_boxes[i]] = true;
          any = true;
        }
      }
    }
    learned = any;  // nothing learned: the runs stay as they are
  }
  for (std::size_t k = 0; k < g.rays().size(); ++k) {
    const ScanRay& ray = g.rays()[k];
    RayResult& result = out.ray(static_cast<int>(k));
    result = RayResult{};
    result.angle_rad = ray.angle_rad;
    for (int t = 0; t < num_types; ++t) out.at(static_cast<int>(k), t).valid = false;
    if (!ray.in_view) continue;
    result.in_view = true;
    result.visible_start_m = ray.near_m;

    const Run* runs = scan.runs(static_cast<int>(k));
    std::uint32_t n = scan.numRuns(static_cast<int>(k));
    // Ground the robot stands on: identification starts where the floor does.
    if (const std::uint32_t j0 = ground_end[k]; standing_on_ground && j0 > 0) {
      result.visible_start_m = g.rangeBefore(ray, runs[j0].first);
      runs += j0;
      n -= j0;
    }
    if (learned) {
      relabelLearned(g, ray, runs, n, scan.boxes(ray), boxes, relabelled);
      runs = relabelled.data();
      n = static_cast<std::uint32_t>(relabelled.size());
    }
    int floor_total = 0;
    for (std::uint32_t j = 0; j < n; ++j)
      floor_total += floor_[runs[j].class_id] ? runs[j].count : 0;

    for (int t = 0; t < num_types; ++t) {
      const Rule& rule = rules_[static_cast<std::size_t>(t)];
      int floor_through = 0;  // floor pixels up to the current run
      std::uint32_t j = 0;
      while (j < n) {
        // A set of several ok classes begins with its best (a white set).
        if (!rule.ok[runs[j].class_id] || (rule.several_ok && runs[j].class_id != rule.best)) {
          floor_through += floor_[runs[j].class_id] ? runs[j].count : 0;
          ++j;
          continue;
        }
        const std::uint32_t last = setEnd(rule, runs, n, j);
        // The bridged set first; if it fails, the unbridged sets within it,
        // near to far (bridging must not lose what the paper's sets find).
        const int floor_before = floor_through;
        for (std::uint32_t q = j; q <= last; ++q)
          floor_through += floor_[runs[q].class_id] ? runs[q].count : 0;
        Candidate c{j, last};
        bool found =
            passes(rule, frame, ray, {runs, n}, c, floor_total - floor_through, rule.bridge_px);
        if (!found && rule.bridge_px > 0 && last > j + 1) {  // it bridged something
          int through = floor_before;  // floor pixels up to the piece's end
          for (std::uint32_t q = j; q <= last && !found; ++q) {
            through += floor_[runs[q].class_id] ? runs[q].count : 0;
            if (!rule.ok[runs[q].class_id]) continue;
            const std::uint32_t first = q;
            while (q + 1 <= last && rule.ok[runs[q + 1].class_id]) {
              ++q;
              through += floor_[runs[q].class_id] ? runs[q].count : 0;
            }
            c = Candidate{first, q};
            found = passes(rule, frame, ray, {runs, n}, c, floor_total - through, 0);
          }
        }
        if (found) {
          out.at(static_cast<int>(k), t) =
              setDetection(g, ray, runs[c.first_run].first,
                           runs[c.last_run].first + runs[c.last_run].count - 1u);
          break;
        }
        if (rule.several_ok) {
          // What follows its lead may be a set of its own: a wall behind a
          // border line and a strip the table calls unknown.
          const std::uint32_t lead = leadEnd(rule, runs, j, last);
          if (lead < last) {
            floor_through = floor_before;
            for (std::uint32_t q = j; q <= lead; ++q)
              floor_through += floor_[runs[q].class_id] ? runs[q].count : 0;
            j = lead + 1;
            continue;
          }
        }
        j = last + 1;
      }
    }

    if (shade_type_ >= 0 && scan.luma(ray) != nullptr) {
      floorShade(g, ray, scan.luma(ray), runs, n, out.at(static_cast<int>(k), shade_type_));
    }

    // Peek ahead: an obstacle followed closely by an identifiable type becomes
    // that type, at the obstacle's (nearer) range.
    for (int t = 0; t < num_types; ++t) {
      const Rule& rule = rules_[static_cast<std::size_t>(t)];
      Detection& d = out.at(static_cast<int>(k), t);
      if (!d.valid || rule.peek.empty()) continue;
      for (int p : rule.peek) {
        Detection& e = out.at(static_cast<int>(k), p);
        if (!e.valid || e.first_pixel < d.first_pixel ||
            e.first_pixel > d.last_pixel + 1u + static_cast<std::uint32_t>(rule.peek_px)) {
          continue;
        }
        // Depth: the floor between the obstacle's end and the other's start.
        if (rule.peek_m >= 0.0 && e.first_pixel > d.last_pixel + 1u &&
            g.rangeBefore(ray, e.first_pixel) - g.rangeBefore(ray, d.last_pixel + 1u) >
                rule.peek_m) {
          continue;
        }
        e.range_m = d.range_m;
        e.x_m = d.x_m;
        e.y_m = d.y_m;
        e.u = d.u;
        e.v = d.v;
        e.first_pixel = d.first_pixel;
        e.at_near_edge = d.at_near_edge;
        d = Detection{};
        break;
      }
    }

    result.visible_end_m = ray.far_m;
    for (int t = 0; t < num_types; ++t) {
      const Detection& d = out.at(static_cast<int>(k), t);
      if (d.valid && rules_[static_cast<std::size_t>(t)].occludes &&
          d.range_m < result.visible_end_m) {
        result.visible_end_m = d.range_m;
      }
    }
  }
}

}  // namespace vsonar
