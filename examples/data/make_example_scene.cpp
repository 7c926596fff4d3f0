// Makes the labelled example scenes in examples/data: a RoboCup-style view of a
// green carpet with a white wall and stripe, goals, a ball, robots and an
// unknown box, with lighting falloff, blur and sensor noise, plus a label mask
// painted in the classes' display_rgb of config/robocup_aibo.yaml (edges of
// surfaces left unlabelled, as a person labelling by hand would).
//
//   vsonar_example_scene OUT_DIR     writes field_train.png, field_train_labels.png,
//                                    field_test.png, field_test_labels.png
//
// The files are kept in git; rerun this only to change them. The simulator
// (sim/) will replace this hand-made scene as the source of training images.
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace {

struct Surface {
  cv::Vec3b rgb;    // colour in the scene
  cv::Vec3b label;  // display_rgb of its class in config/robocup_aibo.yaml
};

const Surface kRoom{{168, 158, 148}, {128, 128, 128}};   // unknown
const Surface kCarpet{{58, 138, 66}, {0, 160, 0}};       // floor_green
const Surface kWhite{{236, 236, 230}, {255, 255, 255}};  // white
const Surface kOrange{{250, 118, 28}, {255, 128, 0}};    // orange
const Surface kCyan{{52, 186, 208}, {0, 200, 255}};      // cyan
const Surface kYellow{{232, 206, 44}, {255, 230, 0}};    // yellow
const Surface kRed{{204, 36, 48}, {220, 0, 0}};          // red
const Surface kBlue{{36, 56, 176}, {0, 0, 220}};         // blue
const Surface kDark{{72, 72, 78}, {128, 128, 128}};      // robot bodies: unknown
const Surface kBrown{{118, 84, 56}, {128, 128, 128}};    // a box: unknown

struct Canvas {
  cv::Mat colour;  // CV_8UC3, RGB order
  cv::Mat id;      // CV_8UC1, surface index
  std::vector<Surface> surfaces;

  Canvas(int w, int h) : colour(h, w, CV_8UC3), id(h, w, CV_8UC1, cv::Scalar(0)) {}

  int add(const Surface& s) {
    surfaces.push_back(s);
    return static_cast<int>(surfaces.size()) - 1;
  }
  void poly(const std::vector<cv::Point>& pts, const Surface& s) {
    const int i = add(s);
    cv::fillPoly(id, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(i), cv::LINE_8);
  }
  void rect(int x0, int y0, int x1, int y1, const Surface& s) {
    poly({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, s);
  }
  void circle(cv::Point c, int r, const Surface& s) {
    const int i = add(s);
    cv::circle(id, c, r, cv::Scalar(i), cv::FILLED, cv::LINE_8);
  }
};

struct Layout {
  unsigned seed;
  int horizon;          // image row of the carpet's far edge (the wall's foot)
  int stripe_top_x;     // where the stripe meets the wall
  int stripe_bottom_x;  // where it leaves the image
  cv::Point ball;
  int ball_r;
  int cyan_goal_x;  // goals stand on the wall
  int yellow_goal_x;
  cv::Point red_robot;  // foot of a robot's body on the carpet
  cv::Point blue_robot;
  int box_x;
};

void render(const Layout& l, int w, int h, cv::Mat& rgb_out, cv::Mat& labels_out) {
  Canvas c(w, h);
  c.add(kRoom);                                     // id 0: background
  c.rect(0, l.horizon, w, h, kCarpet);              // floor
  c.rect(0, l.horizon - 22, w, l.horizon, kWhite);  // the field's border wall
  c.rect(l.cyan_goal_x, l.horizon - 40, l.cyan_goal_x + 80, l.horizon, kCyan);
  c.rect(l.yellow_goal_x, l.horizon - 40, l.yellow_goal_x + 80, l.horizon, kYellow);
  // A stripe on the carpet, narrowing with distance.
  c.poly({{l.stripe_top_x - 2, l.horizon},
          {l.stripe_top_x + 2, l.horizon},
          {l.stripe_bottom_x + 9, h},
          {l.stripe_bottom_x - 9, h}},
         kWhite);
  // Robots: dark bodies with a coloured uniform patch, legs to the floor.
  for (const auto& [foot, uniform] :
       {std::pair{l.red_robot, kRed}, std::pair{l.blue_robot, kBlue}}) {
    const int rx = foot.x, ry = foot.y;
    c.rect(rx, ry - 34, rx + 60, ry, kDark);
    c.rect(rx + 12, ry - 30, rx + 48, ry - 14, uniform);
    c.rect(rx + 4, ry, rx + 12, ry + 10, kDark);
    c.rect(rx + 48, ry, rx + 56, ry + 10, kDark);
  }
  // An unknown obstacle: a brown box, nearer.
  c.poly({{l.box_x, h - 70}, {l.box_x + 55, h - 74}, {l.box_x + 58, h - 38}, {l.box_x + 2, h - 34}},
         kBrown);
  c.circle(l.ball, l.ball_r, kOrange);

  // Colours with lighting: brighter top-left, darker towards the corners, a
  // highlight and a shadow side on the ball.
  cv::RNG rng(l.seed);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int i = c.id.at<std::uint8_t>(y, x);
      const cv::Vec3b base = c.surfaces[i].rgb;
      const double dx = (x - 0.35 * w) / w, dy = (y - 0.3 * h) / h;
      double light = 1.08 - 0.55 * (dx * dx + dy * dy);
      if (c.surfaces[i].rgb == kOrange.rgb) {
        const double bx = (x - l.ball.x) / double(l.ball_r), by = (y - l.ball.y) / double(l.ball_r);
        light *= 1.0 - 0.28 * (bx + by) / 2.0;
      }
      for (int k = 0; k < 3; ++k) {
        const double v = base[k] * light + rng.gaussian(3.0);
        c.colour.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<std::uint8_t>(v);
      }
    }
  }
  cv::GaussianBlur(c.colour, c.colour, cv::Size(3, 3), 0.7);
  cv::cvtColor(c.colour, rgb_out, cv::COLOR_RGB2BGR);

  // Labels: a pixel is labelled when its 5x5 neighbourhood is one surface.
  cv::Mat lo, hi;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::erode(c.id, lo, k5);
  cv::dilate(c.id, hi, k5);
  cv::Mat labels(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (lo.at<std::uint8_t>(y, x) != hi.at<std::uint8_t>(y, x)) continue;
      const cv::Vec3b rgb = c.surfaces[c.id.at<std::uint8_t>(y, x)].label;
      labels.at<cv::Vec3b>(y, x) = {rgb[2], rgb[1], rgb[0]};
    }
  }
  labels_out = labels;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vsonar_example_scene OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int w = 320, h = 240;
  const Layout train{1, 92, 150, 120, {250, 190}, 16, 20, 210, {190, 132}, {70, 150}, 20};
  const Layout test{2, 84, 230, 250, {90, 170}, 13, 200, 10, {40, 124}, {150, 160}, 235};
  for (const auto& [name, layout] :
       {std::pair{"field_train", train}, std::pair{"field_test", test}}) {
    cv::Mat image, labels;
    render(layout, w, h, image, labels);
    const std::string a = dir + "/" + name + ".png", b = dir + "/" + name + "_labels.png";
    if (!cv::imwrite(a, image) || !cv::imwrite(b, labels)) {
      std::fprintf(stderr, "vsonar_example_scene: cannot write into %s\n", dir.c_str());
      return 1;
    }
    std::printf("wrote %s and %s\n", a.c_str(), b.c_str());
  }
  return 0;
}
